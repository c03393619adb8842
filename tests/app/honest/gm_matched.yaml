# A matched filter whose IMU has turn-on biases, a first-order Gauss-Markov
# bias instability and white noise (no scale factor, cross-coupling,
# g-sensitivity or quantization), for tests/app/honest_models.sh:
#  * filter.bias_model: gauss_markov (a Gauss-Markov state per axis beside the
#    turn-on bias state: the truth's model exactly) must pass the default gate;
#  * the same with filter.bias_model: random_walk (the stand-in of PSD
#    2 sigma^2 / tau) must put fewer attitude epochs inside the ANEES bounds.
# The weaving car of tests/app/checks/matched.yaml (heading observable
# throughout, so many independent epochs for the gate's inside-share).
name: honest-gm-matched
duration: 30 min
trials: 100
seed: 3

trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 20 s
    - accelerate: {to_speed: 10 m/s, over: 10 s}
    - repeat:
        count: 150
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
    bias_instability: {sigma: 50 ug, correlation_time: 100 s}
    noise: 100 ug/sqrt(Hz)
  gyro:
    bias: {sigma: 10 deg/h}
    bias_instability: {sigma: 3.5 deg/h, correlation_time: 100 s}
    noise: 0.01 deg/sqrt(h)

gnss:
  rate: 1 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 0.05 m/s
  lever_arm: [0.5 m, 0 m, -1.2 m]

initial_errors:
  attitude: [0.05 deg, 0.05 deg, 0.5 deg]
  velocity: 0.1 m/s
  position: 2 m

filter:
  architecture: closed_loop
  states: biases
  bias_model: gauss_markov

output: {rate: 1 Hz}
