# The covariance twin of scenarios/trade-elevation-mask.yaml: the same car,
# least-squares receiver, filter and masks, each point evaluated by one
# covariance analysis (navmc budget) instead of Monte-Carlo trials: the
# per-satellite errors of each epoch's fix through its geometry
# (docs/COVARIANCE.md, "Satellites"). The table adds the dominant error
# source of each point.
#
#   navmc sweep scenarios/trade-elevation-mask-covariance.yaml
include: trade-elevation-mask.yaml
name: trade-elevation-mask-covariance
sweep:
  method: covariance
