# The default car with the plain 15-state filter: biases only, the
# Gauss-Markov instability approximated by a random walk of PSD 2 sigma^2 / tau,
# and no state for the scale factors, cross-couplings and g-sensitivity of the
# tactical IMU. It fails its own gate (--check): the attitude ANEES is above its
# interval (overconfident) at most epochs. It ships to show what the gate
# catches (docs/FILTER_MODELS.md).
include: default.yaml
name: default-15-random-walk
filter:
  states: biases
  bias_model: random_walk
  consider: []
