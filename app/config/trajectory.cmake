# The scenario's `trajectory:` block (sim::TrajectorySpec).
target_sources(navmc_app PRIVATE ${CMAKE_CURRENT_LIST_DIR}/trajectory_config.cpp)
