# A matched filter: every error term of the IMU is one the 15-state filter
# models (biases with random walk, white noise), on a car loop with 1 Hz GNSS.
name: matched-car
duration: 10 min
trials: 100
seed: 11
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 30 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 4
        segments:
          - cruise: 30 s
          - turn: {rate: 9 deg/s, to_heading: 210 deg}
          - cruise: 30 s
          - turn: {rate: -9 deg/s, to_heading: 30 deg}
imu:
  rate: 100 Hz
  preset: ideal
  accel:
    bias: {sigma: 1 mg}
    random_walk: 20 ug/sqrt(s)
    noise: 100 ug/sqrt(Hz)
  gyro:
    bias: {sigma: 10 deg/h}
    random_walk: 0.5 deg/h/sqrt(s)
    noise: 0.1 deg/sqrt(h)
gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]
initial_errors:
  attitude: [0.1 deg, 0.1 deg, 1 deg]
  velocity: 0.1 m/s
  position: 2 m
filter: {architecture: closed_loop, states: biases, discretization: trapezoidal}
output: {rate: 1 Hz}
