# IMU preset "marine": a marine (ship) inertial navigator, navigation grade or
# better, leaning towards the "strategic" column of El-Sheimy & Youssef,
# "Inertial sensors technologies for navigation applications", Satellite
# Navigation 1:2 (2020), Table 1: gyro bias 0.0001-0.001 deg/h, free-inertial
# drift 30-100 m/h (navigation grade: < 0.01 deg/h, ~1 nmi/h).
#
# THIS SET IS ENGINEERING JUDGEMENT placed between Groves' aviation set and the
# strategic column; no single published error set is reproduced:
#  [E]  El-Sheimy & Youssef (2020), Table 1 (gyro bias ranges).
#  [G]  P. D. Groves, Principles of GNSS, Inertial, and Multisensor Integrated
#       Navigation Systems, 2nd ed. (2013), MATLAB software: the aviation-grade
#       set (Inertial_Demo_2) that this one improves on.
# Choices: gyro turn-on and in-run biases inside [E]'s strategic range, long
# correlation times (slow thermal drift of a ship's INS); ARW, VRW, scale
# factors and cross-couplings a factor 2-4 better than [G] aviation; [G]
# aviation quantization (per 100 Hz sample: 5e-5 m/s^2, 1e-6 rad/s -> 5e-7 m/s,
# 1e-8 rad per increment); no g-dependent gyro bias, random walk or range.
rate: 100 Hz
accel:
  bias: {sigma: 10 ug}                                     # judgement (3x better than [G] aviation ~30 ug)
  bias_instability: {sigma: 2 ug, correlation_time: 1 h}   # judgement
  random_walk: 0 ug/sqrt(h)                                # not given
  noise: 10 ug/sqrt(Hz)                                    # judgement ([G] aviation 20 ug/sqrt(Hz))
  scale_factor: {sigma: 50 ppm}                            # judgement ([G] aviation ~100 ppm)
  cross_coupling: {sigma: 30 ppm}                          # judgement ([G] aviation ~40-120 ppm)
  quantization: 5.0e-7 m/s                                 # [G] aviation
  range: 0 g                                               # not given: unlimited
gyro:
  bias: {sigma: 0.0005 deg/h}                              # [E] strategic 0.0001-0.001 deg/h
  bias_instability: {sigma: 0.0003 deg/h, correlation_time: 4 h}  # judgement inside [E] strategic
  random_walk: 0 deg/h/sqrt(h)                             # not given
  noise: 0.0005 deg/sqrt(h)                                # judgement ([G] aviation 0.002 deg/sqrt(h))
  scale_factor: {sigma: 3 ppm}                             # judgement ([G] aviation 6-8 ppm)
  cross_coupling:                                          # judgement ([G] aviation 60-120 ppm), upper triangular
    sigma: [[0, 30 ppm, 30 ppm], [0, 0, 30 ppm], [0, 0, 0]]
  g_sensitivity: {sigma: 0 deg/h/g}                        # as [G] aviation
  quantization: 1.0e-8 rad                                 # [G] aviation
  range: 0 deg/s                                           # not given: unlimited
