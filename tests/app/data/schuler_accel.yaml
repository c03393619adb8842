# Free inertial at rest, 45 deg N, heading north: a fixed 100 ug bias on the
# north-pointing (body x) accelerometer, nothing else. Schuler test.
name: schuler-accel
duration: 45 min
trials: 1
seed: 1
trajectory:
  start: {latitude: 45 deg, longitude: 0 deg, height: 0 m, heading: 0 deg}
imu:
  rate: 100 Hz
  preset: ideal
  accel: {bias: {value: [100 ug, 0, 0]}}
gnss: {enabled: false}
filter: {states: biases}
output: {rate: 0.1 Hz}
