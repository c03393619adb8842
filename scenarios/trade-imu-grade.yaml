# Trade study: which IMU grade keeps a car's position within 10 m through a
# 60 s GNSS outage? The same car, GNSS and 48-state filter as
# scenarios/default.yaml (shortened to 6 min, one outage from 240 s to
# 300 s), with the IMU preset swept from consumer to navigation grade. Every
# point uses the same seed (common random numbers), so the differences are
# the IMU's, not the noise's.
#
#   navmc sweep scenarios/trade-imu-grade.yaml
#   navmc plot results/trade-imu-grade-sweep.h5
#
# The filter is matched to each IMU (filter.model.imu defaults to imu) and
# honest about it: biases, scale factors and cross-couplings estimated,
# Gauss-Markov bias states, the g-sensitivity considered (48 states). Its
# base point (tactical) passes the default gate (navmc run --check). The
# plain 15-state filter of scenarios/mismatch/default-15-random-walk.yaml
# is as accurate on the tactical IMU but overconfident (docs/SWEEP.md).
name: trade-imu-grade
duration: 6 min
trials: 50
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
  preset: tactical          # replaced by each sweep point

gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]   # north, east, down (1-sigma)
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]        # body axes, IMU to antenna
  outages:
    - {start: 240 s, duration: 60 s}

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

sweep:
  vary:
    imu.preset: [consumer, industrial, tactical, navigation]
  target:
    max_outage_horizontal_error: 10 m
