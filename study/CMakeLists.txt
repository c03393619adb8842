# study/: sweeps and trade studies: the sweep definition (vary, zip, ranges,
# targets), the runner with its partial file and resume, each point's run and
# its task payload (for another process), the table; and the two result
# layouts a point writes: a run's metadata and the budget file of a
# covariance analysis. Uses engine, config and analysis/io; never the command
# line (the caller injects how a point's trials run, the task scheduler and
# the stop flag, and prints what it is told).
add_library(navmc_study
  sweep_definition.cpp
  sweep_table.cpp
  run_metadata.cpp
  budget_file.cpp
  sweep_point.cpp
  sweep_runner.cpp
)
add_library(navmc::study ALIAS navmc_study)
target_include_directories(navmc_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(navmc_study PUBLIC navmc::config navmc::engine navmc::analysis_io
  PRIVATE $<BUILD_INTERFACE:navmc_options>)
