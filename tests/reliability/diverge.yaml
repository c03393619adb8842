# tests/reliability: trials that diverge, reproducibly, and trials that do not.
# Free inertial (no GNSS) with an absurd initial velocity error, 1.8e152 m/s
# (1-sigma per axis), that the filter believes to be 0.1 m/s. The INS leaves the
# Earth on a straight line, its position error grows as v0 t, and a trial is
# declared diverged once an error component passes sqrt(DBL_MAX) = 1.34e154 m,
# where its square, which the ensemble's mean square sums, overflows (or its NEES
# does). Over 60 s that is about the trials whose largest |n_i| exceeds 1.2:
# roughly half of them, so that 16 trials hold both kinds with probability
# 1 - 2^-15. Which trials diverge depends only on (seed, trial).
name: diverge
duration: 60 s
trials: 16
seed: 3
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 60 s
imu: {rate: 100 Hz, preset: tactical}
initial_errors:
  attitude: 0.05 deg
  velocity: 1.8e152 m/s
  position: 2 m
filter:
  model:
    initial_errors: {attitude: 0.05 deg, velocity: 0.1 m/s, position: 2 m}
output: {rate: 1 Hz, per_trial: true}
