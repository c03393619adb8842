// The MPI process: start-up (MPI with MPI_THREAD_SERIALIZED, errors
// returned, every rank's host), rank 0's command or a worker's service, and
// the job's end (rank 0's status is every rank's; a job that ended dirty is
// aborted).
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "mpi/distributed.hpp"
#include "mpi/process.hpp"
#include "mpi/transport.hpp"
#include "mpi/worker.hpp"

namespace navmc::mpi {

World g_world;
ProcessHooks g_hooks;

namespace {

std::mutex g_reported_mutex;
std::string g_reported;  // an error line this layer printed itself

// Every rank's processor name, for the lost-rank message.
void gather_hosts() {
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int len = 0;
  MPI_Get_processor_name(name, &len);
  std::vector<char> all(static_cast<std::size_t>(g_world.size) * MPI_MAX_PROCESSOR_NAME, '\0');
  MPI_Gather(name, MPI_MAX_PROCESSOR_NAME, MPI_CHAR, all.data(), MPI_MAX_PROCESSOR_NAME, MPI_CHAR, 0, MPI_COMM_WORLD);
  for (int r = 0; r < g_world.size; ++r)
    g_world.hosts.emplace_back(all.data() + static_cast<std::size_t>(r) * MPI_MAX_PROCESSOR_NAME);
}

// Rank 0 of a job of several ranks, after the command returned `status`: ends the job.
int end_job(int status) {
  std::fflush(stdout);
  std::fflush(stderr);
  if (stop_flag().load()) {  // stopped: the finished work is written; the workers wait for this
    if (g_world.coordinator_stuck) std::_Exit(status);  // MPI is blocked: leave without it
    for (int w = 1; w < g_world.size; ++w) {
      Out q;
      q.i64(status);
      try {
        send(q.bytes(), w, kQuit);
      } catch (const std::exception&) {  // a dead rank
      }
    }
    // Every rank answered the stop: end the job normally (mpirun then exits
    // at once). Otherwise a rank may be dead: leave without MPI_Finalize.
    if (!g_world.stop_answered) return status;
    MPI_Finalize();
    return status;
  }
  if (g_world.dirty) {  // workers may be mid-block, blocked sending, or lost: end them
    MPI_Abort(MPI_COMM_WORLD, status);
    return status;
  }
  for (int w = 1; w < g_world.size; ++w) {
    Out q;
    q.i64(status);
    try {
      send(q.bytes(), w, kQuit);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "navmc: error: %s\n", e.what());
      MPI_Abort(MPI_COMM_WORLD, g_hooks.exit_runtime);
      return g_hooks.exit_runtime;
    }
  }
  MPI_Finalize();
  return status;
}

}  // namespace

std::string host_of(int rank) {
  return rank >= 0 && static_cast<std::size_t>(rank) < g_world.hosts.size() ? g_world.hosts[static_cast<std::size_t>(rank)]
                                                                           : std::string("?");
}

void report_now(const std::string& message) {
  {
    const std::lock_guard<std::mutex> lk(g_reported_mutex);
    g_reported = message;
  }
  std::fprintf(stderr, "navmc: error: %s\n", message.c_str());
  std::fflush(stderr);
}

bool already_reported(const std::string& message) {
  const std::lock_guard<std::mutex> lk(g_reported_mutex);
  return !g_reported.empty() && message == g_reported;
}

void set_rank_timeout(double seconds) { g_world.rank_timeout = seconds; }

int run_process(int argc, char** argv, const ProcessHooks& hooks) {
  g_hooks = hooks;
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "navmc: error: MPI: MPI_Init_thread failed\n");
    return g_hooks.exit_runtime;
  }
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  if (g_world.size > 1 && provided < MPI_THREAD_SERIALIZED) {
    if (g_world.rank == 0)
      std::fprintf(stderr, "navmc: error: MPI: the library does not provide MPI_THREAD_SERIALIZED\n");
    MPI_Abort(MPI_COMM_WORLD, g_hooks.exit_runtime);
    return g_hooks.exit_runtime;
  }
  gather_hosts();
  int status = g_hooks.exit_ok;
  if (g_world.rank == 0) {
    status = g_hooks.command_main(argc, argv);
    if (g_world.size > 1) return end_job(status);
  } else {
    g_hooks.install_signal_handlers();
    try {
      status = serve();
    } catch (const std::exception& e) {  // MPI failed: rank 0 (or Open MPI) ends the job
      std::fprintf(stderr, "navmc: error: rank %d: %s\n", g_world.rank, e.what());
      return g_hooks.exit_runtime;
    }
    if (stop_flag().load() && !g_world.quit_received) return status;
  }
  MPI_Finalize();
  return status;
}

}  // namespace navmc::mpi
