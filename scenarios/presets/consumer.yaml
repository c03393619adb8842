# IMU preset "consumer": a consumer-grade MEMS IMU (phones, drones, toys;
# "commercial" grade with gyro bias ~0.1 deg/s in El-Sheimy & Youssef,
# "Inertial sensors technologies for navigation applications", Satellite
# Navigation 1:2 (2020), Table 1).
#
# Sources:
#  [G]  P. D. Groves, Principles of GNSS, Inertial, and Multisensor Integrated
#       Navigation Systems, 2nd ed. (Artech House, 2013), companion MATLAB
#       software (BSD licence): the "consumer-grade IMU" error set of
#       Inertial_Demo_3 and INS_GNSS_Demo_7, 8.
#  [A]  Aceinna gnss-ins-sim, imu_model.py, built-in 'low-accuracy' model (from
#       the MEMSIC AHRS380 datasheet): bias instability as a first-order
#       Gauss-Markov process with a 100 s correlation time.
#
# Interpretation (as in tactical.yaml):
#  * Groves' fixed biases, M and G_g are used as per-trial 1-sigma magnitudes
#    (sign dropped); set `value:` to reproduce his deterministic demo errors.
#  * His gyro M is upper triangular (the gyro triad defines the body frame).
#  * Quantization: his 0.1 m/s^2 and 2e-3 rad/s per 100 Hz sample are
#    increment steps of 1e-3 m/s and 2e-5 rad.
#  * No bias random walk or measurement range in the sources: zero (unlimited).
#    Consumer parts saturate well within the dynamics of many vehicles: set
#    imu.gyro.range / imu.accel.range from your datasheet.
rate: 100 Hz   # [G] demos run at 100 Hz
accel:
  bias: {sigma: [9000 ug, 13000 ug, 8000 ug]}              # [G] b_a = [9000, -13000, 8000] ug, as 1-sigma
  bias_instability: {sigma: 2.0e-4 m/s^2, correlation_time: 100 s}  # [A] accel b_drift, b_corr
  random_walk: 0 ug/sqrt(h)                                # not given
  noise: 1000 ug/sqrt(Hz)                                  # [G] VRW
  scale_factor: {sigma: [50000 ppm, 60000 ppm, 20000 ppm]} # [G] |diag M_a|
  cross_coupling:                                          # [G] |off-diagonal M_a|
    sigma: [[0, 15000 ppm, 10000 ppm], [7500 ppm, 0, 12500 ppm], [12500 ppm, 5000 ppm, 0]]
  quantization: 1.0e-3 m/s                                 # [G] 0.1 m/s^2 per 100 Hz sample
  range: 0 g                                               # not given: unlimited
gyro:
  bias: {sigma: [180 deg/h, 260 deg/h, 160 deg/h]}         # [G] b_g = [-180, 260, -160] deg/h, as 1-sigma
  bias_instability: {sigma: 10 deg/h, correlation_time: 100 s}  # [A] gyro b_drift, b_corr
  random_walk: 0 deg/h/sqrt(h)                             # not given
  noise: 1 deg/sqrt(h)                                     # [G] ARW
  scale_factor: {sigma: [40000 ppm, 30000 ppm, 17500 ppm]} # [G] |diag M_g|
  cross_coupling:                                          # [G] |off-diagonal M_g| (upper triangular)
    sigma: [[0, 14000 ppm, 12500 ppm], [0, 0, 7500 ppm], [0, 0, 0]]
  g_sensitivity:                                           # [G] |G_g|, rows = gyros
    sigma: [[90 deg/h/g, 110 deg/h/g, 60 deg/h/g],
            [50 deg/h/g, 190 deg/h/g, 160 deg/h/g],
            [30 deg/h/g, 110 deg/h/g, 130 deg/h/g]]
  quantization: 2.0e-5 rad                                 # [G] 2e-3 rad/s per 100 Hz sample
  range: 0 deg/s                                           # not given: unlimited
