# Trade study: how much sky does the receiver need? A car with a tactical IMU
# whose receiver solves its own least-squares fixes from Groves' nominal
# 30-satellite constellation (gnss.solution: least_squares, with the
# per-satellite ranging errors of Groves' demos); the elevation mask is swept
# from 5 deg to 40 deg. A higher mask leaves fewer satellites and a worse
# geometry: each point's /gnss group has the satellite count and DOP of every
# epoch, and its attributes the fewest satellites and the largest PDOP. Where
# fewer than 4 satellites remain, or the PDOP exceeds gnss.pdop_mask (25),
# the receiver has no fix and the filter coasts.
#
# A named mismatch: the filter takes each fix's error for white noise with
# the receiver's (H^T W H)^-1, while the ranging errors are constant over
# each satellite's pass. navmc budget finds the position 13.3x overconfident
# horizontally at the end, 90.3% of the true variance from gnss.ionosphere
# (docs/COVARIANCE.md, "Satellites"). The checks: block below asserts that
# lie, so `navmc run scenarios/trade-elevation-mask.yaml --check` exits 0
# exactly when it is seen.
#
#   navmc sweep scenarios/trade-elevation-mask.yaml
#   navmc plot results/trade-elevation-mask-sweep.h5
#
# Every point uses the same seed (common random numbers). The loosely coupled
# filter takes each fix as independent while the satellites' errors persist
# over their passes, so its sigma is optimistic here (docs/GNSS.md, "GNSS
# satellites"); the RMS columns are the errors themselves.
name: trade-elevation-mask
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
    gnss.elevation_mask: [5 deg, 10 deg, 15 deg, 20 deg, 25 deg, 30 deg, 35 deg, 40 deg]

# The documented mismatch (above): position RMS far above the filter's sigma.
checks:
  - {name: position overconfident (white-noise fixes), rms_over_sigma: position_ned, axis: horizontal,
     within: [5, 40], window: {start: 120 s}}
