# A matched INS/GNSS filter for the consistency gate test (tests/app/check_gate.sh).
# The IMU has only the error terms a 15-state filter models exactly (turn-on
# biases and white noise; no scale factor, cross-coupling, g-sensitivity,
# quantization or Gauss-Markov instability), and the filter's models default
# to the truth's. The test runs it with --check (must exit 0) and again with
# the filter's gyro noise PSD ten times too small (must exit 1).
#
# Why this shape: the gate counts the epochs whose ANEES is inside its 95%
# interval, so its false-alarm rate is set by the number of effectively
# independent epochs (run length / correlation time of the errors), not by
# the number of trials. A car that keeps weaving (yaw observable throughout)
# and GNSS velocity noise of 0.1 m/s (position-error correlation time about
# 1 m / 0.1 m/s = 10 s) give many independent epochs in 8 minutes; 50 trials
# at 50 Hz keep the run to about 1.2 million filter steps.
name: checks-matched
duration: 8 min
trials: 50
seed: 7

trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 20 s
    - accelerate: {to_speed: 10 m/s, over: 10 s}
    - repeat:
        count: 40
        segments:
          - turn: {rate: 15 deg/s, to_heading: 120 deg}
          - cruise: 2 s
          - turn: {rate: -15 deg/s, to_heading: 30 deg}
          - cruise: 2 s

imu:
  preset: ideal
  rate: 50 Hz
  accel:
    bias: {sigma: 1 mg}
    noise: 100 ug/sqrt(Hz)
  gyro:
    bias: {sigma: 10 deg/h}
    noise: 0.3 deg/sqrt(h)

gnss:
  rate: 1 Hz
  position_noise: 1 m
  velocity_noise: 0.1 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]

initial_errors:
  attitude: [0.1 deg, 0.1 deg, 1 deg]
  velocity: 0.1 m/s
  position: 2 m

filter:
  architecture: closed_loop
  states: biases

output: {rate: 1 Hz}
