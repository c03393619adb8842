# The covariance twin of scenarios/trade-coupling.yaml: the same car,
# receiver, masks and the two filters, each point evaluated by one
# covariance analysis (navmc budget) instead of Monte-Carlo trials: the loose
# filter through each epoch's least-squares fix, the tight one through its
# own pseudo-range and range-rate rows with the receiver clock as a source
# (docs/COVARIANCE.md, "Satellites"). The table adds the dominant error
# source of each point.
#
#   navmc sweep scenarios/trade-coupling-covariance.yaml
include: trade-coupling.yaml
name: trade-coupling-covariance
sweep:
  method: covariance
