# Covariance analysis against Monte Carlo, mismatched filter: the tactical
# preset (every eq. (4) term, quantization, Gauss-Markov instability) under
# the plain 15-state random-walk filter (scenarios/mismatch/default-15-random-walk.yaml),
# on a shorter car loop with an outage, and a correlated GNSS error the
# filter treats as white.
name: budget-tactical-rw
duration: 4 min
trials: 1000
seed: 21
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 20 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 2
        segments:
          - cruise: 20 s
          - turn: {rate: 9 deg/s, to_heading: 210 deg}
          - cruise: 20 s
          - turn: {rate: -9 deg/s, to_heading: 30 deg}
imu:
  rate: 100 Hz
  preset: tactical
gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]
  correlated_position_error: {sigma: [0.5 m, 0.5 m, 1 m], correlation_time: 60 s}
  outages: [{start: 100 s, duration: 40 s}]
initial_errors:
  attitude: [0.05 deg, 0.05 deg, 0.5 deg]
  velocity: 0.1 m/s
  position: 2 m
filter: {states: biases, bias_model: random_walk, discretization: trapezoidal}
output: {rate: 1 Hz}
