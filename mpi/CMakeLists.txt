# mpi/: the engine's scheduler across MPI ranks (issue 11). It calls the
# engine; the engine never includes it.
# navmc_record_codec: a TrialRecord as flat bytes (no MPI: built and tested in every build).
add_library(navmc_record_codec record_codec.cpp)
target_include_directories(navmc_record_codec PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(navmc_record_codec PUBLIC navmc::analysis PRIVATE $<BUILD_INTERFACE:navmc_options>)
if(NAVMC_MPI)
  # navmc_mpi: the MPI process (rank 0 runs the command, the others serve trials) and its Scheduler.
  # transport: the messages and heartbeats; worker: the other ranks; coordinator: rank 0's
  # coordinator thread (stops, lost ranks), shared by the trial and task schedulers; process: start and end.
  add_library(navmc_mpi transport.cpp worker.cpp coordinator.cpp trial_scheduler.cpp task_scheduler.cpp process.cpp)
  add_library(navmc::mpi ALIAS navmc_mpi)
  target_link_libraries(navmc_mpi PUBLIC navmc::engine PRIVATE navmc_record_codec navmc::analysis_io MPI::MPI_CXX navmc_options)
endif()
