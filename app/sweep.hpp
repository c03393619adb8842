// Parameter sweeps for trade studies: `navmc sweep` and the scenario's
// `sweep:` block. Each point is a full run (same layout under /points/NNN);
// /sweep/table holds one row per point. Points run one after another, each
// on all threads; a finished point is on disk before the next starts. Under
// mpirun (a task scheduler, app/run.hpp) a covariance sweep, or one with more
// points than ranks, runs whole points on every rank instead.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace navmc::app {

struct SweepCommand {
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
  bool quiet = false;
  /// Test hook: after this many points finished in this invocation (and with points
  /// left), behave as if SIGINT had arrived (exit 130, finished points kept). -1: off.
  std::int64_t stop_after_points = -1;
};

/// Runs (or with `resume` completes) a sweep; returns the exit status of commands.hpp
/// (0 ok, 2 bad input, 3 runtime failure, 130 interrupted).
int cmd_sweep(const SweepCommand& c);

/// Where a sweep's files go for an output path: the partial file of an unfinished sweep
/// (`<out>.partial`) and the CSV table (`<out>` with .csv instead of .h5).
std::string sweep_partial_path(const std::string& out);
std::string sweep_csv_path(const std::string& out);

/// Runs one sweep point from its task payload (the point's resolved scenario
/// and labels, as rank 0 sends it) and returns an HDF5 file image holding its
/// group `point`; "" when `stop` cut it short. The MPI ranks' run_task hook.
std::string run_point_task(const std::string& payload, const std::atomic<bool>* stop);

}  // namespace navmc::app
