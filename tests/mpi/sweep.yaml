# tests/mpi: a sweep of three points of 10 trials, split over ranks.
name: mpi_sweep
duration: 30 s
trials: 10
seed: 9
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 10 s
    - accelerate: {to_speed: 10 m/s, over: 10 s}
    - cruise: 10 s
imu: {rate: 100 Hz, preset: tactical}
gnss:
  rate: 1 Hz
  position_noise: 1.5 m
  velocity_noise: 0.05 m/s
  outages:
    - {start: 18 s, duration: 8 s}
initial_errors: {attitude: 0.05 deg, velocity: 0.1 m/s, position: 2 m}
sweep:
  vary:
    imu.preset: [industrial, tactical, navigation]
  target: {max_outage_horizontal_error: 5 m}
