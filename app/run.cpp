#include "app/run.hpp"

#include <cstdio>

#include "app/progress.hpp"

namespace navmc::app {
namespace {
const engine::Scheduler* g_scheduler = nullptr;
const engine::TaskScheduler* g_task_scheduler = nullptr;
}  // namespace

void set_scheduler(const engine::Scheduler* scheduler) { g_scheduler = scheduler; }
void set_task_scheduler(const engine::TaskScheduler* scheduler) { g_task_scheduler = scheduler; }
const engine::TaskScheduler* task_scheduler() { return g_task_scheduler; }

RunResult run_monte_carlo(const Scenario& s, const sim::Truth& truth, const RunOptions& opt) {
  engine::RunOptions eo = opt;
  if (!eo.scheduler) eo.scheduler = g_scheduler;
  Progress progress(engine::trial_count(s, eo), opt.quiet, opt.progress_label + (eo.scheduler ? eo.scheduler->where() : std::string()));
  eo.on_progress = [&progress](std::int64_t done) { progress.update(done); };
  if (!opt.quiet)
    eo.on_diverged = [](std::int64_t trial, int epoch, double t) {
      std::fprintf(stderr, "\nwarning: trial %lld diverged at statistics epoch %d (t = %.1f s); excluded\n",
                   static_cast<long long>(trial), epoch, t);
    };
  try {
    RunResult r = engine::run_ensemble(s, truth, eo);
    if (!r.complete) progress.abort_line();
    return r;
  } catch (...) {
    progress.abort_line();
    throw;
  }
}

}  // namespace navmc::app
