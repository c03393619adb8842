# tests/reliability: a run of a second or less, for the write-failure tests.
name: small
duration: 30 s
trials: 4
seed: 2
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 10 s
    - accelerate: {to_speed: 10 m/s, over: 10 s}
imu: {rate: 100 Hz, preset: tactical}
gnss: {rate: 1 Hz, position_noise: 1.5 m, velocity_noise: 0.05 m/s}
initial_errors: {attitude: 0.05 deg, velocity: 0.1 m/s, position: 2 m}
output: {rate: 1 Hz, per_trial: true}
