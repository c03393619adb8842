// `navmc export` and `navmc replay`; see interop.hpp.
#include "app/interop.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/metrics/ensemble.hpp"
#include "app/commands.hpp"
#include "config/scenario.hpp"
#include "navmc/version.hpp"

namespace navmc::app {
namespace fs = std::filesystem;

int cmd_export(const ExportCommand& c) {
  engine::Scenario s;
  fs::path dir;
  DataFormat f{};
  try {
    const auto fmt = analysis::io::text_format_from(c.format);
    if (!fmt) throw ConfigError("--format must be kf-gins or csv (got '" + c.format + "')");
    f = *fmt;
    s = load_scenario(c.scenario, c.set);
    if (s.gnss.enabled && s.gnss.uses_satellites())
      throw ConfigError(c.scenario + ": gnss.solution: least_squares cannot be exported yet (only gnss.solution: fix)");
    if (s.filter.aiding.any())
      throw ConfigError(c.scenario + ": filter.aiding: land-vehicle aiding cannot be exported yet (no odometer "
                                     "format)");
    if (c.trial < 0 || c.trial >= s.trials)
      throw ConfigError("--trial " + std::to_string(c.trial) + ": the scenario has trials 0.." + std::to_string(s.trials - 1));
    dir = c.output.empty() ? fs::path("results/" + s.name + "-trial" + std::to_string(c.trial) + "-" + c.format)
                           : fs::path(c.output);
    const DataFiles files = data_files(dir, f);
    for (const fs::path& p : {files.imu, files.gnss, files.truth, files.initial})
      if (fs::exists(p) && !c.force) throw ConfigError(p.string() + ": output file exists (use --force to overwrite)");
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  }
  try {
    sim::Truth truth;
    if (!generate_truth_or_report(s, c.scenario, truth)) return kExitBadInput;
    const engine::RecordedData d = engine::trial_data(s, truth, c.trial);
    write_data(dir, f, d, s);
    if (!c.quiet) {
      const DataFiles files = data_files(dir, f);
      std::printf("navmc export: %s trial %lld (%s): %zu IMU increments at %.0f Hz, %zu GNSS fixes, truth at every IMU epoch\n",
                  s.name.c_str(), static_cast<long long>(c.trial), c.format.c_str(), d.imu.size(), 1.0 / d.dt,
                  d.gnss.size());
      for (const fs::path& p : {files.imu, files.gnss, files.truth, files.initial})
        std::printf("  %s\n", p.string().c_str());
    }
    return kExitOk;
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
}

int cmd_replay(const ReplayCommand& c) {
  engine::Scenario s;
  engine::RecordedData d;
  fs::path out;
  try {
    s = load_scenario(c.config, c.set);
    if (s.filter.aiding.any())
      throw ConfigError(c.config + ": filter.aiding: replay takes IMU and GNSS logs only (no odometer yet)");
    d = read_data(c.imu, c.gnss, c.truth, c.initial);
    out = prepare_output(c.output, "results/" + s.name + "-replay.h5", c.force);
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  }
  try {
    analysis::h5::AtomicFile file(out);
    const engine::ReplayResult r = engine::replay(s, d, &stop_flag());
    if (r.interrupted) {
      error_line("interrupted; nothing written");
      return kExitInterrupted;
    }
    analysis::EnsembleAccumulator acc(r.layout);
    acc.add(r.record);
    analysis::RunSummary sum = analysis::summarize(acc);
    analysis::h5::RunMetadata meta;
    meta.version = navmc::version;
    meta.scenario_yaml = s.resolved_yaml;
    meta.attributes["name"] = s.name;
    meta.attributes["replay_imu"] = c.imu;
    meta.attributes["replay_gnss"] = c.gnss;
    meta.attributes["replay_truth"] = c.truth;
    meta.created = analysis::h5::iso8601_utc_now();
    meta.trials_requested = 1;
    meta.complete = true;
    analysis::h5::write_run(file.root(), acc, sum, meta);
    analysis::h5::TrialWriter per_trial(file.root(), r.layout);
    per_trial.append(r.record);
    file.commit();
    if (!c.quiet) {
      std::printf("navmc replay: %zu IMU increments (%.0f Hz), %d fixes fused, %d gated out%s\n", d.imu.size(),
                  1.0 / d.dt, r.updates, r.rejected, c.truth.empty() ? ", no truth (errors NaN)" : "");
      if (!c.truth.empty()) {
        std::printf("  final horizontal error %.4g m, vertical %.4g m; time-RMS horizontal %.4g m\n",
                    sum.final_horizontal_rms, sum.final_vertical_rms, sum.time_rms_horizontal);
      }
      std::printf("  results: %s\n", out.string().c_str());
    }
    return kExitOk;
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
}

}  // namespace navmc::app
