# Covariance analysis, matched filter: every error term of the truth is a
# state of the 48-state filter (biases with random walk, Gauss-Markov bias
# instability, scale factors, cross-couplings, g-sensitivity) and its model
# is the truth's (filter.model defaults to imu/gnss/initial_errors). No
# quantization (its white-noise equivalent is not a filter belief) and no
# correlated GNSS error (no state for it). A car with turns and an outage.
name: budget-matched
duration: 4 min
trials: 100
seed: 5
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
  preset: ideal
  accel:
    bias: {sigma: 1 mg}
    bias_instability: {sigma: 50 ug, correlation_time: 100 s}
    random_walk: 20 ug/sqrt(s)
    noise: 100 ug/sqrt(Hz)
    scale_factor: {sigma: 500 ppm}
    cross_coupling: {sigma: [[0, 300 ppm, 200 ppm], [150 ppm, 0, 250 ppm], [250 ppm, 100 ppm, 0]]}
  gyro:
    bias: {sigma: 10 deg/h}
    bias_instability: {sigma: 3 deg/h, correlation_time: 100 s}
    random_walk: 0.5 deg/h/sqrt(s)
    noise: 0.1 deg/sqrt(h)
    scale_factor: {sigma: 400 ppm}
    cross_coupling: {sigma: [[0, 300 ppm, 250 ppm], [100 ppm, 0, 150 ppm], [200 ppm, 120 ppm, 0]]}
    g_sensitivity: {sigma: 2 deg/h/g}
gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]
  outages: [{start: 100 s, duration: 30 s}]
initial_errors:
  attitude: [0.1 deg, 0.1 deg, 1 deg]
  velocity: 0.1 m/s
  position: 2 m
filter: {states: g_sensitivity, bias_model: gauss_markov, discretization: trapezoidal}
output: {rate: 1 Hz}
