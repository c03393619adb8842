# app/: the command line. navmc_cli: the subcommands (run, check, allan and
# --fit, budget, export, replay, sweep, plot), their tables and progress, and
# the report of the checks; navmc_bench_harness: `navmc bench` (timing runs,
# child processes for the memory runs); navmc: the executable (the only
# CLI11 code). The loader is config/'s, the sweeps' pieces study/'s.
add_library(navmc_cli
  check_report.cpp
  run.cpp
  budget.cpp
  interop.cpp
  allan_fit.cpp
  commands.cpp
  sweep.cpp
)
add_library(navmc::cli ALIAS navmc_cli)
target_include_directories(navmc_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(navmc_cli PUBLIC navmc::study navmc::config navmc::engine navmc::analysis_io PRIVATE navmc_options)
target_compile_definitions(navmc_cli PRIVATE NAVMC_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")

# The bench harness: its own target, linked by the executable.
add_library(navmc_bench_harness bench/bench.cpp)
target_link_libraries(navmc_bench_harness PUBLIC navmc::cli PRIVATE navmc_options)
target_compile_definitions(navmc_bench_harness PRIVATE NAVMC_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

add_executable(navmc main.cpp)
target_link_libraries(navmc PRIVATE navmc::cli navmc_bench_harness CLI11::CLI11 navmc_options)
set_target_properties(navmc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)

# MPI (issue 11, -DNAVMC_MPI=ON): the same navmc with mpi/ linked in; the
# hooks in main.cpp and commands.cpp are compiled only with NAVMC_MPI defined.
if(NAVMC_MPI)
  target_link_libraries(navmc PRIVATE navmc::mpi)
  target_link_libraries(navmc_cli PRIVATE navmc::mpi)
  target_compile_definitions(navmc_cli PRIVATE NAVMC_MPI=1)
  target_compile_definitions(navmc PRIVATE NAVMC_MPI=1)
endif()
