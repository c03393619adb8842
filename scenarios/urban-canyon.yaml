# A car in an urban canyon: stop-and-go driving, 5 Hz GNSS with multipath
# (correlated position error) and repeated short outages, industrial MEMS IMU.
name: urban-canyon
duration: 8 min
trials: 100
seed: 5
trajectory:
  start: {latitude: 48.137 deg, longitude: 11.575 deg, height: 520 m, heading: 90 deg}
  segments:
    - static: 20 s
    - repeat:
        count: 6
        segments:
          - accelerate: {to_speed: 12 m/s, over: 6 s}
          - cruise: 20 s
          - decelerate: {to_speed: 0 m/s, over: 5 s}
          - static: 8 s
          - accelerate: {to_speed: 8 m/s, over: 4 s}
          - turn: {rate: 15 deg/s, angle: 90 deg}
          - cruise: 10 s
          - decelerate: {to_speed: 0 m/s, over: 4 s}
imu:
  rate: 100 Hz
  preset: industrial
gnss:
  rate: 5 Hz
  position_noise: [2.5 m, 2.5 m, 5 m]
  velocity_noise: 0.1 m/s
  correlated_position_error: {sigma: [3 m, 3 m, 6 m], correlation_time: 30 s}
  lever_arm: [0.3 m, 0 m, -1.1 m]
  outages:
    - {start: 90 s, duration: 15 s}
    - {start: 200 s, duration: 25 s}
    - {start: 330 s, duration: 20 s}
initial_errors:
  attitude: [0.5 deg, 0.5 deg, 3 deg]
  velocity: 0.2 m/s
  position: 5 m
filter: {architecture: closed_loop, states: scale_factors}
output: {rate: 1 Hz}
