# The tactical preset (every eq. (4) term) with a filter of 15 + 6
# Gauss-Markov estimated states that CONSIDERS the scale factors,
# cross-couplings and g-sensitivity (Schmidt), for tests/app/honest_models.sh:
# it must pass the default gate, and the same filter without the consider list
# must fail it (overconfident).
# The weaving car of tests/app/checks/matched.yaml (many independent epochs).
name: honest-tactical-consider
duration: 30 min
trials: 100
seed: 3

trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 20 s
    - accelerate: {to_speed: 10 m/s, over: 10 s}
    - repeat:
        count: 150
        segments:
          - turn: {rate: 15 deg/s, to_heading: 120 deg}
          - cruise: 2 s
          - turn: {rate: -15 deg/s, to_heading: 30 deg}
          - cruise: 2 s

imu:
  preset: tactical
  rate: 50 Hz

gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]

initial_errors:
  attitude: [0.05 deg, 0.05 deg, 0.5 deg]
  velocity: 0.1 m/s
  position: 2 m

filter:
  architecture: closed_loop
  states: biases
  bias_model: gauss_markov
  consider: [scale_factors, cross_couplings, g_sensitivity]

output: {rate: 1 Hz}
