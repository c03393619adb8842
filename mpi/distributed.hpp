// MPI (issue 11): `mpirun -np K navmc run|sweep ...` spreads the trials over K
// ranks, each running its trials with OpenMP, with results bitwise identical
// to one process. The engine's Scheduler for a job of several ranks: this
// layer calls the engine (engine/ensemble.hpp: run_block, OrderedReduction),
// the engine never includes it. Compiled only with -DNAVMC_MPI=ON; no MPI
// header here, so app/main.cpp's hook stays plain C++.
//
// Roles. Rank 0 runs the command as a single process would (loading, checks,
// files, summary, sweep points, signals); only the ensemble's trials are spread
// (scheduler(), injected into engine::RunOptions). The
// other ranks run no command: they serve the runs rank 0 sends them (one job
// per run of the ensemble: the resolved scenario, the trial range, threads).
//
// Work. Trials go out in blocks, on request, in increasing trial order, to
// whichever rank asks first (rank 0 computes blocks too); a block is 4 trials
// per thread of the rank that asks. Finished records travel back as flat bytes
// (record_codec.hpp); rank 0 buffers those that arrive early and adds them to
// the statistics strictly in trial order (and hands them to on_trial in that
// order), so the bits do not depend on the ranks, the threads or who ran which
// trial. Blocks are handed out only within a window of trials after the first
// unfinished one, which bounds rank 0's buffer.
//
// Failures. Every MPI call returns its error (MPI_ERRORS_RETURN) and is checked.
// A rank that fails a trial or cannot load the scenario sends the error to rank
// 0, which ends the run with that one line (exit 3, no output file) and aborts
// the job.
//
// Stops keep finished work (issue 22). Open MPI stops a job (Ctrl-C on
// mpirun, scancel, a Slurm time limit, a rank that died) with SIGTERM to every
// rank and SIGKILL odls_base_sigkill_timeout later (1 s by default). Rank 0's
// handler raises the stop flag; its coordinator sends kStop to every rank at
// work and, for at most kDrain (0.3 s), gathers what they finished (whole
// blocks, and the finished trials of the block they were in); rank 0 then adds
// every trial that continues the run in trial order and the command writes
// them as a single process does, marked incomplete. A sweep keeps its finished
// points in OUT.h5.partial for --resume.
//
// Lost ranks. While a job runs, each worker's pulse thread sends a heartbeat
// (every tenth of the rank timeout, at most 1 s) with its progress. A worker
// silent for longer than the rank timeout (--rank-timeout) is declared lost:
// one error line naming rank and host, at once; nothing new is handed out, the
// other ranks finish what they hold, rank 0 runs the lost rank's block itself,
// and the run ends with every trial handed out (RunResult::ended_by: exit 3,
// the file written). The job is then aborted, which ends the lost rank.
//
// Tasks (a sweep's points, engine/tasks.hpp) go out one at a time to whichever
// rank is free, rank 0 included; each runs a whole point with its threads
// (ProcessHooks::run_task) and sends back its bytes.
//
// The code (only this header is public): transport.hpp (the messages, send and
// receive, heartbeats), worker.cpp (the other ranks), coordinator.hpp (rank
// 0's coordinator thread: the stop that gathers, lost ranks, failures; one
// loop shared by both schedulers), trial_scheduler.cpp (MpiScheduler),
// task_scheduler.cpp (MpiTaskScheduler), process.cpp (start-up and the job's
// end), record_codec.hpp (a record as bytes).
#pragma once

#include <atomic>
#include <string>

#include "engine/ensemble.hpp"
#include "engine/scenario.hpp"
#include "engine/tasks.hpp"

namespace navmc::mpi {

/// What the process needs from the command line, which this layer does not include.
struct ProcessHooks {
  int (*command_main)(int, char**) = nullptr;  // rank 0's command line
  std::atomic<bool>* stop = nullptr;           // the flag SIGINT / SIGTERM set
  void (*install_signal_handlers)() = nullptr; // the command line's handlers (worker ranks)
  /// The scenario of a resolved YAML text (the loader of the command line).
  engine::Scenario (*load_scenario)(const std::string& yaml, const std::string& source_file) = nullptr;
  /// Runs one task of a TaskScheduler run (its payload) on this process: the
  /// result bytes, or "" when `stop` cut it short.
  std::string (*run_task)(const std::string& payload, const std::atomic<bool>* stop) = nullptr;
  int exit_ok = 0, exit_runtime = 3, exit_interrupted = 130;
};

/// The process with MPI: initializes it, runs command_main on rank 0 and serves
/// trials on the others, then ends the job (rank 0's status is every rank's).
int run_process(int argc, char** argv, const ProcessHooks& hooks);

/// The scheduler that spreads a run's trials over the ranks: on rank 0 of a
/// job with more than one rank; nullptr otherwise (the run stays local).
/// Its run() throws std::runtime_error when a rank fails or the job is stopped.
[[nodiscard]] const engine::Scheduler* scheduler();

/// The scheduler that spreads independent tasks (sweep points) over the
/// ranks: on rank 0 of a job with more than one rank; nullptr otherwise.
[[nodiscard]] const engine::TaskScheduler* task_scheduler();

/// A worker silent for longer than this is declared lost [s].
inline constexpr double kDefaultRankTimeout = 60.0;
void set_rank_timeout(double seconds);

/// True when `message` is an error line this layer has already printed (a
/// lost rank is reported at once; error_line then prints no second line).
[[nodiscard]] bool already_reported(const std::string& message);

}  // namespace navmc::mpi
