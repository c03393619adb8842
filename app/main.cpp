// navmc command line (the only CLI11 code).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "app/allan_fit.hpp"
#include "app/bench/bench.hpp"
#include "app/commands.hpp"
#include "app/interop.hpp"
#include "app/run.hpp"
#include "app/sweep.hpp"
#include "config/scenario.hpp"
#include "navmc/version.hpp"
#ifdef NAVMC_MPI  // MPI hook (issue 11), -DNAVMC_MPI=ON only
#include "mpi/distributed.hpp"
#endif

using namespace navmc::app;

namespace {

// Every subcommand's options, filled by CLI11, and the subcommands themselves.
struct Commands {
  RunCommand run;
  std::int64_t run_trials = -1, run_seed = -1;
  std::string rank_timeout;
  std::string check_scenario;
  std::vector<std::string> check_set;
  AllanCommand allan;
  AllanFitCommand fit;
  SweepCommand sweep;
  std::int64_t sweep_trials = -1, sweep_seed = -1;
  BudgetCommand budget;
  ExportCommand exp;
  ReplayCommand rep;
  std::string plot_file, plot_dir;
  BenchCommand bench;
  CLI::App *run_cmd = nullptr, *check_cmd = nullptr, *allan_cmd = nullptr, *sweep_cmd = nullptr,
           *budget_cmd = nullptr, *export_cmd = nullptr, *replay_cmd = nullptr, *plot_cmd = nullptr,
           *bench_cmd = nullptr;
};

void add_run(CLI::App& app, Commands& k) {
  RunCommand& run = k.run;
  auto* run_cmd = k.run_cmd = app.add_subcommand("run", "Run a scenario's Monte-Carlo trials and write statistics to HDF5");
  run_cmd->add_option("scenario", run.scenario, "Scenario YAML file")->required();
  run_cmd->add_option("-o,--output", run.output, "Output HDF5 file (default results/<name>.h5)");
  run_cmd->add_option("--trials", k.run_trials, "Number of trials (overrides `trials`)");
  run_cmd->add_option("--threads", run.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--seed", k.run_seed, "Random seed (overrides `seed`)");
  run_cmd->add_option("--set", run.set, "Override a scenario key: key.path=value (YAML flow syntax)")->allow_extra_args(false);
  run_cmd->add_flag("--force", run.force, "Overwrite an existing output file");
  run_cmd->add_flag("--quiet", run.quiet, "No progress or summary on the terminal");
  run_cmd->add_flag("--check", run.check, "Evaluate the scenario's checks (or the default); exit 1 if any fails");
  run_cmd->add_option("--rank-timeout", k.rank_timeout,
                      "Under mpirun: a rank silent this long is declared lost, e.g. '60 s' (default 60 s)");
  run_cmd->footer(
      "Examples:\n  navmc run scenarios/default.yaml\n"
      "  navmc run scenarios/default.yaml --trials 1000 --seed 7 -o big.h5 --force\n"
      "  navmc run scenarios/default.yaml --set imu.accel.bias.value='[100 ug, 0, 0]'");
}

void add_check(CLI::App& app, Commands& k) {
  auto* check_cmd = k.check_cmd =
      app.add_subcommand("check", "Validate a scenario and print it resolved (presets and defaults filled in)");
  check_cmd->add_option("scenario", k.check_scenario, "Scenario YAML file")->required();
  check_cmd->add_option("--set", k.check_set, "Override a scenario key: key.path=value")->allow_extra_args(false);
  check_cmd->footer("Example:\n  navmc check scenarios/default.yaml --set imu.preset=consumer");
}

void add_allan(CLI::App& app, Commands& k) {
  AllanCommand& allan = k.allan;
  AllanFitCommand& fit = k.fit;
  auto* allan_cmd = k.allan_cmd =
      app.add_subcommand("allan", "Simulate the scenario's IMU at rest and write its Allan deviation");
  allan_cmd->add_option("scenario", allan.scenario, "Scenario YAML file (not with --fit)");
  allan_cmd->add_option("--fit", fit.log, "Fit an IMU model to a static log (CSV or whitespace text) instead: writes an imu: YAML block, its HDF5 and plot");
  allan_cmd->add_option("--columns", fit.columns, "--fit: seven header names or field numbers: time, gyro x y z, accel x y z");
  allan_cmd->add_option("--gyro-unit", fit.gyro_unit, "--fit: unit of the gyro columns (default rad/s; rad with --increments)");
  allan_cmd->add_option("--accel-unit", fit.accel_unit, "--fit: unit of the accelerometer columns (default m/s^2; m/s with --increments)");
  allan_cmd->add_flag("--increments", fit.increments, "--fit: the columns are increments over each interval, not rates");
  allan_cmd->add_flag("--no-plot", [&fit](std::int64_t) { fit.plot = false; }, "--fit: no plot");
  allan_cmd->add_option("--duration", allan.duration, "Simulated time, with a unit (default 3 h)");
  allan_cmd->add_option("-o,--output", allan.output, "Output HDF5 file (default results/<name>-allan.h5)");
  allan_cmd->add_option("--set", allan.set, "Override a scenario key: key.path=value")->allow_extra_args(false);
  allan_cmd->add_flag("--force", allan.force, "Overwrite an existing output file");
  allan_cmd->add_flag("--quiet", allan.quiet, "No summary on the terminal");
  allan_cmd->footer("Examples:\n  navmc allan scenarios/default.yaml --duration 3h -o allan.h5\n"
                    "  navmc allan --fit static.csv --gyro-unit deg/s --accel-unit g -o my-imu.yaml");
}

void add_sweep(CLI::App& app, Commands& k) {
  SweepCommand& sweep = k.sweep;
  auto* sweep_cmd = k.sweep_cmd = app.add_subcommand("sweep", "Run a parameter sweep (trade study): one full run per point");
  sweep_cmd->add_option("scenario", sweep.scenario, "Scenario YAML file")->required();
  sweep_cmd->add_option("-o,--output", sweep.output, "Output HDF5 file (default results/<name>-sweep.h5)");
  // One value per occurrence (repeat the option), so that the scenario may follow it.
  sweep_cmd->add_option("--vary", sweep.vary, "key.path=v1,v2,... or key.path='lo .. hi, N log points' (Cartesian product)")
      ->allow_extra_args(false);
  sweep_cmd->add_option("--zip", sweep.zip, "key.path=v1,v2,...: keys varied together (equal lengths)")
      ->allow_extra_args(false);
  sweep_cmd->add_option("--set", sweep.set, "Override a scenario key: key.path=value")->allow_extra_args(false);
  sweep_cmd->add_option("--method", sweep.method,
                        "monte_carlo (trials) or covariance (one covariance analysis per point; default: the sweep block's, else monte_carlo)");
  sweep_cmd->add_option("--target", sweep.target, "metric=value: mark the cheapest point meeting it")
      ->allow_extra_args(false);
  sweep_cmd->add_option("--trials", k.sweep_trials, "Trials per point (overrides `trials`)");
  sweep_cmd->add_option("--seed", k.sweep_seed, "Random seed (overrides `seed`)");
  sweep_cmd->add_option("--threads", sweep.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sweep_cmd->add_flag("--resume", sweep.resume, "Complete an interrupted sweep, reusing its finished points");
  sweep_cmd->add_option("--rank-timeout", k.rank_timeout,
                        "Under mpirun: a rank silent this long is declared lost, e.g. '60 s' (default 60 s)");
  sweep_cmd->add_flag("--force", sweep.force, "Overwrite an existing output file");
  sweep_cmd->add_flag("--quiet", sweep.quiet, "No progress on the terminal");
  sweep_cmd->footer(
      "Examples:\n  navmc sweep scenarios/trade-imu-grade.yaml\n"
      "  navmc sweep scenarios/default.yaml --vary imu.preset=consumer,industrial,tactical,navigation\n"
      "  navmc sweep scenarios/trade-gyro-bias.yaml --target max_outage_horizontal_error=10m");
}

void add_budget(CLI::App& app, Commands& k) {
  BudgetCommand& budget = k.budget;
  auto* budget_cmd = k.budget_cmd = app.add_subcommand(
      "budget", "Covariance analysis: the filter's true accuracy and each error source's share, in one deterministic run");
  budget_cmd->add_option("scenario", budget.scenario, "Scenario YAML file")->required();
  budget_cmd->add_option("-o,--output", budget.output, "Output HDF5 file (default results/<name>-budget.h5; the CSV table beside it)");
  budget_cmd->add_option("--set", budget.set, "Override a scenario key: key.path=value")->allow_extra_args(false);
  budget_cmd->add_flag("--force", budget.force, "Overwrite existing output files");
  budget_cmd->add_flag("--quiet", budget.quiet, "No summary on the terminal");
  budget_cmd->footer("Examples:\n  navmc budget scenarios/default.yaml\n"
                     "  navmc budget scenarios/mismatch/default-15-random-walk.yaml -o results/rw-budget.h5");
}

void add_export_replay(CLI::App& app, Commands& k) {
  ExportCommand& exp = k.exp;
  auto* export_cmd = k.export_cmd =
      app.add_subcommand("export", "Write one trial's IMU increments, GNSS fixes and truth in KF-GINS or CSV text files");
  export_cmd->add_option("scenario", exp.scenario, "Scenario YAML file")->required();
  export_cmd->add_option("--trial", exp.trial, "Trial index (default 0)");
  export_cmd->add_option("--format", exp.format, "kf-gins (default) or csv");
  export_cmd->add_option("-o,--output", exp.output, "Output directory (default results/<name>-trial<N>-<format>)");
  export_cmd->add_option("--set", exp.set, "Override a scenario key: key.path=value")->allow_extra_args(false);
  export_cmd->add_flag("--force", exp.force, "Overwrite existing files");
  export_cmd->add_flag("--quiet", exp.quiet, "No summary on the terminal");
  export_cmd->footer("Example:\n  navmc export scenarios/default.yaml --trial 3 --format kf-gins -o out/trial3");

  ReplayCommand& rep = k.rep;
  auto* replay_cmd = k.replay_cmd =
      app.add_subcommand("replay", "Run navmc's filter on recorded IMU and GNSS files (KF-GINS or CSV)");
  replay_cmd->add_option("--imu", rep.imu, "IMU file: time (end of interval), dtheta xyz [rad], dvel xyz [m/s]")->required();
  replay_cmd->add_option("--gnss", rep.gnss, "GNSS file: time, lat, lon [deg], h [m], (v NED,) sigma NED")->required();
  replay_cmd->add_option("--truth", rep.truth, "Truth file: errors, NEES and NIS against it");
  replay_cmd->add_option("--initial", rep.initial, "YAML with initpos/initvel/initatt (default: the truth's first row)");
  replay_cmd->add_option("-c,--config", rep.config, "navmc scenario whose filter and filter.model are used")->required();
  replay_cmd->add_option("-o,--output", rep.output, "Output HDF5 file (default results/<name>-replay.h5)");
  replay_cmd->add_option("--set", rep.set, "Override a key of the config: key.path=value")->allow_extra_args(false);
  replay_cmd->add_flag("--force", rep.force, "Overwrite an existing output file");
  replay_cmd->add_flag("--quiet", rep.quiet, "No summary on the terminal");
  replay_cmd->footer("Example:\n  navmc replay --imu out/trial3/imu.txt --gnss out/trial3/gnss.txt --truth out/trial3/truth.nav \\\n"
                     "      --initial out/trial3/kf-gins.yaml -c scenarios/default.yaml -o replay.h5");
}

void add_plot(CLI::App& app, Commands& k) {
  auto* plot_cmd = k.plot_cmd = app.add_subcommand("plot", "Write PNG figures of a result, sweep or Allan file");
  plot_cmd->add_option("result", k.plot_file, "HDF5 file written by navmc")->required();
  plot_cmd->add_option("-o,--output", k.plot_dir, "Output directory (default: beside the file)");
  plot_cmd->footer("Example:\n  navmc plot results/default.h5 -o figures/");
}

void add_bench(CLI::App& app, Commands& k) {
  BenchCommand& bench = k.bench;
  auto* bench_cmd = k.bench_cmd =
      app.add_subcommand("bench", "Measure ns per trial-epoch per core, thread scaling and peak memory");
  bench_cmd->add_option("scenario", bench.scenario, "Scenario YAML file (default: the installed default.yaml)");
  bench_cmd->add_option("-o,--output", bench.output, "CSV file (default results/bench.csv)");
  bench_cmd->add_option("--states", bench.states, "filter.states values, each optionally +gauss_markov and/or +consider (default: biases scale_factors cross_couplings biases+gauss_markov biases+consider biases+gauss_markov+consider)");
  bench_cmd->add_option("--interval", bench.intervals, "filter.covariance_interval values (default: 1 10 20)");
  bench_cmd->add_option("--trials", bench.trials_per_thread, "Trials per thread in each timing run (default 8)");
  bench_cmd->add_option("--repeats", bench.repeats, "Timing runs per point, best reported (default 3)");
  bench_cmd->add_option("--threads", bench.max_threads, "Scaling from 1 to this many threads (default 2)");
  bench_cmd->add_option("--rss-trials", bench.rss_trials, "Trial counts of the memory runs (default 1000 10000)");
  bench_cmd->add_option("--rss-duration", bench.rss_duration, "Scenario duration of the memory runs (default 1 min)");
  bench_cmd->add_flag("--no-rss", bench.no_rss, "Skip the memory runs");
  bench_cmd->add_flag("--accuracy", bench.accuracy,
                      "Instead of timing: ensemble sigma, RMS and ANEES of each --interval (default 10 20 50 100) vs 1");
  bench_cmd->add_flag("--covariance", bench.covariance,
                      "Instead of timing: one covariance analysis (navmc budget) against 1000 Monte-Carlo trials, one thread");
  bench_cmd->add_option("--accuracy-trials", bench.accuracy_trials, "Trials of the accuracy runs (default: the scenario's)");
  bench_cmd->add_option("--set", bench.set, "Override a scenario key for every run: key.path=value");
  bench_cmd->footer(
      "Examples:\n  navmc bench\n  navmc bench --states biases --interval 1 10 20 --no-rss\n"
      "  navmc bench scenarios/aircraft.yaml -o results/bench-aircraft.csv\n"
      "  navmc bench --accuracy --interval 10 20 -o results/bench-accuracy.csv\n"
      "  navmc bench --covariance --trials 50 -o results/bench-covariance.csv");
}

// --rank-timeout (run, sweep): false after an error line (bad input).
bool apply_rank_timeout(const std::string& rank_timeout) {
  if (rank_timeout.empty()) return true;
  double seconds = 0.0;
  try {
    seconds = parse_quantity_as(rank_timeout, dims::time);
  } catch (const std::exception& e) {
    error_line("--rank-timeout: " + std::string(e.what()) + " (give a time with its unit, e.g. '60 s')");
    return false;
  }
  if (!(seconds >= 1.0) || seconds > 7 * 86400.0) {
    error_line("--rank-timeout: must be between 1 s and 7 days");
    return false;
  }
#ifdef NAVMC_MPI
  navmc::mpi::set_rank_timeout(seconds);
#endif
  return true;
}

// `navmc allan`: a scenario's simulated IMU, or --fit LOG.
int dispatch_allan(Commands& k) {
  if (!k.fit.log.empty()) {
    if (!k.allan.scenario.empty()) {
      error_line("navmc allan: give a scenario or --fit LOG, not both");
      return kExitBadInput;
    }
    k.fit.output = k.allan.output;
    k.fit.force = k.allan.force;
    k.fit.quiet = k.allan.quiet;
    return cmd_allan_fit(k.fit);
  }
  if (k.allan.scenario.empty()) {
    error_line("navmc allan: a scenario file (or --fit LOG) is required");
    return kExitBadInput;
  }
  return cmd_allan(k.allan);
}

// The subcommand that was given.
int dispatch(Commands& k) {
  if (k.run_trials >= 0) k.run.trials = k.run_trials;
  if (k.run_seed >= 0) k.run.seed = static_cast<std::uint64_t>(k.run_seed);
  if (*k.run_cmd) return cmd_run(k.run);
  if (*k.check_cmd) return cmd_check(k.check_scenario, k.check_set);
  if (*k.allan_cmd) return dispatch_allan(k);
  if (*k.plot_cmd) return cmd_plot(k.plot_file, k.plot_dir);
  if (*k.budget_cmd) return cmd_budget(k.budget);
  if (*k.export_cmd) return cmd_export(k.exp);
  if (*k.replay_cmd) return cmd_replay(k.rep);
  if (*k.bench_cmd) return cmd_bench(k.bench);
  if (*k.sweep_cmd) {
    if (k.sweep_trials >= 0) k.sweep.trials = k.sweep_trials;
    if (k.sweep_seed >= 0) k.sweep.seed = static_cast<std::uint64_t>(k.sweep_seed);
    return cmd_sweep(k.sweep);
  }
  return kExitBadInput;
}

int navmc_main(int argc, char** argv) {
  CLI::App app{"navmc: Monte-Carlo sensor-error and INS/GNSS integration simulator"};
  app.set_version_flag("--version", std::string("navmc ") + navmc::version);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  navmc run scenarios/default.yaml\n"
      "  navmc run scenarios/default.yaml --trials 500 --threads 2 -o out.h5 --force\n"
      "  navmc run scenarios/default.yaml --set imu.preset=navigation --set 'gnss.outages=[{start: 300 s, duration: 120 s}]'\n"
      "  navmc check scenarios/default.yaml\n"
      "  navmc allan scenarios/default.yaml --duration 3h\n"
      "  navmc plot results/default.h5 -o results/default");
  Commands k;
  add_run(app, k);
  add_check(app, k);
  add_allan(app, k);
  add_sweep(app, k);
  add_budget(app, k);
  add_export_replay(app, k);
  add_plot(app, k);
  add_bench(app, k);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (!apply_rank_timeout(k.rank_timeout)) return kExitBadInput;
  install_signal_handlers();
#ifdef NAVMC_MPI  // under mpirun with several ranks, rank 0's runs spread their trials (or sweep points) over the ranks
  set_scheduler(navmc::mpi::scheduler());
  set_task_scheduler(navmc::mpi::task_scheduler());
#endif
  return dispatch(k);
}

}  // namespace

int main(int argc, char** argv) {
#ifdef NAVMC_MPI  // MPI (issue 11): rank 0 runs the command, the other ranks serve its trials
  navmc::mpi::ProcessHooks hooks;
  hooks.command_main = navmc_main;
  hooks.stop = &navmc::app::stop_flag();
  hooks.install_signal_handlers = navmc::app::install_signal_handlers;
  hooks.load_scenario = [](const std::string& yaml, const std::string& source) {
    return navmc::app::scenario_from_tree(navmc::app::parse_yaml_text(yaml, source), source);
  };
  hooks.run_task = navmc::app::run_point_task;
  hooks.exit_ok = navmc::app::kExitOk;
  hooks.exit_runtime = navmc::app::kExitRuntime;
  hooks.exit_interrupted = navmc::app::kExitInterrupted;
  return navmc::mpi::run_process(argc, argv, hooks);
#else
  return navmc_main(argc, argv);
#endif
}
