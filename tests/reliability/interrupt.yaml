# tests/reliability: a run far longer than the interrupt tests let it go
# (100,000 one-minute trials): SIGINT / SIGTERM arrive after ~1.5 s, when a few
# dozen trials have finished and others are in flight. Per-trial output is on so
# the test can check that the file holds exactly trials 0..n-1, in order.
name: interrupt
duration: 1 min
trials: 100000
seed: 11
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 10 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - turn: {rate: 9 deg/s, to_heading: 210 deg}
    - cruise: 20 s
imu: {rate: 100 Hz, preset: tactical}
gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  outages:
    - {start: 30 s, duration: 10 s}
initial_errors: {attitude: [0.05 deg, 0.05 deg, 0.5 deg], velocity: 0.1 m/s, position: 2 m}
output: {rate: 1 Hz, per_trial: true}
