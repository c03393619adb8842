// The Monte-Carlo runner: truth once, trials in parallel (OpenMP), each with
// its own random streams (seed, trial, stream), statistics combined strictly
// in trial order so that any thread count gives the same bits.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "analysis/metrics/ensemble.hpp"
#include "app/scenario.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::app {

struct RunOptions {
  int threads = 0;                              // 0: all cores
  bool quiet = false;                           // no progress on stderr
  const std::atomic<bool>* stop = nullptr;      // set asynchronously to stop (SIGINT)
  std::int64_t first_trial = 0;                 // trials [first_trial, first_trial + count)
  std::int64_t trial_count = -1;                // -1: the scenario's trials
  /// Called serially, in trial order, for each finished trial (per-trial output).
  std::function<void(const analysis::TrialRecord&)> on_trial;
  std::string progress_label = "trials";
};

struct RunResult {
  std::unique_ptr<analysis::EnsembleAccumulator> stats;
  analysis::RunSummary summary;
  bool complete = false;              // every requested trial is in the statistics
  std::int64_t trials_requested = 0;
  std::int64_t trials_done = 0;       // in order, from first_trial
  double seconds = 0.0;               // wall time of the trials
};

/// The statistics layout of a scenario (groups, NEES blocks, NIS, epochs).
analysis::EnsembleLayout make_layout(const Scenario& s);

/// Runs the trials of the scenario on the shared truth.
RunResult run_monte_carlo(const Scenario& s, const sim::Truth& truth, const RunOptions& opt);

/// Runs one trial into a record (sized from make_layout). Exposed for tests and
/// for rerunning a single trial: the result depends only on (scenario, trial).
void run_trial(const Scenario& s, const sim::Truth& truth, std::int64_t trial, analysis::TrialRecord& rec,
               const std::atomic<bool>* stop = nullptr);

}  // namespace navmc::app
