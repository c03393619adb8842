# sim/: truth and sensors. Uses nav/core and nav/ins, never nav/filter.
add_library(navmc_sim sim.cpp)
add_library(navmc::sim ALIAS navmc_sim)
target_include_directories(navmc_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_sim PUBLIC navmc::nav PRIVATE $<BUILD_INTERFACE:navmc_options>)
# Each part lists its own sources (target_sources(navmc_sim PRIVATE ...)).
include(random/sources.cmake OPTIONAL)
include(trajectory/sources.cmake OPTIONAL)
include(imu/sources.cmake OPTIONAL)
include(gnss/sources.cmake OPTIONAL)
