# The README's main job: a car on a repeated loop with a tactical-grade IMU,
# 1 Hz GNSS position/velocity and one 60 s outage. 200 trials in well under a
# minute on 2 cores. Its filter is one a navigation engineer would choose for
# a tactical IMU on a car, and it passes its own gate (--check): it estimates
# the biases, a Gauss-Markov state per axis for the bias instability, the scale
# factors and the cross-couplings (15 + 6 + 6 + 12 = 39 states), and carries
# the g-sensitivity as 9 Schmidt consider states (never updated).
# scenarios/mismatch/default-15-random-walk.yaml is the plain 15-state filter on the
# same car, which fails the gate (docs/FILTER_MODELS.md measures each
# choice).
name: default
duration: 10 min
trials: 200
seed: 1

trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 60 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 3
        segments:
          - cruise: 40 s
          - turn: {rate: 9 deg/s, to_heading: 210 deg}
          - cruise: 40 s
          - turn: {rate: -9 deg/s, to_heading: 30 deg}
    - decelerate: {to_speed: 0 m/s, over: 8 s}
    - static: 30 s

imu:
  rate: 100 Hz
  preset: tactical

gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]   # north, east, down (1-sigma)
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]        # body axes, IMU to antenna
  outages:
    - {start: 300 s, duration: 60 s}

initial_errors:
  attitude: [0.05 deg, 0.05 deg, 0.5 deg]
  velocity: 0.1 m/s
  position: 2 m

filter:
  architecture: closed_loop
  states: cross_couplings        # biases, scale factors, cross-couplings (33)
  bias_model: gauss_markov       # + 6 Gauss-Markov bias states
  consider: [g_sensitivity]      # + 9 consider states
  discretization: trapezoidal

output: {rate: 1 Hz, per_trial: false}
