# app/: the command line. navmc_config: the configuration language (units,
# the YAML node with file:line errors, the section parsers: the only yaml-cpp
# code); navmc_cli: loading scenarios, the subcommands, tables, progress;
# navmc: the executable (the only CLI11 code).
add_library(navmc_config
  config/units.cpp
  config/node.cpp
  config/sensors_config.cpp
  config/vehicle_config.cpp
  config/trajectory_config.cpp
  config/checks_config.cpp
)
add_library(navmc::config ALIAS navmc_config)
target_include_directories(navmc_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_config PUBLIC navmc::sim yaml-cpp PRIVATE $<BUILD_INTERFACE:navmc_options>)

add_library(navmc_cli
  scenario.cpp
  effective.cpp
  lint.cpp
  check_report.cpp
  run.cpp
  budget.cpp
  interop.cpp
  allan_fit.cpp
  commands.cpp
  sweep.cpp
  sweep_definition.cpp
  sweep_table.cpp
  bench.cpp
)
add_library(navmc::cli ALIAS navmc_cli)
target_include_directories(navmc_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(navmc_cli PUBLIC navmc::config navmc::engine navmc::analysis_io PRIVATE navmc_options)
target_compile_definitions(navmc_cli PUBLIC
  NAVMC_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  NAVMC_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")

add_executable(navmc main.cpp)
target_link_libraries(navmc PRIVATE navmc::cli CLI11::CLI11 navmc_options)
set_target_properties(navmc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)

# MPI (issue 11, -DNAVMC_MPI=ON): the same navmc with mpi/ linked in; the
# hooks in main.cpp and commands.cpp are compiled only with NAVMC_MPI defined.
if(NAVMC_MPI)
  target_link_libraries(navmc PRIVATE navmc::mpi)
  target_link_libraries(navmc_cli PRIVATE navmc::mpi)
  target_compile_definitions(navmc_cli PRIVATE NAVMC_MPI=1)
  target_compile_definitions(navmc PRIVATE NAVMC_MPI=1)
endif()
