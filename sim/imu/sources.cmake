# sim/imu: IMU error model (seed (4)) and its Allan-deviation simulation.
# simulate_allan uses the ADEV math of analysis/allan (which depends on nav/core only).
target_sources(navmc_sim PRIVATE ${CMAKE_CURRENT_LIST_DIR}/imu_model.cpp ${CMAKE_CURRENT_LIST_DIR}/imu_allan.cpp)
target_link_libraries(navmc_sim PUBLIC navmc::analysis)
