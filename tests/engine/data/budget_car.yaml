# Covariance analysis against Monte Carlo, land-vehicle aids (issue 30): the
# car of budget_tactical_rw.yaml (tactical IMU, 15-state random-walk filter,
# a correlated GNSS error the filter takes for white, a 40 s outage) with a
# 10 Hz odometer (scale factor, noise, quantization), the non-holonomic
# constraint (slip, suspension noise, the IMU's mounting) and ZUPT during the
# first 20 s. ZARU is off: with it the shipped car's heading disagrees with
# the Monte Carlo (docs/COVARIANCE.md, "Land-vehicle aids").
name: budget-car
duration: 4 min
trials: 1000
seed: 23
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 20 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 2
        segments:
          - cruise: 20 s
          - turn: {rate: 9 deg/s, to_heading: 210 deg}
          - cruise: 20 s
          - turn: {rate: -9 deg/s, to_heading: 30 deg}
imu:
  rate: 100 Hz
  preset: tactical
gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]
  correlated_position_error: {sigma: [0.5 m, 0.5 m, 1 m], correlation_time: 60 s}
  outages: [{start: 100 s, duration: 40 s}]
initial_errors:
  attitude: [0.05 deg, 0.05 deg, 0.5 deg]
  velocity: 0.1 m/s
  position: 2 m
vehicle:
  mounting: {sigma: [0.2 deg, 0.5 deg, 0.5 deg]}
  constraint_noise: {lateral: 0.05 m/s, vertical: 0.03 m/s}
  stationary_noise: {velocity: 0.005 m/s, angular_rate: 0.001 deg/s}
  odometer:
    rate: 10 Hz
    lever_arm: [-1.4 m, 0.75 m, 0.4 m]
    scale_factor: {sigma: 0.3 %}
    noise: 0.02 m/s
    quantization: 0.002 m
filter:
  states: biases
  bias_model: random_walk
  discretization: trapezoidal
  aiding:
    odometer: true
    nonholonomic: true
    zero_velocity: true
    zero_angular_rate: false
    rate: 10 Hz
    stationary: {detection: scenario}
output: {rate: 1 Hz}
