#include "app/commands.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/metrics/checks.hpp"
#include "app/check_report.hpp"
#include "config/checks_config.hpp"
#include "config/lint.hpp"
#include "app/run.hpp"
#include "config/scenario.hpp"
#include "engine/trial.hpp"
#ifdef NAVMC_MPI
#include "mpi/distributed.hpp"
#endif
#include "navmc/version.hpp"
#include "sim/imu/imu_allan.hpp"
#include "sim/trajectory/trajectory.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::app {
namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }



void print_summary(const Scenario& s, const RunResult& r, const fs::path& out,
                   const analysis::h5::GnssSkyData* sky = nullptr) {
  const analysis::RunSummary& m = r.summary;
  std::printf("\nnavmc run: %s  (%lld of %lld trials%s, %.2f s, %.1f trials/s)\n", s.name.c_str(),
              static_cast<long long>(r.trials_done), static_cast<long long>(r.trials_requested),
              r.complete ? "" : ", INCOMPLETE", r.seconds, m.trials_per_second);
  std::printf("  %-38s %12s\n", "metric", "value");
  auto row = [](const char* name, double v, const char* unit) { std::printf("  %-38s %12.4g %s\n", name, v, unit); };
  row("final horizontal error (RMS)", m.final_horizontal_rms, "m");
  row("final vertical error (RMS)", m.final_vertical_rms, "m");
  row("time-RMS horizontal error", m.time_rms_horizontal, "m");
  row("time-RMS vertical error", m.time_rms_vertical, "m");
  row("CEP50 of final horizontal error", m.cep50, "m");
  row("CEP95 of final horizontal error", m.cep95, "m");
  for (const auto& [name, share] : m.nees_inside_share) {
    const std::string block = name == "nees" ? "full state" : name.substr(name.find('_') + 1);
    const std::string label = "epochs with ANEES " + block + " in 95% bounds";
    std::printf("  %-38s %11.1f %%\n", label.c_str(), 100.0 * share);
  }
  if (const std::size_t d = engine::degenerate_states(s).size(); d > 0)  // (the full NEES's dof without them)
    std::printf("  %-38s %12zu\n", "full-state NEES: degenerate states out", d);
  if (s.gnss.enabled) {
    std::printf("  %-38s %12.4g  [%.4g, %.4g]\n", "mean NIS (95% bounds)", m.mean_nis, m.mean_nis_bounds.lower,
                m.mean_nis_bounds.upper);
    std::printf("  %-38s %11.1f %%\n", "epochs with mean NIS in 95% bounds", 100.0 * m.nis_inside_share);
  }
  if (sky) {
    std::printf("  %-38s %12lld\n", "fewest visible satellites", static_cast<long long>(sky->min_satellites));
    std::printf("  %-38s %12.4g\n", "largest PDOP", sky->max_pdop);
  }
  for (const auto& [name, total] : m.events) {  // the land-vehicle aids
    const std::string label = name + " updates per trial";
    std::printf("  %-38s %12.1f\n", label.c_str(), m.trials > 0 ? static_cast<double>(total) / m.trials : 0.0);
  }
  for (const auto& n : m.event_nis) {  // their NIS per dof over all updates (1 when consistent)
    const std::string label = n.name + " NIS per dof (95% bounds)";
    std::printf("  %-38s %12.4g  [%.4g, %.4g]\n", label.c_str(), n.nis_per_dof, n.bounds.lower, n.bounds.upper);
  }
  std::printf("  %-38s %12lld\n", s.filter.aiding.any() ? "rejected updates (gate)" : "rejected GNSS updates",
              static_cast<long long>(m.rejected_updates));
  std::printf("  %-38s %12lld\n", "saturated IMU samples", static_cast<long long>(m.saturated_samples));
  std::printf("  %-38s %12d\n", "diverged trials (excluded)", m.diverged_trials);
  std::printf("  results: %s\n", out.string().c_str());
}

// The model lint (lint.hpp) on stderr: one warning line per mismatched term;
// with a budget cause, its term's line first.
void print_mismatches(const Scenario& s, const std::optional<BudgetCause>& cause = std::nullopt) {
  std::vector<std::string> lines = model_mismatches(s);
  if (cause) {
    const std::string key = cause->source + ":";
    std::stable_partition(lines.begin(), lines.end(), [&](const std::string& l) { return l.rfind(key, 0) == 0; });
  }
  for (const std::string& line : lines) std::fprintf(stderr, "navmc: warning: %s\n", line.c_str());
}

}  // namespace

// Output target: refuse to overwrite without --force; the directory must be
// creatable. Errors here are bad input (exit 2), found before any work.
fs::path prepare_output(const std::string& requested, const std::string& fallback, bool force) {
  fs::path out = requested.empty() ? fs::path(fallback) : fs::path(requested);
  if (fs::exists(out) && !force)
    throw ConfigError(out.string() + ": output file exists (use --force to overwrite)");
  if (fs::exists(out) && fs::is_directory(out)) throw ConfigError(out.string() + ": output path is a directory");
  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  if (ec) throw ConfigError(out.string() + ": cannot create output directory: " + ec.message());
  return out;
}

bool generate_truth_or_report(const engine::Scenario& s, const std::string& scenario_file, sim::Truth& truth) {
  try {
    truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
    return true;
  } catch (const sim::TrajectoryError& e) {
    error_line(scenario_file + ": trajectory: " + e.what());
    return false;
  }
}

void error_line(std::string msg) {
#ifdef NAVMC_MPI  // MPI hook (issue 22): a lost rank is reported at once, by the MPI layer
  if (navmc::mpi::already_reported(msg)) return;
#endif
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
  for (char& ch : msg)
    if (ch == '\n' || ch == '\r') ch = ' ';
  std::fprintf(stderr, "navmc: error: %s\n", msg.c_str());
}

std::atomic<bool>& stop_flag() { return g_stop; }

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

int cmd_check(const std::string& scenario, const std::vector<std::string>& set) {
  try {
    const Scenario s = load_scenario(scenario, set);
    if (s.has_checks) validate_checks(s.checks, make_layout(s));
    const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);  // trajectory errors too
    std::cout << describe(s);
    // The lint's order: the term the budget finds the largest cause of the
    // filter's worst overconfidence (true/filter above 1.1) first, where the
    // covariance analysis takes the scenario. The total alone first (a
    // fraction of a second); the per-source budget only when it is needed.
    std::optional<BudgetCause> cause;
    bool covered = true;
    try {
      engine::check_covariance_scenario(s);
    } catch (const std::invalid_argument&) {
      covered = false;
    }
    // (a long run is left to navmc budget: check stays quick, about 3 s per 10^6 IMU steps)
    constexpr std::int64_t kMaxSteps = 1000000;
    if (covered && truth.intervals() > kMaxSteps) {
      std::cout << "# budget: skipped (" << truth.intervals() << " IMU steps; navmc budget names the largest cause)\n";
      covered = false;
    }
    try {
      if (covered && largest_cause(engine::covariance_analysis(s, truth, {false}, &stop_flag()), 1.1).has_value())
        cause = largest_cause(engine::covariance_analysis(s, truth, {}, &stop_flag()), 1.1);
    } catch (const std::exception& e) {
      std::cout << "# budget: not available (" << e.what() << ")\n";
    }
    if (cause) {
      char line[512];
      std::snprintf(line, sizeof line, "# budget: %s true/filter %.3g, largest source %s (%.1f%% of the true variance)\n",
                    cause->row.c_str(), cause->ratio, cause->source.c_str(), cause->share);
      std::cout << line;
    }
    print_mismatches(s, cause);
    std::cout << "# OK: " << scenario << " is valid\n";
    return kExitOk;
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  } catch (const sim::TrajectoryError& e) {
    error_line(scenario + ": trajectory: " + e.what());
    return kExitBadInput;
  }
}

int cmd_run(const RunCommand& c) {
  fs::path out;
  Scenario s;
  try {
    std::vector<std::string> set = c.set;
    if (c.trials) set.push_back("trials=" + std::to_string(*c.trials));
    if (c.seed) set.push_back("seed=" + std::to_string(*c.seed));
    s = load_scenario(c.scenario, set);
    if (s.has_checks) validate_checks(s.checks, make_layout(s));  // a bad declaration is bad input
    out = prepare_output(c.output, "results/" + s.name + ".h5", c.force);
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  }
  if (!c.quiet) print_mismatches(s);
  try {
    std::optional<analysis::h5::AtomicFile> file;
    try {
      file.emplace(out);  // proves the path writable before any work
    } catch (const std::exception& e) {
      error_line(out.string() + ": cannot write output: " + e.what());
      return kExitBadInput;
    }
    sim::Truth truth;
    if (!generate_truth_or_report(s, c.scenario, truth)) return kExitBadInput;
    RunOptions opt;
    opt.threads = c.threads;
    opt.quiet = c.quiet;
    opt.stop = &stop_flag();
    std::optional<analysis::h5::TrialWriter> per_trial;
    if (s.output.per_trial) {
      per_trial.emplace(file->root(), make_layout(s));
      opt.on_trial = [&](const analysis::TrialRecord& r) { per_trial->append(r); };
    }
    RunResult r = run_monte_carlo(s, truth, opt);
    if (r.trials_done == 0) {
      error_line("interrupted before any trial finished; nothing written");
      return kExitInterrupted;
    }
    const analysis::h5::RunMetadata meta = run_metadata(s, truth, r);
    analysis::h5::write_run(file->root(), *r.stats, r.summary, meta);
    file->commit();
    if (!c.quiet) print_summary(s, r, out, meta.gnss ? &*meta.gnss : nullptr);
    int status = kExitOk;
    if (c.check || s.has_checks) {
      const auto checks = s.has_checks ? s.checks : analysis::default_checks(s.gnss.enabled);
      const auto results = evaluate_checks(checks, *r.stats);
      std::printf("\nchecks (%s):\n", s.has_checks ? "scenario's checks block" : "default");
      if (!report_checks(results, std::cout)) status = kExitCheckFailed;
      std::cout.flush();
    }
    if (!r.ended_by.empty()) {  // e.g. a lost MPI rank: the finished trials are written
      error_line(r.ended_by);
      std::fprintf(stderr, "navmc: wrote the statistics of the first %lld of %lld trials%s\n",
                   static_cast<long long>(r.trials_done), static_cast<long long>(r.trials_requested),
                   r.complete ? "" : ", marked incomplete");
      return kExitRuntime;
    }
    if (!r.complete) {
      std::fprintf(stderr, "navmc: interrupted: wrote the statistics of the first %lld trials, marked incomplete\n",
                   static_cast<long long>(r.trials_done));
      return kExitInterrupted;
    }
    return status;
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
}

int cmd_allan(const AllanCommand& c) {
  fs::path out;
  Scenario s;
  double duration = 3.0 * 3600.0;
  try {
    s = load_scenario(c.scenario, c.set);
    if (!c.duration.empty()) {
      try {
        duration = parse_quantity_as(c.duration, dims::time);
      } catch (const UnitError& e) {
        throw ConfigError("--duration: " + std::string(e.what()));
      }
      if (!(duration > 0.0) || duration > 30 * 86400.0)
        throw ConfigError("--duration: must be positive and at most 30 days");
    }
    if (duration * s.imu.rate_hz < 4.0) throw ConfigError("--duration: shorter than 4 IMU samples");
    out = prepare_output(c.output, "results/" + s.name + "-allan.h5", c.force);
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  }
  try {
    analysis::h5::AtomicFile file(out);
    const sim::AllanResult a = sim::simulate_allan(s.imu, duration, s.seed, 0);
    if (stop_flag().load()) {
      error_line("interrupted; nothing written");
      return kExitInterrupted;
    }
    auto& root = file.root();
    root.set_attr("navmc_version", std::string(navmc::version));
    root.set_attr("scenario", s.resolved_yaml);
    root.set_attr("name", s.name);
    root.set_attr("created", analysis::h5::iso8601_utc_now());
    root.set_attr("seed", static_cast<std::uint64_t>(s.seed));
    root.set_attr("duration", duration);
    root.set_attr("dt", a.dt);
    root.write("tau", a.tau).set_attr("units", "s");
    auto put = [&](const std::string& group, const std::string& name, const Eigen::MatrixX3d& m, const char* units) {
      const analysis::RowMatrixXd r = m;
      root.require_group(group).write(name, r).set_attr("units", units);
    };
    put("gyro", "adev", a.gyro_adev, "rad/s");
    put("gyro", "theory", a.gyro_theory, "rad/s");
    put("accel", "adev", a.accel_adev, "m/s^2");
    put("accel", "theory", a.accel_theory, "m/s^2");
    root.write_int64("cluster_size", a.cluster_size);
    file.commit();
    if (!c.quiet) {
      std::printf("navmc allan: %s, %.0f s at %.0f Hz (%lld samples)\n", s.name.c_str(), duration, s.imu.rate_hz,
                  static_cast<long long>(a.samples));
      std::printf("  %10s  %-33s  %-33s\n", "tau [s]", "gyro ADEV x,y,z [deg/h]", "accel ADEV x,y,z [ug]");
      const double dph = 180.0 / 3.14159265358979323846 * 3600.0, ug = 1.0 / 9.80665e-6;
      for (std::size_t i = 0; i < a.tau.size(); ++i)
        std::printf("  %10.3f  %10.4g %10.4g %10.4g   %10.4g %10.4g %10.4g\n", a.tau[i],
                    a.gyro_adev(static_cast<Eigen::Index>(i), 0) * dph, a.gyro_adev(static_cast<Eigen::Index>(i), 1) * dph,
                    a.gyro_adev(static_cast<Eigen::Index>(i), 2) * dph, a.accel_adev(static_cast<Eigen::Index>(i), 0) * ug,
                    a.accel_adev(static_cast<Eigen::Index>(i), 1) * ug, a.accel_adev(static_cast<Eigen::Index>(i), 2) * ug);
      std::printf("  results: %s\n", out.string().c_str());
    }
    return kExitOk;
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
}

std::string find_plot_python(std::string& missing) {
  const char* candidates[] = {"/usr/bin/python3", "python3"};
  missing.clear();
  for (const char* py : candidates) {
    const std::string probe = std::string(py) + " -c 'import h5py' >/dev/null 2>&1";
    const std::string probe2 = std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1";
    const bool h5 = std::system(probe.c_str()) == 0;
    const bool mpl = std::system(probe2.c_str()) == 0;
    if (h5 && mpl) return py;
    if (missing.empty()) {
      if (!h5) missing += "python3-h5py";
      if (!mpl) missing += std::string(missing.empty() ? "" : " ") + "python3-matplotlib";
    }
  }
  return "";
}

std::string plot_script() {
  const char* env = std::getenv("NAVMC_PLOT_SCRIPT");
  if (env && *env) return env;
  return std::string(NAVMC_SOURCE_DIR_PATH) + "/analysis/plot/navmc_plot.py";
}
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

int cmd_plot(const std::string& result, const std::string& out_dir) {
  if (!fs::exists(result)) {
    error_line(result + ": no such file");
    return kExitBadInput;
  }
  std::string missing;
  const std::string py = find_plot_python(missing);
  if (py.empty()) {
    error_line("plotting needs Python 3 with h5py and matplotlib; missing: " + missing +
               " (install with: apt-get install " + missing + ")");
    return kExitRuntime;
  }
  std::string cmd = py + " " + shell_quote(plot_script()) + " " + shell_quote(result);
  if (!out_dir.empty()) cmd += " -o " + shell_quote(out_dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return WIFEXITED(rc) ? WEXITSTATUS(rc) : kExitRuntime;
  return kExitOk;
}

}  // namespace navmc::app
