# IMU preset "ideal": no error at all. The output increments are the true ones,
# bit for bit. Useful to check a trajectory, the mechanization or the filter
# alone, and as a blank template: every key of an imu: block appears below
# with the value that switches its term off. Copy this file, or pick it with
#   imu: {preset: ideal, rate: 100 Hz}
# and switch on single terms, e.g. imu.gyro.bias.value: [10 deg/h, 0, 0].
#
# Key meanings (scenario units are converted to SI when the file is read):
#   bias              turn-on bias; each trial draws value + sigma * n, n ~ N(0, 1) per axis
#   bias_instability  in-run first-order Gauss-Markov bias: stationary sigma, correlation time
#   random_walk       bias random walk root-PSD (gyro rate random walk, accel acceleration random walk)
#   noise             white-noise root-PSD (gyro angle random walk, accel velocity random walk)
#   scale_factor      diagonal of M; value + sigma * n per axis
#   cross_coupling    off-diagonal of M (misalignment, non-orthogonality); rows are the sensors
#   g_sensitivity     G_g, g-dependent gyro bias; rows are the gyros
#   quantization      step of the output increment (m/s, rad), residual carried to the next sample
#   range             measurement range (max |specific force|, max |rate|); 0 = unlimited
rate: 100 Hz
accel:
  bias: {sigma: 0 ug, value: 0 ug}
  bias_instability: {sigma: 0 ug, correlation_time: 100 s}
  random_walk: 0 ug/sqrt(h)
  noise: 0 ug/sqrt(Hz)
  scale_factor: {sigma: 0 ppm, value: 0 ppm}
  cross_coupling: {sigma: 0 ppm, value: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
  quantization: 0 m/s
  range: 0 g
gyro:
  bias: {sigma: 0 deg/h, value: 0 deg/h}
  bias_instability: {sigma: 0 deg/h, correlation_time: 100 s}
  random_walk: 0 deg/h/sqrt(h)
  noise: 0 deg/sqrt(h)
  scale_factor: {sigma: 0 ppm, value: 0 ppm}
  cross_coupling: {sigma: 0 ppm, value: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
  g_sensitivity: {sigma: 0 deg/h/g, value: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
  quantization: 0 rad
  range: 0 deg/s
