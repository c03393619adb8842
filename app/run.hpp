// A Monte-Carlo run as the command line shows it: engine::run_ensemble on the
// scheduler main() chose (this process, or MPI ranks), with the progress line
// and the divergence warnings on stderr unless quiet.
#pragma once

#include <string>

#include "config/scenario.hpp"
#include "engine/ensemble.hpp"
#include "engine/tasks.hpp"
#include "sim/trajectory/truth.hpp"
#include "study/run_metadata.hpp"

namespace navmc::app {

using engine::RunResult;

struct RunOptions : engine::RunOptions {
  bool quiet = false;                    // no progress or warnings on stderr
  std::string progress_label = "trials";
};

/// The scheduler of every run of this process (main() sets the MPI one under
/// mpirun); nullptr: this process.
void set_scheduler(const engine::Scheduler* scheduler);

/// The scheduler of independent tasks (a sweep's points) over the processes of
/// the job (main() sets the MPI one under mpirun); nullptr: none.
void set_task_scheduler(const engine::TaskScheduler* scheduler);
[[nodiscard]] const engine::TaskScheduler* task_scheduler();

/// Runs the trials of the scenario on the shared truth.
RunResult run_monte_carlo(const Scenario& s, const sim::Truth& truth, const RunOptions& opt);

}  // namespace navmc::app
