# An aircraft with a navigation-grade IMU: climb, 30 deg banked turns, an
# aileron roll, descent; 1 Hz GNSS with a 2-minute outage during the turns.
# The filter is the default car's (48 states): biases, scale factors and
# cross-couplings estimated, Gauss-Markov bias states, the g-sensitivity
# considered. navmc budget finds it honest (true/filter 1.000 for position
# and attitude at the end and at the worst outage epoch); the 15-state filter
# this scenario shipped with is scenarios/mismatch/aircraft-15-states.yaml.
#
# The gate (checks: below) uses 99% chi-square intervals instead of the
# default 95%: the navigation-grade attitude errors change slowly, so the
# 601 ANEES epochs rest on only 2 to 8 independent ones (the gate's report),
# and at 95% the consistent filter failed the attitude share at 1 of 3 seeds
# (79.4%; the report gives such a shortfall a probability of about 0.14).
# At 99% its shares are 96.7% or more at seeds 1, 2, 3 (docs/CONSISTENCY.md).
name: aircraft
duration: 10 min
trials: 100
seed: 7
trajectory:
  start: {latitude: 51 deg, longitude: -1 deg, height: 1000 m, heading: 270 deg, speed: 120 m/s}
  transition: 3 s
  segments:
    - cruise: 60 s
    - climb: {rate: 10 m/s, by: 600 m}
    - cruise: 30 s
    - turn: {bank: 30 deg, angle: 180 deg}
    - cruise: 30 s
    - turn: {bank: -30 deg, angle: -180 deg}
    - roll: {rate: 60 deg/s, angle: 360 deg}
    - descend: {rate: 8 m/s, by: 600 m}
    - cruise: 60 s
imu:
  rate: 200 Hz
  preset: navigation
gnss:
  rate: 1 Hz
  position_noise: [1 m, 1 m, 2 m]
  velocity_noise: 0.03 m/s
  lever_arm: [2 m, 0 m, -1 m]
  outages:
    - {start: 200 s, duration: 120 s}
initial_errors:
  attitude: [0.01 deg, 0.01 deg, 0.05 deg]
  velocity: 0.05 m/s
  position: 1 m
filter:
  architecture: closed_loop
  states: cross_couplings        # biases, scale factors, cross-couplings (33)
  bias_model: gauss_markov       # + 6 Gauss-Markov bias states
  consider: [g_sensitivity]      # + 9 consider states
  discretization: trapezoidal
output: {rate: 1 Hz}
checks:
  - {nees: position, inside_share: 85%, confidence: 99%}
  - {nees: velocity, inside_share: 85%, confidence: 99%}
  - {nees: attitude, inside_share: 85%, confidence: 99%}
  - {mean_nis: inside}
