# app/: the composition root. Scenario loading (the only yaml-cpp code), the
# Monte-Carlo runner (OpenMP), the command line (the only CLI11 code).
add_library(navmc_app
  config/units.cpp
  config/node.cpp
  # APP-SOURCES
)
add_library(navmc::app ALIAS navmc_app)
target_include_directories(navmc_app PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(navmc_app PUBLIC navmc::nav navmc::sim navmc::analysis navmc::io yaml-cpp OpenMP::OpenMP_CXX
  PRIVATE $<BUILD_INTERFACE:navmc_options>)
target_compile_definitions(navmc_app PUBLIC NAVMC_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
include(config/trajectory.cmake OPTIONAL)
include(config/sensors.cmake OPTIONAL)

# APP-EXECUTABLE
