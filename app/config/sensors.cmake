# The scenario's imu: and gnss: blocks (sim::ImuSpec, sim::GnssSpec).
target_sources(navmc_app PRIVATE ${CMAKE_CURRENT_LIST_DIR}/sensors_config.cpp)
