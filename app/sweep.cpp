// `navmc sweep`; see sweep.hpp (and study/sweep_runner.hpp for the sweep).
#include "app/sweep.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/commands.hpp"
#include "app/run.hpp"
#include "config/node.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::app {

namespace {

// The sweep's progress on stderr, unless quiet.
class SweepPrinter final : public SweepObserver {
 public:
  explicit SweepPrinter(bool quiet) : quiet_(quiet) {}

  void started(const SweepStart& s) override {
    if (quiet_) return;
    std::string keys;
    for (const auto& k : s.varied) keys += (keys.empty() ? "" : ", ") + k;
    std::fprintf(stderr, "navmc sweep: %s: %zu point%s varying %s -> %s\n", s.name.c_str(), s.points,
                 s.points == 1 ? "" : "s", keys.c_str(), s.out.string().c_str());
    if (s.resumed_from)
      std::fprintf(stderr, "  resuming: %zu of %zu points already in %s\n", s.finished, s.points,
                   s.resumed_from->string().c_str());
  }
  void spread(std::size_t points, int processes) override {
    if (!quiet_) std::fprintf(stderr, "  %zu points over %d ranks\n", points, processes);
  }
  void point_finished(const PointReport& r) override {
    if (quiet_) return;
    const PointMetrics m = r.metrics();
    std::fprintf(stderr, "point %zu [%zu/%zu] %s: final horizontal %.4g m, max outage horizontal %.4g m%s%s (%.1f s)\n",
                 r.point, r.finished, r.points, r.values.c_str(), m.final_horizontal_error,
                 m.max_outage_horizontal_error, m.dominant_source.empty() ? "" : ", dominant ",
                 m.dominant_source.c_str(), r.seconds);
  }

 private:
  bool quiet_;
};

// A point's trials as `navmc run` runs them: the scheduler main() chose, the progress line.
PointTrials point_trials(const SweepCommand& c) {
  return [quiet = c.quiet](const Scenario& s, const sim::Truth& truth, const engine::RunOptions& options,
                           std::size_t p, std::size_t n) {
    RunOptions opt;
    static_cast<engine::RunOptions&>(opt) = options;
    opt.quiet = quiet;
    opt.progress_label = "trials of point " + std::to_string(p) + " [" + std::to_string(p + 1) + "/" + std::to_string(n) + "]";
    return run_monte_carlo(s, truth, opt);
  };
}

// The table on stdout, or the message of a sweep that stopped; the exit status.
int report(const SweepOutcome& r) {
  switch (r.status) {
    case SweepOutcome::Status::interrupted:
      std::fprintf(stderr,
                   "navmc: interrupted%s; %zu of %zu points are finished in %s\n"
                   "navmc: complete the sweep with the same command and --resume\n",
                   r.during_point ? (" during point " + std::to_string(r.stopped_at) + " (its trials are discarded)").c_str()
                                  : "",
                   r.finished, r.points, r.partial.string().c_str());
      return kExitInterrupted;
    case SweepOutcome::Status::failed:  // a rank failed or was lost: the finished points stay for --resume
      error_line(r.failure);
      std::fprintf(stderr, "navmc: %zu of %zu points are finished in %s; complete the sweep with --resume\n", r.finished,
                   r.points, r.partial.string().c_str());
      return kExitRuntime;
    case SweepOutcome::Status::complete:
      break;
  }
  std::cout << "\nnavmc sweep: " << r.name << " (" << r.points << (r.points == 1 ? " point" : " points") << ")\n"
            << format_table(r.table);
  if (!r.table.targets.empty()) std::cout << "\n" << format_targets(r.table);
  std::cout << "  results: " << r.out.string() << "\n  table:   " << r.csv.string() << "\n";
  std::cout.flush();
  return kExitOk;
}

}  // namespace

int cmd_sweep(const SweepCommand& c) {
  SweepPrinter printer(c.quiet);
  SweepHooks hooks;
  hooks.trials = point_trials(c);
  hooks.tasks = task_scheduler();
  hooks.stop = &stop_flag();
  hooks.observer = &printer;
  SweepOptions options = c;
  if (const char* v = std::getenv("NAVMC_TEST_HOLD_AFTER_POINTS")) options.hold_after_points = std::atol(v);  // tests/mpi
  try {
    return report(run_sweep(options, hooks));
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  } catch (const sim::TrajectoryError& e) {
    error_line(c.scenario + ": trajectory: " + e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
}

}  // namespace navmc::app
