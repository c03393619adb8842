# Sensor layer: random streams, IMU error model, GNSS receiver, Allan variance.
navmc_test(test_sensors
  SOURCES sim/test_random.cpp sim/test_imu.cpp sim/test_gnss.cpp sim/test_allan.cpp
  LIBS navmc::sim navmc::analysis OpenMP::OpenMP_CXX)
# The scenario's imu: and gnss: blocks and the preset files.
navmc_test(test_sensors_config SOURCES app/test_sensors_config.cpp LIBS navmc::app)
