# Stationary free-inertial run (no GNSS) with a navigation-grade IMU: the
# horizontal position error shows the Schuler oscillation (period 84.4 min),
# and the vertical channel diverges (time constant ~9.5 min) as theory says.
#
# A named mismatch: the 15-state filter has no state for the scale factors
# and cross-couplings; at rest the accelerometer's vertical scale factor
# times g acts as an unmodelled bias. navmc budget finds the horizontal
# position 3.6x overconfident at the end, 92.1% of its true variance from
# imu.accel.scale_factor. The checks: block below asserts that lie, so
# --check exits 0 exactly when it is seen (Monte Carlo, seeds 1, 2, 3:
# horizontal RMS / sigma 1.7 to 3.8 from 300 s to 5100 s; at the last epoch
# the vertical error of about 2000 km has left the linear regime and the
# ratio is meaningless). With the 48-state filter of the default car the
# budget is honest (1.000) but the Monte Carlo is not: position ANEES inside
# at 55 to 77% of epochs, the diverging vertical channel again.
name: free-inertial
duration: 90 min
trials: 50
seed: 3
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 100 m, heading: 0 deg}
imu:
  rate: 100 Hz
  preset: navigation
gnss: {enabled: false}
initial_errors:
  attitude: [0.001 deg, 0.001 deg, 0.01 deg]
  velocity: 0.001 m/s
  position: 0.1 m
filter: {states: biases}
output: {rate: 0.1 Hz}
checks:
  - {name: position overconfident (no scale-factor states), rms_over_sigma: position_ned, axis: horizontal,
     within: [1.3, 8], window: {start: 300 s, end: 5100 s}}
