# A small UAV with a consumer MEMS IMU: climb-out, box pattern, 10 Hz GNSS,
# 21-state filter (biases and scale factors), a 20 s GNSS outage.
#
# A named mismatch: the consumer IMU's cross-couplings (up to 1.5%) and
# g-sensitivity have no filter state. navmc budget finds the tilt 6.6x
# overconfident at the end, 84.7% of its true variance from
# imu.gyro.cross_coupling and 12.7% from imu.accel.cross_coupling. The
# checks: block below asserts that lie, so --check exits 0 exactly when it is
# seen (Monte Carlo, seeds 1, 2, 3: tilt RMS / sigma 3.9 to 7.1 from 100 s).
# The 48-state filter of the default car (cross-couplings estimated,
# Gauss-Markov biases, g-sensitivity considered) is honest by the budget
# (true/filter 1.00 to 1.01) but not in Monte Carlo: attitude ANEES inside at
# 10.6 to 20.9% of epochs (seeds 1-3), overconfident; the consumer IMU's
# errors (a 5 deg initial heading, percent-level cross-couplings) leave the
# linear regime both the filter and the budget assume (docs/FILTER_MODELS.md).
name: uav-consumer
duration: 5 min
trials: 100
seed: 9
trajectory:
  start: {latitude: 37.4 deg, longitude: -122.1 deg, height: 30 m, heading: 0 deg}
  transition: 2 s
  segments:
    - static: 20 s
    - accelerate: {to_speed: 15 m/s, over: 8 s}
    - climb: {rate: 3 m/s, by: 90 m}
    - repeat:
        count: 4
        segments:
          - cruise: 20 s
          - turn: {bank: 25 deg, angle: 90 deg}
imu:
  rate: 200 Hz
  preset: consumer
gnss:
  rate: 10 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.1 m/s
  lever_arm: [0 m, 0 m, -0.1 m]
  outages:
    - {start: 150 s, duration: 20 s}
initial_errors:
  attitude: [1 deg, 1 deg, 5 deg]
  velocity: 0.3 m/s
  position: 3 m
filter: {architecture: closed_loop, states: scale_factors}
output: {rate: 1 Hz}
checks:
  - {name: tilt overconfident (no cross-coupling states), rms_over_sigma: attitude_ned, axis: horizontal,
     within: [2, 20], window: {start: 100 s}}
