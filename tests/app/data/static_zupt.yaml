# A body at rest for 10 min, level, heading north, with constant IMU biases
# and white noise, no GNSS: zero-velocity updates alone (issue 20 tests,
# tests/engine/test_land_vehicle.cpp). Tilt and accelerometer bias are
# observed together (g phi + b), heading only through gyrocompassing.
name: static-zupt
duration: 10 min
trials: 2
seed: 5
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 0 deg}
imu:
  rate: 100 Hz
  preset: ideal
  accel:
    bias: {sigma: 1 mg}
    noise: 50 ug/sqrt(Hz)
  gyro:
    bias: {sigma: 1 deg/h}
    noise: 0.05 deg/sqrt(h)
gnss: {enabled: false}
initial_errors:
  attitude: [0.5 deg, 0.5 deg, 0.5 deg]
  velocity: 0.01 m/s
  position: 1 m
vehicle:
  stationary_noise: {velocity: 0.005 m/s, angular_rate: 0.001 deg/s}
filter:
  architecture: closed_loop
  states: biases
  discretization: trapezoidal
  aiding: {zero_velocity: true, rate: 10 Hz}
output: {rate: 1 Hz}
