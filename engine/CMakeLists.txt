# engine/: the Monte-Carlo engine. The filter's beliefs, one trial, the
# ensemble (trial blocks on OpenMP threads reduced in trial order; the
# scheduler injected: mpi/ spreads the blocks over ranks). Uses nav, sim and
# analysis (metrics); never the command line, YAML or MPI.
add_library(navmc_engine
  scenario.cpp
  gnss_sky.cpp
  beliefs.cpp
  step_loop.cpp
  trial_sensors.cpp
  trial.cpp
  ensemble.cpp
  covariance.cpp
  replay.cpp
  truth_cache.cpp
)
# The trial of each state capacity, one unit each (cmake/StateSizes.cmake).
navmc_state_size_units(navmc_engine trial "engine/trial_impl.hpp"
  "template void navmc::engine::detail::run_trial_n<@N@>(const navmc::engine::TrialContext&, std::int64_t, navmc::analysis::TrialRecord&, const std::atomic<bool>*);")
add_library(navmc::engine ALIAS navmc_engine)
target_include_directories(navmc_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_engine PUBLIC navmc::nav navmc::sim navmc::analysis OpenMP::OpenMP_CXX
  PRIVATE $<BUILD_INTERFACE:navmc_options>)
