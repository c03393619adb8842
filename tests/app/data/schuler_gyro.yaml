# Free inertial at rest, 45 deg N, heading north: a fixed 0.01 deg/h bias on
# the east-pointing (body y) gyro, nothing else. Schuler test.
name: schuler-gyro
duration: 45 min
trials: 1
seed: 1
trajectory:
  start: {latitude: 45 deg, longitude: 0 deg, height: 0 m, heading: 0 deg}
imu:
  rate: 100 Hz
  preset: ideal
  gyro: {bias: {value: [0, 0.01 deg/h, 0]}}
gnss: {enabled: false}
filter: {states: biases}
output: {rate: 0.1 Hz}
