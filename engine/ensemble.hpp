// The ensemble: a run's trials on the shared truth, their records reduced
// strictly in trial order (so no thread or rank count changes a bit), with
// divergence and interruption handled once for every scheduler.
//
// The pieces, which every scheduler composes:
//   run_block        a block of trials on this process, OpenMP threads, no
//                    exception escaping the parallel region;
//   OrderedReduction the records, added to the statistics in trial order,
//                    with the per-trial callback, divergence and stop;
//   Scheduler        who runs which block: LocalScheduler (this process) or
//                    one injected by the caller (the MPI scheduler, mpi/).
// The engine never includes MPI code; mpi/ implements Scheduler.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "analysis/metrics/ensemble.hpp"
#include "engine/scenario.hpp"
#include "engine/trial.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::engine {

class Scheduler;

struct RunOptions {
  int threads = 0;                              // OpenMP threads per process; 0: all cores
  const std::atomic<bool>* stop = nullptr;      // set asynchronously to stop (SIGINT)
  std::int64_t first_trial = 0;                 // trials [first_trial, first_trial + count)
  std::int64_t trial_count = -1;                // -1: the scenario's trials
  /// Called serially, in trial order, for each finished trial (per-trial output).
  std::function<void(const analysis::TrialRecord&)> on_trial;
  /// Called serially after each trial is added: trials done so far.
  std::function<void(std::int64_t done)> on_progress;
  /// Called serially, in trial order, for a trial excluded as diverged at a
  /// statistics epoch (epoch -1: before the first) at time t [s].
  std::function<void(std::int64_t trial, int epoch, double t)> on_diverged;
  /// Who runs the blocks; nullptr: this process (LocalScheduler).
  const Scheduler* scheduler = nullptr;
};

struct RunResult {
  std::unique_ptr<analysis::EnsembleAccumulator> stats;
  analysis::RunSummary summary;
  bool complete = false;              // every requested trial is in the statistics
  std::int64_t trials_requested = 0;
  std::int64_t trials_done = 0;       // in order, from first_trial
  /// Why an incomplete run ended other than by the stop flag ("": it did not;
  /// e.g. an MPI rank declared lost). The trials before it are still kept.
  std::string ended_by;
  double seconds = 0.0;               // wall time of the trials
};

/// Trials a run of the scenario with these options runs (trial_count, or the scenario's).
std::int64_t trial_count(const Scenario& s, const RunOptions& opt);

/// OpenMP threads a run uses for RunOptions::threads (0: all cores).
int resolve_threads(int threads);

/// Runs trials first .. first + n - 1 of the context on this process, trial
/// first + i into *recs[i], with `threads` OpenMP threads. No exception leaves
/// the parallel region: failures[i] receives trial first + i's message
/// (cleared when it succeeds).
void run_block(const TrialContext& ctx, std::int64_t first, std::int64_t n, analysis::TrialRecord* const* recs,
               std::string* failures, int threads, const std::atomic<bool>* stop);

/// The records of a run, added to its statistics strictly in trial order.
class OrderedReduction {
 public:
  enum class Outcome {
    added,    // in the statistics (a diverged trial too: the accumulator counts and excludes it)
    stopped,  // aborted by the stop flag: the run ends with the trials before it
  };
  OrderedReduction(const TrialContext& ctx, const RunOptions& opt, RunResult& out);
  /// Adds the next trial (first_trial + trials_done). A non-empty failure (the
  /// trial threw) ends the run: throws std::runtime_error("trial N: failure").
  Outcome add(const analysis::TrialRecord& rec, const std::string& failure);
  [[nodiscard]] std::int64_t first_trial() const { return first_; }
  [[nodiscard]] std::int64_t count() const { return count_; }
  [[nodiscard]] std::int64_t done() const { return out_.trials_done; }
  /// Ends the run short of its count for `why` (RunResult::ended_by); the
  /// trials added so far stay in the statistics.
  void end_early(std::string why) { out_.ended_by = std::move(why); }

 private:
  const TrialContext& ctx_;
  const RunOptions& opt_;
  RunResult& out_;
  std::int64_t first_, count_;
};

/// Who runs a run's blocks. run() passes every trial of [reduce.first_trial(),
/// + reduce.count()) to reduce.add in trial order until all are added or one
/// says stopped; it throws std::runtime_error when the run cannot go on.
class Scheduler {
 public:
  Scheduler() = default;
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;
  virtual ~Scheduler() = default;
  /// threads: RunOptions::threads as the user gave it (0: all cores of
  /// whichever machine runs a block).
  virtual void run(const TrialContext& ctx, int threads, const std::atomic<bool>* stop,
                   OrderedReduction& reduce) const = 0;
  /// Where the trials run, for progress lines ("" here; " on 3 ranks").
  [[nodiscard]] virtual std::string where() const = 0;
};

/// This process: blocks of 4 trials per thread, one after another.
class LocalScheduler final : public Scheduler {
 public:
  void run(const TrialContext& ctx, int threads, const std::atomic<bool>* stop,
           OrderedReduction& reduce) const override;
  [[nodiscard]] std::string where() const override { return ""; }
};

/// Runs the trials of the scenario on the shared truth (opt.scheduler, or this
/// process). An interrupted run returns the trials finished before the stop,
/// in order (complete = false).
RunResult run_ensemble(const Scenario& s, const sim::Truth& truth, const RunOptions& opt);

}  // namespace navmc::engine
