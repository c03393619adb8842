# tests/mpi: a covariance-method sweep of 12 points (4 IMU grades x 3 GNSS
# noise levels), each one deterministic covariance analysis: under mpirun the
# points themselves go to the ranks.
name: mpi_sweep_covariance
duration: 5 min
seed: 9
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 30 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - cruise: 100 s
    - turn: {angle: 90 deg, rate: 3 deg/s}
    - cruise: 130 s
imu: {rate: 100 Hz, preset: tactical}
gnss:
  rate: 1 Hz
  position_noise: 1.5 m
  velocity_noise: 0.05 m/s
  outages:
    - {start: 150 s, duration: 60 s}
initial_errors: {attitude: 0.05 deg, velocity: 0.1 m/s, position: 2 m}
filter: {states: biases, bias_model: gauss_markov}
sweep:
  method: covariance
  vary:
    imu.preset: [consumer, industrial, tactical, navigation]
    gnss.position_noise: [0.5 m, 1.5 m, 4 m]
