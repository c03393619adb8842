# The default car with the plain 15-state filter: biases only, the
# Gauss-Markov instability approximated by a random walk of PSD 2 sigma^2 / tau,
# and no state for the scale factors, cross-couplings and g-sensitivity of the
# tactical IMU. It fails its own gate (--check): the attitude ANEES is above its
# interval (overconfident) at most epochs. It ships to show what the gate
# catches (docs/FILTER_MODELS.md).
#
# A named mismatch: navmc budget finds the tilt 1.44x overconfident at the
# end, 54.9% of its true variance from imu.gyro.cross_coupling, which the
# filter has no state for (docs/COVARIANCE.md). The checks: block below
# asserts that lie, so --check exits 0 exactly when it is seen (Monte Carlo,
# seeds 1, 2, 3: tilt RMS / sigma 1.23 to 1.74 from 400 s). The default
# gate, which scenarios/default.yaml passes, fails here on the attitude ANEES.
include: ../default.yaml
name: default-15-random-walk
filter:
  states: biases
  bias_model: random_walk
  consider: []
checks:
  - {name: tilt overconfident (no cross-coupling states), rms_over_sigma: attitude_ned, axis: horizontal,
     within: [1.15, 3], window: {start: 400 s}}
