# A car driving straight north at a constant 20 m/s with 1 Hz GNSS and a
# 60 s outage from 30 s (issue 20 tests, tests/engine/test_land_vehicle.cpp).
# Before the outage the heading and the odometer scale factor are known only
# as well as 30 s of noisy GNSS velocity with the constraint and the
# odometer make them (0.2 m/s, so that they dominate the outage). The
# non-holonomic constraint keeps the velocity along the estimated heading,
# so the cross-track error of the outage is the heading error times the
# distance; the odometer holds the speed, so the along-track error is its
# scale-factor error times the distance. No mounting error here (sigma 0).
name: straight-car
duration: 120 s
trials: 200
seed: 9
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 0 deg, speed: 20 m/s}
  segments:
    - cruise: 120 s
imu:
  rate: 100 Hz
  preset: ideal
  accel:
    bias: {sigma: 0.3 mg}
    noise: 50 ug/sqrt(Hz)
  gyro:
    bias: {sigma: 3 deg/h}
    noise: 0.05 deg/sqrt(h)
gnss:
  rate: 1 Hz
  position_noise: [3 m, 3 m, 5 m]
  velocity_noise: 0.2 m/s
  outages:
    - {start: 30 s, duration: 60 s}
initial_errors:
  attitude: [0.05 deg, 0.05 deg, 1 deg]
  velocity: 0.1 m/s
  position: 2 m
vehicle:
  constraint_noise: {lateral: 0.02 m/s, vertical: 0.02 m/s}
  odometer:
    rate: 10 Hz
    lever_arm: [-1.4 m, 0.75 m, 0.4 m]
    scale_factor: {sigma: 1 %}
    noise: 0.02 m/s
filter:
  architecture: closed_loop
  states: biases
  discretization: trapezoidal
  aiding: {nonholonomic: true, odometer: true, rate: 10 Hz}
output: {rate: 1 Hz}
