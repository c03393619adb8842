// The MPI process's state, shared by the files of mpi/ (an internal header:
// app/ includes only distributed.hpp). Defined in process.cpp, beside
// run_process, which fills it at start-up and reads it at the end of the job.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "mpi/distributed.hpp"

namespace navmc::mpi {

struct World {
  int rank = 0;
  int size = 1;
  bool dirty = false;              // a distributed run ended abnormally: workers may be mid-block or lost
  bool stop_answered = false;      // after a stop, every worker at work answered it (the job can end cleanly)
  bool quit_received = false;      // a worker got kQuit
  bool coordinator_stuck = false;  // rank 0's coordinator is inside an MPI call that may never return
  std::int64_t last_job = 0;
  std::vector<std::string> hosts;  // processor name of each rank
  double rank_timeout = kDefaultRankTimeout;  // a worker silent for longer is declared lost [s]
};
extern World g_world;
extern ProcessHooks g_hooks;

/// The flag SIGINT / SIGTERM set (the command line's).
inline std::atomic<bool>& stop_flag() { return *g_hooks.stop; }

/// The processor name of `rank` ("?" when unknown).
[[nodiscard]] std::string host_of(int rank);

/// Prints an error line now (rank 0's threads), remembering it so that the
/// command line's error_line does not print it a second time (already_reported).
void report_now(const std::string& message);

}  // namespace navmc::mpi
