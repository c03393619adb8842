# nav/: the estimator. Depends on Eigen alone; knows nothing of truth, scenarios or trials.
add_library(navmc_nav
  core/rotation.cpp
  core/earth.cpp
  ins/mechanization.cpp
  # NAV-FILTER-SOURCES (error-state model, GNSS measurement models, filter)
)
add_library(navmc::nav ALIAS navmc_nav)
target_include_directories(navmc_nav PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/navmc>)
target_link_libraries(navmc_nav PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:navmc_options>)
target_compile_features(navmc_nav PUBLIC cxx_std_20)
include(filter/sources.cmake OPTIONAL)
