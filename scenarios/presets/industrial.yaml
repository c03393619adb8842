# IMU preset "industrial": an industrial-grade MEMS IMU, between the tactical
# and consumer presets.
#
# THIS SET IS ENGINEERING JUDGEMENT, not one published error set. It follows an
# "industrial MEMS" row placed between Groves' tactical and consumer sets
# (accelerometer bias ~3 mg, gyro bias ~100 deg/h, VRW ~300 ug/sqrt(Hz),
# ARW ~0.2 deg/sqrt(h), scale factor ~0.3 %), checked against one datasheet:
#  [D]  Analog Devices ADIS16488 (industrial MEMS IMU) data sheet: ARW
#       0.3 deg/sqrt(h), gyro in-run bias stability 6.5 deg/h, VRW
#       0.029 m/s/sqrt(h) (= 49 ug/sqrt(Hz); the row above is more pessimistic).
#  [A]  Aceinna gnss-ins-sim, imu_model.py: bias instability as a first-order
#       Gauss-Markov process with a 100 s correlation time ('mid-accuracy'
#       accelerometer 5e-5 m/s^2, 'low-accuracy' 2e-4 m/s^2).
#  [G]  P. D. Groves, Principles of GNSS, Inertial, and Multisensor Integrated
#       Navigation Systems, 2nd ed. (2013), MATLAB software: the tactical and
#       consumer sets that bracket this one.
# A datasheet's "in-run bias stability" is the minimum of the Allan deviation;
# it is used here as the Gauss-Markov sigma (as gnss-ins-sim does), whose
# Allan deviation peaks at 0.62 sigma (at tau = 1.9 T), i.e. at 4 deg/h: to
# match the datasheet's Allan minimum instead, set sigma = 6.5 / 0.617 =
# 10.5 deg/h.
# Where no figure is given, the value is the geometric mean of Groves'
# tactical and consumer magnitudes (cross-coupling, G_g, quantization).
# Everything random per trial (1-sigma); no bias random walk or range given.
rate: 100 Hz
accel:
  bias: {sigma: 3 mg}                                      # judgement (row above)
  bias_instability: {sigma: 1.0e-4 m/s^2, correlation_time: 100 s}  # judgement between [A] mid and low
  random_walk: 0 ug/sqrt(h)                                # not given
  noise: 300 ug/sqrt(Hz)                                   # judgement (row above); [D] gives 49 ug/sqrt(Hz)
  scale_factor: {sigma: 3000 ppm}                          # judgement (0.3 %)
  cross_coupling: {sigma: 1500 ppm}                        # geometric mean of [G] tactical ~250 and consumer ~10000 ppm
  quantization: 3.0e-4 m/s                                 # geometric mean of [G] 1e-4 and 1e-3 m/s per 100 Hz sample
  range: 0 g                                               # not given: unlimited
gyro:
  bias: {sigma: 100 deg/h}                                 # judgement (row above)
  bias_instability: {sigma: 6.5 deg/h, correlation_time: 100 s}  # [D] in-run bias stability, [A] correlation time
  random_walk: 0 deg/h/sqrt(h)                             # not given
  noise: 0.2 deg/sqrt(h)                                   # judgement (row above); [D] gives 0.3 deg/sqrt(h)
  scale_factor: {sigma: 3000 ppm}                          # judgement (0.3 %)
  cross_coupling:                                          # geometric mean as for the accelerometers;
    sigma: [[0, 1500 ppm, 1500 ppm], [0, 0, 1500 ppm], [0, 0, 0]]  # upper triangular as in [G]
  g_sensitivity: {sigma: 10 deg/h/g}                       # geometric mean of [G] tactical ~1 and consumer ~100 deg/h/g
  quantization: 6.0e-6 rad                                 # geometric mean of [G] 2e-6 and 2e-5 rad per 100 Hz sample
  range: 0 deg/s                                           # not given: unlimited
