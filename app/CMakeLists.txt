# app/: the composition root. navmc_app: the configuration tree, units and
# section parsers; navmc_runner: scenario, runner, commands.
# Scenario loading (the only yaml-cpp code), the
# Monte-Carlo runner (OpenMP), the command line (the only CLI11 code).
add_library(navmc_app
  config/units.cpp
  config/node.cpp
  config/checks_config.cpp
)
add_library(navmc::app ALIAS navmc_app)
target_include_directories(navmc_app PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(navmc_app PUBLIC navmc::nav navmc::sim navmc::analysis navmc::io yaml-cpp OpenMP::OpenMP_CXX
  PRIVATE $<BUILD_INTERFACE:navmc_options>)
target_compile_definitions(navmc_app PUBLIC
  NAVMC_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  NAVMC_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")
include(config/trajectory.cmake OPTIONAL)
include(config/sensors.cmake OPTIONAL)

# The engine: scenario assembly, Monte-Carlo runner, subcommands.
add_library(navmc_runner scenario.cpp runner.cpp commands.cpp check_report.cpp sweep.cpp sweep_definition.cpp sweep_table.cpp bench.cpp effective.cpp)
add_library(navmc::runner ALIAS navmc_runner)
target_link_libraries(navmc_runner PUBLIC navmc::app PRIVATE navmc_options)

add_executable(navmc main.cpp)
target_link_libraries(navmc PRIVATE navmc::runner CLI11::CLI11 navmc_options)
set_target_properties(navmc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)

# MPI (issue 11, -DNAVMC_MPI=ON): the same navmc with app/mpi/ linked in; the
# hooks in runner.cpp and main.cpp are compiled only with NAVMC_MPI defined.
if(NAVMC_MPI)
  target_sources(navmc_runner PRIVATE mpi/distributed.cpp mpi/record_codec.cpp)
  target_link_libraries(navmc_runner PRIVATE MPI::MPI_CXX)
  target_compile_definitions(navmc_runner PRIVATE NAVMC_MPI=1)
  target_compile_definitions(navmc PRIVATE NAVMC_MPI=1)
endif()
