# Covariance analysis against Monte Carlo, a receiver's own least-squares
# fixes (issue 30): the car of budget_car.yaml (tactical IMU, a 40 s outage)
# with Groves' nominal constellation seen from a street between buildings,
# so that satellites set and rise at each turn and start new passes; every
# per-satellite term on (signal in space, ionosphere, troposphere,
# Gauss-Markov multipath, code and range-rate noise) and a receiver clock
# with noise, which the fix's clock takes whole.
name: budget-ls
duration: 4 min
trials: 1000
seed: 29
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 20 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 2
        segments:
          - cruise: 20 s
          - turn: {rate: 9 deg/s, to_heading: 120 deg}
          - cruise: 20 s
          - turn: {rate: -9 deg/s, to_heading: 30 deg}
imu:
  rate: 100 Hz
  preset: tactical
gnss:
  rate: 1 Hz
  solution: least_squares
  constellation: nominal
  elevation_mask: 10 deg
  urban_canyon: {street_width: 30 m, building_height: 10 m}
  multipath: {sigma: 1 m, correlation_time: 20 s}
  receiver_clock: {offset: {value: 10000 m, sigma: 30 m}, drift: {value: 100 m/s, sigma: 1 m/s},
                   phase_psd: 0.01 m^2/s, frequency_psd: 0.04 m^2/s^3}
  lever_arm: [0.5 m, 0 m, -1.2 m]
  outages: [{start: 100 s, duration: 40 s}]
initial_errors:
  attitude: [0.05 deg, 0.05 deg, 0.5 deg]
  velocity: 0.1 m/s
  position: 2 m
filter:
  states: biases
  bias_model: gauss_markov
  discretization: trapezoidal
output: {rate: 1 Hz}
