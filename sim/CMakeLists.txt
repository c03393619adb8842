# sim/: truth and sensors. Uses nav/core and nav/ins (the exact increments
# invert the mechanization), never nav/filter; and analysis/allan for the
# Allan deviation of a simulated IMU (imu/imu_allan).
add_library(navmc_sim
  # random/: counter-based random streams (Philox4x32-10) and the ziggurat normal sampler
  random/rng.cpp
  # trajectory/: the truth generator (segments, waypoints, Groves CSV profiles)
  trajectory/truth.cpp
  trajectory/kinematics.cpp
  trajectory/segments.cpp
  trajectory/waypoints.cpp
  trajectory/profile.cpp
  trajectory/generate.cpp
  # imu/: IMU error model (seed (4)) and its Allan-deviation simulation
  imu/imu_model.cpp
  imu/imu_allan.cpp
  # gnss/: GNSS receiver (loosely coupled fixes, lever arm, noise, outages)
  gnss/gnss_model.cpp
  # gnss/: satellites (issue 19): constellation (nominal, YUMA almanac), visibility, ranging errors
  gnss/constellation.cpp
  gnss/visibility.cpp
  gnss/ranging_errors.cpp
  gnss/satellite_receiver.cpp
  # vehicle/: the land vehicle (issue 20): mounting, odometer, stationary periods
  vehicle/vehicle_model.cpp
)
add_library(navmc::sim ALIAS navmc_sim)
target_include_directories(navmc_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_sim PUBLIC navmc::nav_models navmc::analysis PRIVATE $<BUILD_INTERFACE:navmc_options>)
