# Trade study: loose against tight coupling as the sky closes. The car and
# receiver of trade-elevation-mask.yaml (tactical IMU, Groves' nominal
# constellation, per-satellite ranging errors, a TCXO clock) with the
# elevation mask swept from 10 deg to 45 deg, each mask with a loosely coupled
# filter (the receiver's least-squares fix; none below 4 satellites or above
# the PDOP mask) and a tightly coupled one (every pseudorange and range rate,
# + 2 clock states). Where the receiver has no fix the loose filter coasts;
# the tight filter keeps updating with 1 to 3 satellites.
#
#   navmc sweep scenarios/trade-coupling.yaml
#   navmc plot results/trade-coupling-sweep.h5
#
# Both filters take the satellites' errors as white while they persist over
# a pass, so both are optimistic about their sigma (docs/GNSS.md, "GNSS
# satellites"); compare the RMS columns.
#
# A named mismatch, as trade-elevation-mask.yaml: navmc budget finds the
# base point's position 13.4x overconfident horizontally at the end, 90.3% of
# the true variance from gnss.ionosphere. The checks: block below asserts
# that lie (Monte Carlo, seeds 1, 2, 3, loose and tight: horizontal RMS /
# sigma 9.1 to 12.7 from 120 s), so `navmc run scenarios/trade-coupling.yaml
# --check` exits 0 exactly when it is seen.
name: trade-coupling
duration: 6 min
trials: 50
seed: 3

trajectory:
  start: {latitude: 52 deg, longitude: -1 deg, height: 100 m, heading: 0 deg}
  segments:
    - static: 30 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 3
        segments:
          - cruise: 40 s
          - turn: {rate: 9 deg/s, to_heading: 180 deg}
          - cruise: 40 s
          - turn: {rate: -9 deg/s, to_heading: 0 deg}
    - decelerate: {to_speed: 0 m/s, over: 8 s}
    - static: 30 s

imu:
  rate: 100 Hz
  preset: tactical

gnss:
  rate: 1 Hz
  solution: least_squares
  constellation: nominal
  elevation_mask: 10 deg    # swept below
  # a TCXO (Groves 14.2.7: S_cphi ~ 0.01 m^2/s, S_cf ~ 0.04 m^2/s^3)
  receiver_clock: {offset: {value: 10000 m, sigma: 30 m}, drift: {value: 100 m/s, sigma: 1 m/s},
                   phase_psd: 0.01 m^2/s, frequency_psd: 0.04 m^2/s^3}
  lever_arm: [0.5 m, 0 m, -1.2 m]

initial_errors:
  attitude: [0.05 deg, 0.05 deg, 0.5 deg]
  velocity: 0.1 m/s
  position: 2 m

filter:
  architecture: closed_loop
  states: biases
  discretization: trapezoidal

output: {rate: 1 Hz, per_trial: false}

sweep:
  vary:
    gnss.elevation_mask: [10 deg, 20 deg, 30 deg, 35 deg, 40 deg, 45 deg]
    filter.integration: [loosely_coupled, tightly_coupled]

checks:
  - {name: position overconfident (per-pass ranging errors taken for white), rms_over_sigma: position_ned,
     axis: horizontal, within: [5, 40], window: {start: 120 s}}
