// Running a parameter sweep (trade study): `navmc sweep` and the scenario's
// `sweep:` block. Each point is a full run (same layout under /points/NNN);
// /sweep/table holds one row per point. Points run one after another, each
// on all threads; a finished point is on disk before the next starts. With a
// task scheduler (mpirun) a covariance sweep, or one with more points than
// processes, runs whole points on every process instead.
//
// Files. While a sweep runs, its points accumulate in `<out>.partial`, an HDF5
// file that is always complete on disk: each point is written into a copy
// that then replaces the partial by rename (analysis/io/rewrite.hpp), so an
// interrupted or killed sweep leaves every finished point readable (h5py,
// `navmc plot`). At the end the partial, plus /sweep (table and targets), is
// moved to `<out>` the same way and the partial is removed; the table is also
// written to `<out>.csv`.
//
// Resume. `resume` continues from the partial (or re-tabulates a complete
// `<out>`): it checks that the stored sweep definition, base scenario and
// navmc version equal the current ones, keeps the points already there and
// runs the others. Every point depends only on (scenario, point values), so
// the result equals an uninterrupted sweep dataset for dataset (only the
// `created` and run-time attributes differ).
//
// Random numbers. Every point uses the scenario's seed (common random
// numbers): trial i of every point draws from the same streams, so the
// differences between points come from the parameter, not from the noise.
//
// No command line here: the caller gives the options, how a point's trials
// run (its progress line), the task scheduler and the stop flag, and is told
// what happens through a SweepObserver; it prints and chooses exit statuses.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/tasks.hpp"
#include "study/sweep_point.hpp"
#include "study/sweep_table.hpp"

namespace navmc::app {

/// What to sweep (the options of `navmc sweep`).
struct SweepOptions {
  std::string scenario;
  std::string output;                  // "" : results/<name>-sweep.h5
  std::vector<std::string> vary;       // key.path=v1,v2,... (Cartesian product)
  std::vector<std::string> zip;        // key.path=v1,v2,... varied together (same length)
  std::vector<std::string> set;        // key.path=value overrides
  std::vector<std::string> target;     // metric=value, e.g. max_outage_horizontal_error=10m
  std::string method;                  // monte_carlo | covariance ("" : the sweep block's, else monte_carlo)
  std::optional<std::int64_t> trials;
  std::optional<std::uint64_t> seed;
  int threads = 0;
  bool resume = false;
  bool force = false;
  /// Test hook: after this many points finished in this invocation (and with points
  /// left), behave as if the stop flag were set (the finished points kept). -1: off.
  std::int64_t stop_after_points = -1;
  /// Test hook (tests/mpi sweep_resume; `navmc sweep` reads it from the environment
  /// variable NAVMC_TEST_HOLD_AFTER_POINTS): once this many points finished in this
  /// invocation, hand out no more and wait for the stop flag, so that a signal finds
  /// exactly these points done and the sweep cannot finish first. -1: off.
  std::int64_t hold_after_points = -1;
};

/// The sweep as it starts.
struct SweepStart {
  std::string name;                    // the scenario's name (of point 0)
  std::size_t points = 0;
  std::vector<std::string> varied;     // the varied keys
  std::filesystem::path out;
  std::optional<std::filesystem::path> resumed_from;  // the file whose points are reused
  std::size_t finished = 0;            // points already in it
};

/// A point that has just been finished (and is on disk).
struct PointReport {
  std::size_t point = 0;
  std::size_t finished = 0, points = 0;  // points finished so far, of all
  std::string values;                    // "key=label, ..."
  double seconds = 0.0;                  // the point's run time (with tasks: since they started)
  std::function<PointMetrics()> metrics; // reads the point's metrics back from the partial file
};

/// What a sweep tells its caller as it goes; each default does nothing.
class SweepObserver {
 public:
  virtual ~SweepObserver() = default;
  virtual void started(const SweepStart&) {}
  /// The remaining `points` run as tasks over `processes` processes.
  virtual void spread(std::size_t /*points*/, int /*processes*/) {}
  virtual void point_finished(const PointReport&) {}
};

/// What a sweep needs at run time besides its options.
struct SweepHooks {
  PointTrials trials;                             // a point's Monte-Carlo trials (the caller's run)
  const engine::TaskScheduler* tasks = nullptr;   // the job's processes, or nullptr: this process alone
  const std::atomic<bool>* stop = nullptr;        // set asynchronously to stop (SIGINT)
  SweepObserver* observer = nullptr;
};

/// How a sweep ended.
struct SweepOutcome {
  enum class Status {
    complete,     // every point ran: `<out>`, `<out>.csv` written, the partial removed
    interrupted,  // stopped: the finished points are in the partial, for `resume`
    failed,       // a point could not be finished (a lost MPI rank): likewise
  };
  Status status = Status::complete;
  std::string name;
  std::size_t points = 0, finished = 0;
  std::filesystem::path out, partial, csv;
  SweepTable table;                  // complete
  std::size_t stopped_at = 0;        // interrupted: the point that was next (or running)
  bool during_point = false;         // interrupted while stopped_at ran (its trials discarded)
  std::string failure;               // failed: why
};

/// Runs (or with `resume` completes) a sweep. Bad input, found before any
/// point runs (the definition, every point's scenario and trajectory, the
/// targets, the output files, a partial file of another sweep), throws
/// ConfigError with a one-line message; so does a target the table cannot
/// evaluate. A trajectory that fails while running throws sim::TrajectoryError,
/// an I/O failure another std::exception.
SweepOutcome run_sweep(const SweepOptions& options, const SweepHooks& hooks);

/// Where a sweep's files go for an output path: the partial file of an unfinished sweep
/// (`<out>.partial`) and the CSV table (`<out>` with .csv instead of .h5).
std::string sweep_partial_path(const std::string& out);
std::string sweep_csv_path(const std::string& out);

}  // namespace navmc::app
