# analysis/: what a run means. metrics/ and allan/ use nav/core only (Eigen);
# io/ is the only HDF5 code, in its .cpp files, and the text formats.
add_library(navmc_analysis
  # metrics/: statistics with consistency bounds, the consistency checks
  metrics/chi_square.cpp
  metrics/epoch_statistics.cpp
  metrics/format.cpp
  metrics/consistency.cpp
  metrics/ensemble.cpp
  metrics/checks.cpp
  # allan/: overlapping Allan deviation and theoretical curves
  allan/allan.cpp
  allan/allan_fit.cpp
  # the IMU model fitted to a static log (navmc allan --fit)
  allan/imu_fit.cpp
)
add_library(navmc::analysis ALIAS navmc_analysis)
target_include_directories(navmc_analysis PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/navmc>)
target_link_libraries(navmc_analysis PUBLIC navmc::nav_models PRIVATE $<BUILD_INTERFACE:navmc_options>)

# Install: the statistics library (metrics/, allan/; Eigen and navmc::nav only)
# and its headers, exported as navmc::analysis. navmc_analysis_io (HDF5) stays internal.
set_target_properties(navmc_analysis PROPERTIES EXPORT_NAME analysis)
install(TARGETS navmc_analysis EXPORT navmcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES metrics/checks.hpp metrics/chi_square.hpp metrics/consistency.hpp metrics/ensemble.hpp
  metrics/epoch_statistics.hpp metrics/format.hpp
  DESTINATION include/navmc/analysis/metrics)
install(FILES allan/allan.hpp allan/allan_fit.hpp allan/imu_fit.hpp DESTINATION include/navmc/analysis/allan)

# analysis/io: result files (RAII wrapper over the HDF5 C API, atomic files, the run layout,
# the fitted IMU model's datasets) and beside them the text formats peers read:
# KF-GINS and CSV (nav_text), static IMU logs (imu_log).
add_library(navmc_analysis_io
  io/h5.cpp
  io/run_file.cpp
  io/allan_file.cpp
  io/temp_file.cpp
  io/rewrite.cpp
  io/nav_text.cpp
  io/imu_log.cpp
)
add_library(navmc::analysis_io ALIAS navmc_analysis_io)
target_include_directories(navmc_analysis_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# HDF5 is PRIVATE: no header of analysis/io includes it (h5::Id is its hid_t).
target_link_libraries(navmc_analysis_io PUBLIC navmc::analysis PRIVATE hdf5::hdf5 $<BUILD_INTERFACE:navmc_options>)
