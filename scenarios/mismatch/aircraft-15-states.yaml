# A named mismatch: the aircraft of scenarios/aircraft.yaml (navigation-grade
# IMU, banked turns, an aileron roll, a 2-minute GNSS outage in the turns)
# with the plain 15-state filter: biases only, the Gauss-Markov instability
# approximated by a random walk, no state for the scale factors,
# cross-couplings and g-sensitivity. navmc budget finds the attitude
# overconfident: true/filter 8.7x for the tilt and 8.9x for the heading at
# the end, 96% of the true variance from imu.gyro.cross_coupling, which the
# 360 deg roll and the turns excite. The checks: block below asserts that
# lie, so `navmc run scenarios/mismatch/aircraft-15-states.yaml --check`
# exits 0 exactly when it is seen.
include: ../aircraft.yaml
name: aircraft-15-states
filter:
  states: biases
  bias_model: random_walk
  consider: []
checks:
  - {name: attitude overconfident (no cross-coupling states), rms_over_sigma: attitude_ned, axis: norm,
     within: [3, 30], window: {start: 350 s}}
