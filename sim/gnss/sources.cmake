# sim/gnss: GNSS receiver (loosely coupled fixes, lever arm, noise, outages).
target_sources(navmc_sim PRIVATE ${CMAKE_CURRENT_LIST_DIR}/gnss_model.cpp)
