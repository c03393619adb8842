# study/: sweeps and trade studies: the sweep definition (vary, zip, ranges,
# targets) and the table. Uses engine, config and analysis/io; never the
# command line.
add_library(navmc_study
  sweep_definition.cpp
  sweep_table.cpp
)
add_library(navmc::study ALIAS navmc_study)
target_include_directories(navmc_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(navmc_study PUBLIC navmc::config navmc::engine navmc::analysis_io
  PRIVATE $<BUILD_INTERFACE:navmc_options>)
