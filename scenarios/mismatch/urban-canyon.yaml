# A car in an urban canyon: stop-and-go driving with 90 deg turns between
# buildings 25 m high on both sides of a 20 m street, an industrial MEMS IMU,
# and a 5 Hz receiver tracking Groves' nominal constellation with Gauss-Markov
# multipath and a TCXO clock. The walls follow the car's heading, so the
# visible satellites change at every turn: mostly 2 to 4 (navmc run prints the
# fewest, and /gnss has every epoch; `navmc plot` draws them). The filter is
# tightly coupled: it updates with every pseudorange and range rate, even
# where fewer than 4 satellites leave the receiver without a fix of its own.
# Compare with the loose filter:
#   navmc run scenarios/mismatch/urban-canyon.yaml --set filter.integration=loosely_coupled
#
# A named mismatch: the filter weights each pseudo-range with the believed
# variance of every ranging term but takes them all for white noise, while
# the signal-in-space error and the ionosphere and troposphere delays are
# constant over each satellite's pass. navmc budget finds the height
# overconfident: true/filter 9.5x at the end (13.2 m against 1.39 m), 78% of
# the true variance from gnss.ionosphere and 18% from gnss.signal_in_space
# (docs/COVARIANCE.md, "Satellites: tight coupling"). The checks: block below
# asserts that lie, so --check exits 0 exactly when it is seen (Monte Carlo,
# seeds 1, 2, 3: vertical RMS / sigma 3.6 to 13.2 from 120 s).
name: urban-canyon
duration: 8 min
trials: 100
seed: 5
trajectory:
  start: {latitude: 48.137 deg, longitude: 11.575 deg, height: 520 m, heading: 90 deg}
  segments:
    - static: 20 s
    - repeat:
        count: 6
        segments:
          - accelerate: {to_speed: 12 m/s, over: 6 s}
          - cruise: 20 s
          - decelerate: {to_speed: 0 m/s, over: 5 s}
          - static: 8 s
          - accelerate: {to_speed: 8 m/s, over: 4 s}
          - turn: {rate: 15 deg/s, angle: 90 deg}
          - cruise: 10 s
          - decelerate: {to_speed: 0 m/s, over: 4 s}
imu:
  rate: 100 Hz
  preset: industrial
gnss:
  rate: 5 Hz
  solution: least_squares
  constellation: nominal
  elevation_mask: 10 deg
  urban_canyon: {street_width: 20 m, building_height: 25 m}
  multipath: {sigma: 1 m, correlation_time: 10 s}
  # a TCXO (Groves 14.2.7: S_cphi ~ 0.01 m^2/s, S_cf ~ 0.04 m^2/s^3)
  receiver_clock: {offset: {value: 10000 m, sigma: 30 m}, drift: {value: 100 m/s, sigma: 1 m/s},
                   phase_psd: 0.01 m^2/s, frequency_psd: 0.04 m^2/s^3}
  lever_arm: [0.3 m, 0 m, -1.1 m]
initial_errors:
  attitude: [0.5 deg, 0.5 deg, 3 deg]
  velocity: 0.2 m/s
  position: 5 m
filter: {architecture: closed_loop, states: scale_factors, integration: tightly_coupled}
output: {rate: 1 Hz}
checks:
  - {name: height overconfident (per-pass ranging errors taken for white), rms_over_sigma: position_ned,
     axis: vertical, within: [2, 30], window: {start: 120 s}}
