# config/: the scenario loader, the configuration language of navmc: units at
# the edge, the YAML node with file:line errors, one parser per section
# (*_config.cpp), the loader (includes, presets, --set, the filter's matched
# models), `navmc check`'s effective values and the model lint, and the YAML
# of the interop formats (recorded data's initial state and KF-GINS
# configuration, the fitted IMU model's imu: block). The only yaml-cpp code.
# Uses engine (its specs), sim, nav and analysis/io (the formats' files); used
# by study/, app/ and the tests, never the command line.
set(navmc_config_sources
  units.cpp
  node.cpp
  rates.cpp
  sensors_config.cpp
  vehicle_config.cpp
  trajectory_config.cpp
  initial_errors_config.cpp
  filter_config.cpp
  checks_config.cpp
  scenario.cpp
  effective.cpp
  lint.cpp
  recorded_data.cpp
  imu_fit_config.cpp
)
add_library(navmc_config ${navmc_config_sources})
add_library(navmc::config ALIAS navmc_config)
target_include_directories(navmc_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_config PUBLIC navmc::engine navmc::analysis_io PRIVATE yaml-cpp $<BUILD_INTERFACE:navmc_options>)
# Where the installed presets are (preset_search_path).
target_compile_definitions(navmc_config PRIVATE NAVMC_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# The sources by path, for the fuzz target (tests/fuzz), which compiles the
# loader without the engine's filter and trial instances.
list(TRANSFORM navmc_config_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(NAVMC_CONFIG_SOURCES ${navmc_config_sources} PARENT_SCOPE)
