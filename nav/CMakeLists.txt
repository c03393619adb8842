# nav/: the estimator. Depends on Eigen alone; knows nothing of truth, scenarios or trials.
# navmc_nav_models: Earth, rotations, mechanization, error-state models and the
# loosely coupled measurement, no filter instance; what the scenario loader
# needs (the fuzz target links it alone, tests/fuzz/CMakeLists.txt).
# navmc_nav: those and the filter instances; what a navigation program links.
add_library(navmc_nav_models
  core/cpu.cpp
  core/rotation.cpp
  core/earth.cpp
  ins/mechanization.cpp
  ins/error_state.cpp
  ins/error_model.cpp
  gnss/loosely_coupled.cpp
  # GNSS satellites: geometry and DOP, pseudorange/range-rate model, least-squares fix (issue 19)
  gnss/geometry.cpp
  gnss/ranging.cpp
  gnss/least_squares.cpp
  # land-vehicle aiding: IMU stationarity detector (issue 20)
  aiding/stationarity.cpp
)
target_include_directories(navmc_nav_models PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/navmc>)
target_link_libraries(navmc_nav_models PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:navmc_options>)
target_compile_features(navmc_nav_models PUBLIC cxx_std_20)

add_library(navmc::nav_models ALIAS navmc_nav_models)

add_library(navmc_nav)
# InsGnssFilter<N>, one unit per state capacity (cmake/StateSizes.cmake).
navmc_state_size_units(navmc_nav ins_gnss_filter "nav/filter/ins_gnss_filter_impl.hpp"
  "template class navmc::nav::InsGnssFilter<@N@>;\nNAVMC_FILTER_KERNELS(@N@)")
add_library(navmc::nav ALIAS navmc_nav)
target_link_libraries(navmc_nav PUBLIC navmc_nav_models PRIVATE $<BUILD_INTERFACE:navmc_options>)

# Install: the library and its headers, exported as navmc::nav (see the
# top-level CMakeLists.txt for the package files). Headers keep their
# repository paths under include/navmc, so `#include "nav/core/earth.hpp"`
# works the same in the tree and installed.
set_target_properties(navmc_nav PROPERTIES EXPORT_NAME nav)
set_target_properties(navmc_nav_models PROPERTIES EXPORT_NAME nav_models)
install(TARGETS navmc_nav navmc_nav_models EXPORT navmcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES core/constants.hpp core/cpu.hpp core/earth.hpp core/rotation.hpp DESTINATION include/navmc/nav/core)
install(FILES ins/mechanization.hpp ins/error_state.hpp ins/error_model.hpp DESTINATION include/navmc/nav/ins)
install(FILES gnss/loosely_coupled.hpp gnss/tightly_coupled.hpp gnss/satellite.hpp gnss/geometry.hpp gnss/ranging.hpp gnss/least_squares.hpp DESTINATION include/navmc/nav/gnss)
install(FILES aiding/land_vehicle.hpp aiding/stationarity.hpp DESTINATION include/navmc/nav/aiding)
install(FILES filter/ins_gnss_filter.hpp filter/kalman.hpp DESTINATION include/navmc/nav/filter)
