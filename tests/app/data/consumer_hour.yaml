# One hour of a car loop with a consumer MEMS IMU and 1 Hz GNSS: open-loop
# integration lets the uncorrected INS drift far from the truth, so its
# linearized error model degrades; closed loop keeps the INS near the truth.
name: consumer-hour
duration: 60 min
trials: 20
seed: 21
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 30 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 40
        segments:
          - cruise: 30 s
          - turn: {rate: 9 deg/s, to_heading: 210 deg}
          - cruise: 30 s
          - turn: {rate: -9 deg/s, to_heading: 30 deg}
imu:
  rate: 100 Hz
  preset: consumer
gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
initial_errors:
  attitude: [0.5 deg, 0.5 deg, 2 deg]
  velocity: 0.1 m/s
  position: 2 m
filter: {architecture: closed_loop, states: biases}
output: {rate: 1 Hz}
