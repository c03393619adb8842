# Trade study: how good must the gyros be? The car of trade-imu-grade.yaml
# (6 min, one 60 s GNSS outage from 240 s) with a navigation-grade IMU whose
# gyro in-run bias instability is swept from 0.01 deg/h to 10 deg/h on 7
# log-spaced points, against the horizontal error at the end of the outage.
# The target (10 m after 60 s without GNSS) is met up to the bias
# instability that `navmc sweep` prints, interpolated log-log between the two
# points that bracket it.
#
#   navmc sweep scenarios/trade-gyro-bias.yaml
#   navmc sweep scenarios/trade-gyro-bias.yaml --target max_outage_horizontal_error=3m
#   navmc plot results/trade-gyro-bias-sweep.h5
#
# The bias instability is a first-order Gauss-Markov process (100 s
# correlation time, the convention of the consumer/industrial/tactical
# presets; the navigation preset itself uses 1 h). The filter is matched and
# honest: the 48 states of scenarios/default.yaml, with Gauss-Markov bias
# states of the truth's correlation time; its base point passes the default
# gate (navmc run --check). Every point uses the same seed (common random
# numbers), so the curve is smooth: its differences are the gyros', not the
# noise's.
name: trade-gyro-bias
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
  preset: navigation
  gyro:
    bias_instability: {sigma: 1 deg/h, correlation_time: 100 s}   # sigma swept below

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
    imu.gyro.bias_instability.sigma: 0.01 deg/h .. 10 deg/h, 7 log points
  target:
    max_outage_horizontal_error: 10 m
