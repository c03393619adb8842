// One point of a sweep: its run (the Monte-Carlo trials or one covariance
// analysis) written into its result group, the same code whether the point
// runs in this process or on another MPI rank; and the point as a task for
// another process (engine/tasks.hpp): its payload, length-prefixed fields
// holding the point's resolved scenario and labels, and the result, an HDF5
// file image holding its group `point`.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/io/h5.hpp"
#include "engine/ensemble.hpp"
#include "engine/scenario.hpp"
#include "sim/trajectory/truth.hpp"
#include "study/sweep_definition.hpp"

namespace navmc::app {

/// Runs the trials of one sweep point (`point` of `points`) with the engine's
/// options: the caller's scheduler and progress line (the command line's
/// run_monte_carlo), or the engine on this process alone (a task).
using PointTrials = std::function<engine::RunResult(const engine::Scenario& s, const sim::Truth& truth,
                                                    const engine::RunOptions& options, std::size_t point,
                                                    std::size_t points)>;

/// The attributes that name a point in its group.
struct PointLabels {
  std::int64_t index = 0;
  std::vector<std::string> keys, values, labels;
};

/// A point that could not be finished for a reason other than a stop (a lost MPI rank).
struct PointFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// How a point runs: its method, the threads of its trials, the stop flag and
/// (Monte Carlo) how its trials run; `points` is the sweep's point count.
struct PointRun {
  SweepMethod method = SweepMethod::monte_carlo;
  int threads = 0;
  const std::atomic<bool>* stop = nullptr;
  PointTrials trials;
  std::size_t points = 1;
};

/// Runs one point and writes its group: the run layout (Monte Carlo) or the
/// budget layout (covariance), then the point's attributes. False when stopped
/// before it finished (the group is then to be discarded); throws PointFailed
/// when its trials ended for another reason (e.g. a lost MPI rank).
/// `seconds`: the point's run time.
bool compute_point(analysis::h5::Group& g, const engine::Scenario& s, const sim::Truth& truth, const PointLabels& L,
                   const PointRun& run, double& seconds);

/// The payload of a point's task: everything another process needs to run it.
std::string point_task(const engine::Scenario& s, const PointLabels& L, SweepMethod method, int threads);

/// Runs one sweep point from its task payload and returns an HDF5 file image
/// holding its group `point`; "" when `stop` cut it short. The MPI ranks'
/// run_task hook (its trials run on this process).
std::string run_point_task(const std::string& payload, const std::atomic<bool>* stop);

}  // namespace navmc::app
