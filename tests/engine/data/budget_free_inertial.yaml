# Free inertial at rest, level, heading north, 60 s: the closed forms of a
# constant accelerometer bias (b t^2 / 2), a constant gyro bias (tilt eps t,
# position g eps t^3 / 6) and velocity random walk (N t^1.5 / sqrt(3)), short
# against the Schuler period (84 min).
name: budget-free-inertial
duration: 60 s
trials: 1
seed: 1
trajectory:
  start: {latitude: 45 deg, longitude: 0 deg, height: 0 m, heading: 0 deg}
imu:
  rate: 100 Hz
  preset: ideal
  accel: {bias: {sigma: 1 mg}, noise: 100 ug/sqrt(Hz)}
  gyro: {bias: {sigma: 10 deg/h}}
gnss: {enabled: false}
filter: {states: biases}
output: {rate: 1 Hz}
