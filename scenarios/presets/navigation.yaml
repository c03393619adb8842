# IMU preset "navigation": a navigation-grade (aviation) IMU, ring-laser or
# high-end fibre-optic gyros; free-inertial drift ~1 nmi/h and gyro bias
# < 0.01 deg/h in El-Sheimy & Youssef, "Inertial sensors technologies for
# navigation applications", Satellite Navigation 1:2 (2020), Table 1.
#
# Sources:
#  [G]  P. D. Groves, Principles of GNSS, Inertial, and Multisensor Integrated
#       Navigation Systems, 2nd ed. (Artech House, 2013), companion MATLAB
#       software (BSD licence): the "aviation-grade IMU" error set of
#       Inertial_Demo_2 and INS_GNSS_Demo_5, 6, 12 (no g-dependent gyro bias).
#  [A]  Aceinna gnss-ins-sim, imu_model.py, built-in 'high-accuracy' model
#       (partly from the HG9900): accelerometer bias instability 3.6e-6 m/s^2,
#       first-order Gauss-Markov, 100 s correlation time.
#  [E]  El-Sheimy & Youssef (2020), Table 1, as above.
#
# Interpretation (as in tactical.yaml):
#  * Groves' fixed biases and M are used as per-trial 1-sigma magnitudes (sign
#    dropped); set `value:` to reproduce his deterministic demo errors. His
#    gyro M is upper triangular (the gyro triad defines the body frame).
#  * Quantization: his 5e-5 m/s^2 and 1e-6 rad/s per 100 Hz sample are
#    increment steps of 5e-7 m/s and 1e-8 rad.
#  * Gyro bias instability: ENGINEERING JUDGEMENT. [A]'s 'high-accuracy' gyro
#    figure (0.1 deg/h) is above the navigation-grade bound of [E] (< 0.01 deg/h)
#    and would dominate Groves' 0.002 deg/sqrt(h) ARW; 0.003 deg/h with a 1 h
#    correlation time is used instead, inside [E]'s bound.
#  * No bias random walk or measurement range in the sources: zero (unlimited).
rate: 100 Hz   # [G] demos run at 100 Hz
accel:
  bias: {sigma: [30 ug, 45 ug, 26 ug]}                     # [G] b_a = [30, -45, 26] ug, as 1-sigma
  bias_instability: {sigma: 3.6e-6 m/s^2, correlation_time: 100 s}  # [A] accel b_drift, b_corr
  random_walk: 0 ug/sqrt(h)                                # not given
  noise: 20 ug/sqrt(Hz)                                    # [G] VRW
  scale_factor: {sigma: [100 ppm, 120 ppm, 90 ppm]}        # [G] |diag M_a|
  cross_coupling:                                          # [G] |off-diagonal M_a|
    sigma: [[0, 120 ppm, 80 ppm], [60 ppm, 0, 100 ppm], [100 ppm, 40 ppm, 0]]
  quantization: 5.0e-7 m/s                                 # [G] 5e-5 m/s^2 per 100 Hz sample
  range: 0 g                                               # not given: unlimited
gyro:
  bias: {sigma: [0.0009 deg/h, 0.0013 deg/h, 0.0008 deg/h]}  # [G] b_g = [-0.0009, 0.0013, -0.0008] deg/h
  bias_instability: {sigma: 0.003 deg/h, correlation_time: 1 h}  # judgement inside [E] (see above)
  random_walk: 0 deg/h/sqrt(h)                             # not given
  noise: 0.002 deg/sqrt(h)                                 # [G] ARW (also [A] 'high-accuracy')
  scale_factor: {sigma: [8 ppm, 6 ppm, 7 ppm]}             # [G] |diag M_g|
  cross_coupling:                                          # [G] |off-diagonal M_g| (upper triangular)
    sigma: [[0, 120 ppm, 100 ppm], [0, 0, 60 ppm], [0, 0, 0]]
  g_sensitivity: {sigma: 0 deg/h/g}                        # [G] aviation set: G_g = 0
  quantization: 1.0e-8 rad                                 # [G] 1e-6 rad/s per 100 Hz sample
  range: 0 deg/s                                           # not given: unlimited
