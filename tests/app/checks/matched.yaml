# A matched INS/GNSS filter for the consistency gate test (tests/app/check_gate.sh):
# the IMU has only the error terms a 15-state filter models exactly (turn-on
# biases, white noise; no scale factor, cross-coupling, g-sensitivity,
# quantization or Gauss-Markov instability), and the filter's models default to
# the truth's. A short car drive (static, accelerate, turns) makes the attitude
# observable. The test runs it with --check (must exit 0) and again with the
# filter's gyro noise PSD set ten times too small (must exit 1).
name: checks-matched
duration: 3 min
trials: 100
seed: 7

trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 30 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - cruise: 20 s
    - turn: {rate: 9 deg/s, to_heading: 210 deg}
    - cruise: 30 s
    - turn: {rate: -9 deg/s, to_heading: 30 deg}
    - cruise: 30 s

imu:
  preset: ideal
  rate: 100 Hz
  accel:
    bias: {sigma: 1 mg}
    noise: 100 ug/sqrt(Hz)
  gyro:
    bias: {sigma: 10 deg/h}
    noise: 0.3 deg/sqrt(h)

gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]

initial_errors:
  attitude: [0.1 deg, 0.1 deg, 1 deg]
  velocity: 0.1 m/s
  position: 2 m

filter:
  architecture: closed_loop
  states: biases

output: {rate: 1 Hz}
