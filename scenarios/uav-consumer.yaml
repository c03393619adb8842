# A small UAV with a consumer MEMS IMU: climb-out, box pattern, 10 Hz GNSS,
# 21-state filter (biases and scale factors), a 20 s GNSS outage.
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
