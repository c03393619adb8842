# analysis/: what a run means. metrics/ uses nav/core only; io/ is the only HDF5 code.
add_library(navmc_analysis analysis.cpp)
add_library(navmc::analysis ALIAS navmc_analysis)
target_include_directories(navmc_analysis PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/navmc>)
target_link_libraries(navmc_analysis PUBLIC navmc::nav PRIVATE $<BUILD_INTERFACE:navmc_options>)
include(metrics/sources.cmake OPTIONAL)
include(allan/sources.cmake OPTIONAL)

# Install: the statistics library (metrics/, allan/; Eigen and navmc::nav only)
# and its headers, exported as navmc::analysis. navmc_io (HDF5) stays internal.
set_target_properties(navmc_analysis PROPERTIES EXPORT_NAME analysis)
install(TARGETS navmc_analysis EXPORT navmcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES metrics/checks.hpp metrics/chi_square.hpp metrics/consistency.hpp metrics/ensemble.hpp
  metrics/epoch_statistics.hpp metrics/format.hpp
  DESTINATION include/navmc/analysis/metrics)
install(FILES allan/allan.hpp DESTINATION include/navmc/analysis/allan)

add_library(navmc_io analysis.cpp)
add_library(navmc::io ALIAS navmc_io)
target_include_directories(navmc_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_io PUBLIC navmc::analysis hdf5::hdf5 PRIVATE $<BUILD_INTERFACE:navmc_options>)
include(io/sources.cmake OPTIONAL)
