# analysis/: what a run means. metrics/ uses nav/core only; io/ is the only HDF5 code.
add_library(navmc_analysis analysis.cpp)
add_library(navmc::analysis ALIAS navmc_analysis)
target_include_directories(navmc_analysis PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/navmc>)
target_link_libraries(navmc_analysis PUBLIC navmc::nav PRIVATE $<BUILD_INTERFACE:navmc_options>)
include(metrics/sources.cmake OPTIONAL)
include(allan/sources.cmake OPTIONAL)

add_library(navmc_io analysis.cpp)
add_library(navmc::io ALIAS navmc_io)
target_include_directories(navmc_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_io PUBLIC navmc::analysis hdf5::hdf5 PRIVATE $<BUILD_INTERFACE:navmc_options>)
include(io/sources.cmake OPTIONAL)
