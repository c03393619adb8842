# tests/mpi: a run far longer than the kill test lets it go (20,000 one-minute
# trials); per-trial output is on, so the temporary file grows while it runs.
name: mpi_long
duration: 1 min
trials: 20000
seed: 3
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 10 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - cruise: 40 s
imu: {rate: 100 Hz, preset: tactical}
gnss: {rate: 1 Hz, position_noise: 1.5 m, velocity_noise: 0.05 m/s}
initial_errors: {attitude: 0.05 deg, velocity: 0.1 m/s, position: 2 m}
output: {rate: 1 Hz, per_trial: true}
