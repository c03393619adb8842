# IMU preset "tactical": a tactical-grade IMU (FOG or high-end MEMS; free-inertial
# drift of the order of 10-20 nmi/h, gyro bias 1-10 deg/h in El-Sheimy & Youssef,
# "Inertial sensors technologies for navigation applications", Satellite
# Navigation 1:2 (2020), Table 1).
#
# Sources:
#  [G]  P. D. Groves, Principles of GNSS, Inertial, and Multisensor Integrated
#       Navigation Systems, 2nd ed. (Artech House, 2013), companion MATLAB
#       software (BSD licence): the "tactical-grade IMU" error set of
#       Inertial_Demo_1 and INS_GNSS_Demo_1-4, 9-11.
#  [A]  Aceinna gnss-ins-sim, imu_model.py, built-in 'mid-accuracy' model (partly
#       from the IMU381): bias instability as a first-order Gauss-Markov process
#       with a 100 s correlation time.
#
# Interpretation:
#  * Groves' demos apply FIXED biases, scale factors, cross-couplings and G_g.
#    A Monte-Carlo preset draws them per trial, so the magnitudes of his values
#    are used here as 1-sigma per axis / per element (sign dropped). To rerun
#    his exact deterministic errors, set `value:` instead (e.g. accel bias
#    value [900 ug, -1300 ug, 800 ug]) and sigma 0.
#  * His gyro M is upper triangular: the body frame is defined by the gyro
#    triad (x along the x gyro, y in the plane of the x and y gyros), so the
#    elements below the diagonal are zero by construction; kept as zero sigmas.
#  * His quantization levels (1e-2 m/s^2, 2e-4 rad/s) are steps of the rate
#    output of a 100 Hz IMU with the residual carried. navmc quantizes the
#    increments, so the steps are 1e-2 m/s^2 x 0.01 s = 1e-4 m/s and
#    2e-4 rad/s x 0.01 s = 2e-6 rad per increment, whatever imu.rate is set to
#    (a fixed LSB of the increment output).
#  * Neither source gives a bias random walk for the sensor (Groves' demos
#    tune their filters with bias PSDs, e.g. 2e-12 rad^2/s^3, deliberately
#    pessimistic: as truth it would reach 17 deg/h after 1 h); the in-run
#    variation is the Gauss-Markov bias instability. Nor does either give a
#    measurement range: range 0 (unlimited); set it from your datasheet.
rate: 100 Hz   # [G] demos run at 100 Hz; override in the scenario (imu.rate)
accel:
  bias: {sigma: [900 ug, 1300 ug, 800 ug]}                 # [G] b_a = [900, -1300, 800] ug, as 1-sigma
  bias_instability: {sigma: 5.0e-5 m/s^2, correlation_time: 100 s}  # [A] accel b_drift, b_corr
  random_walk: 0 ug/sqrt(h)                                # not given (see above)
  noise: 100 ug/sqrt(Hz)                                   # [G] accelerometer noise root-PSD (VRW)
  scale_factor: {sigma: [500 ppm, 600 ppm, 450 ppm]}       # [G] |diag M_a|
  cross_coupling:                                          # [G] |off-diagonal M_a|, rows = accelerometers
    sigma: [[0, 300 ppm, 200 ppm], [150 ppm, 0, 250 ppm], [250 ppm, 100 ppm, 0]]
  quantization: 1.0e-4 m/s                                 # [G] 1e-2 m/s^2 per 100 Hz sample
  range: 0 g                                               # not given: unlimited
gyro:
  bias: {sigma: [9 deg/h, 13 deg/h, 8 deg/h]}              # [G] b_g = [-9, 13, -8] deg/h, as 1-sigma
  bias_instability: {sigma: 3.5 deg/h, correlation_time: 100 s}  # [A] gyro b_drift, b_corr
  random_walk: 0 deg/h/sqrt(h)                             # not given (see above)
  noise: 0.01 deg/sqrt(h)                                  # [G] gyro noise root-PSD (ARW)
  scale_factor: {sigma: [400 ppm, 300 ppm, 350 ppm]}       # [G] |diag M_g|
  cross_coupling:                                          # [G] |off-diagonal M_g| (upper triangular)
    sigma: [[0, 300 ppm, 250 ppm], [0, 0, 150 ppm], [0, 0, 0]]
  g_sensitivity:                                           # [G] |G_g|, rows = gyros
    sigma: [[0.9 deg/h/g, 1.1 deg/h/g, 0.6 deg/h/g],
            [0.5 deg/h/g, 1.9 deg/h/g, 1.6 deg/h/g],
            [0.3 deg/h/g, 1.1 deg/h/g, 1.3 deg/h/g]]
  quantization: 2.0e-6 rad                                 # [G] 2e-4 rad/s per 100 Hz sample
  range: 0 deg/s                                           # not given: unlimited
