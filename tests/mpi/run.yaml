# tests/mpi: a run of a few seconds split over ranks. 30 trials of 40 s: blocks
# of 4 (one thread per rank) do not divide them evenly; per-trial output is on,
# so the test also checks that rank 0 writes the trials in order.
name: mpi_run
duration: 40 s
trials: 30
seed: 5
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 10 s
    - accelerate: {to_speed: 12 m/s, over: 10 s}
    - turn: {rate: 9 deg/s, to_heading: 120 deg}
    - cruise: 10 s
imu: {rate: 100 Hz, preset: industrial}
gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  outages:
    - {start: 25 s, duration: 8 s}
initial_errors: {attitude: [0.05 deg, 0.05 deg, 0.5 deg], velocity: 0.1 m/s, position: 2 m}
filter: {states: scale_factors}
output: {rate: 1 Hz, per_trial: true}
