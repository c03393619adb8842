// `navmc allan --fit LOG`; see allan_fit.hpp.
#include "app/allan_fit.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "analysis/io/allan_file.hpp"
#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/io/temp_file.hpp"
#include "analysis/strings.hpp"
#include "app/commands.hpp"
#include "navmc/version.hpp"

namespace navmc::app {
namespace fs = std::filesystem;
using analysis::fmt;
using analysis::join;

namespace {

void print_triad(const char* name, const analysis::AllanFit& f, const FitUnits& u, double confidence) {
  using analysis::AxisFit;
  std::printf("  %s: correlation time %s", name, f.correlation_time > 0.0 ? (fmt("%.4g", f.correlation_time) + " s").c_str() : "- (no Gauss-Markov term)");
  if (f.correlation_time > 0.0 && std::isfinite(f.correlation_time_log_se))
    std::printf(" (1-sigma factor %.3g)", std::exp(f.correlation_time_log_se));
  std::printf("\n    %-26s %-15s %12s %12s %12s\n", "term", "unit", "x", "y", "z");
  auto row = [&](const char* label, const char* unit, const Dim& d, auto get) {
    std::printf("    %-26s %-15s", label, unit);
    for (const AxisFit& a : f.axes) std::printf(" %12.4g", get(a) / per_unit(unit, d));
    std::printf("\n");
  };
  row("quantization q", u.quantization, u.quantization_dim, [](const AxisFit& a) { return a.terms.quantization; });
  row("noise N", u.noise, u.noise_dim, [](const AxisFit& a) { return a.terms.white; });
  row("Gauss-Markov sigma", u.sigma, u.sigma_dim, [](const AxisFit& a) { return a.terms.gm_sigma; });
  row("bias instability B (IEEE)", u.sigma, u.sigma_dim, [](const AxisFit& a) { return a.bias_instability; });
  row("random walk K", u.random_walk, u.random_walk_dim, [](const AxisFit& a) { return a.terms.random_walk; });
  row("rate ramp R", u.ramp, u.ramp_dim, [](const AxisFit& a) { return a.ramp; });
  std::printf("    %-26s %-15s", "ADEV minimum", u.sigma);
  for (const AxisFit& a : f.axes) std::printf(" %12.4g", a.min_adev / per_unit(u.sigma, u.sigma_dim));
  std::string label = "fit inside the ";
  label += fmt("%.0f", 100.0 * confidence);
  label += "% intervals";
  std::printf("\n    %-42s", label.c_str());
  for (const AxisFit& a : f.axes) std::printf(" %12s", (std::to_string(a.taus_inside) + "/" + std::to_string(a.taus_used)).c_str());
  std::printf("\n    tau [s] where each term dominates (x; y; z):\n%s", dominance_lines(f, "      ").c_str());
  // A model that misses the data is said so: e.g. quantization steps far above
  // the white noise per sample, whose residual is then not white (sim/imu/imu_allan.hpp).
  for (std::size_t i = 0; i < f.axes.size(); ++i) {
    const AxisFit& a = f.axes[i];
    if (a.taus_used > 0 && a.taus_inside < 0.9 * a.taus_used)
      std::fprintf(stderr,
                   "navmc: warning: %s axis %c: the fitted model lies inside the data's intervals at only %d of %d taus; "
                   "the log's ADEV has a shape the IEEE 952 terms do not describe (check the plot)\n",
                   name, "xyz"[i], a.taus_inside, a.taus_used);
  }
}

// A command's log and its output paths, then its fit (bad input: ConfigError, nothing written).
struct Fitted {
  fs::path yaml_path, h5_path;
  ImuLog log;
  ImuAllanFit fit;
};

Fitted read_log(const AllanFitCommand& c) {
  Fitted r;
  const std::string stem = fs::path(c.log).stem().string();
  r.yaml_path = prepare_output(c.output, "results/" + stem + "-imu.yaml", c.force);
  if (r.yaml_path.extension() == ".h5")
    throw ConfigError(r.yaml_path.string() + ": the output is the YAML file; the HDF5 file is written beside it");
  r.h5_path = fs::path(r.yaml_path).replace_extension(".h5");
  (void)prepare_output(r.h5_path.string(), "", c.force);
  if (!fs::exists(c.log)) throw ConfigError(c.log + ": no such log file");
  r.log = read_imu_log(c.log, {c.columns, c.gyro_unit, c.accel_unit, c.increments});
  return r;
}

void fit_log(const AllanFitCommand& c, const analysis::AllanFitOptions& options, Fitted& r) {
  try {
    r.fit = analysis::fit_imu_log(r.log, options);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.log + ": cannot fit the Allan deviation: " + e.what());
  }
}

// The comment lines above the fitted imu: block.
std::string yaml_header(const AllanFitCommand& c, const Fitted& r, const std::string& created) {
  const double duration = static_cast<double>(r.log.samples) * r.log.dt;
  std::ostringstream header;
  header << "# navmc IMU model fitted by `navmc allan --fit` (navmc " << navmc::version << ", " << created << ")\n"
         << "# log: " << c.log << "; " << r.log.samples << " samples at " << fmt("%.6g", 1.0 / r.log.dt) << " Hz ("
         << fmt("%.6g", duration) << " s); fields used: " << join(r.log.columns, ", ") << "\n"
         << "# The in-run terms of IEEE Std 952 fitted to the overlapping Allan variance (weighted least squares,\n"
         << "# one Gauss-Markov correlation time per triad). Load it with `include:` in a scenario, e.g.\n"
         << "#   include: " << r.yaml_path.filename().string() << "   # a path relative to the scenario file\n"
         << "#   imu: {preset: tactical}   # optional: the terms a static log cannot show (turn-on bias,\n"
         << "#                             # scale factor, ...) from a preset, under the fitted ones\n";
  return header.str();
}

// The YAML goes to its temporary file first, the HDF5 is committed, then the YAML is renamed.
void write_outputs(const AllanFitCommand& c, const analysis::AllanFitOptions& options, const Fitted& r,
                   const std::string& yaml, const std::string& created) {
  const fs::path yaml_tmp = analysis::io::temp_path_for(r.yaml_path);
  {
    std::ofstream y(yaml_tmp);
    y << yaml;
    y.close();
    if (!y) {
      std::error_code ec;
      fs::remove(yaml_tmp, ec);
      throw std::runtime_error(yaml_tmp.string() + ": cannot write");
    }
  }
  try {
    analysis::h5::AtomicFile file(r.h5_path);
    auto& root = file.root();
    root.set_attr("navmc_version", std::string(navmc::version));
    root.set_attr("created", created);
    root.set_attr("name", fs::path(c.log).stem().string());
    root.set_attr("log", c.log);
    root.set_attr("columns", r.log.columns);
    root.set_attr("increments", static_cast<std::int64_t>(c.increments ? 1 : 0));
    root.set_attr("dt", r.log.dt);
    root.set_attr("samples", static_cast<std::int64_t>(r.log.samples));
    root.set_attr("duration", static_cast<double>(r.log.samples) * r.log.dt);
    root.set_attr("confidence", options.confidence);
    root.set_attr("irregular_steps", static_cast<std::int64_t>(r.log.irregular_steps));
    root.set_attr("imu_yaml", yaml);
    analysis::h5::write_imu_fit(root, r.fit);
    file.commit();
  } catch (...) {
    std::error_code ec;
    fs::remove(yaml_tmp, ec);
    throw;
  }
  fs::rename(yaml_tmp, r.yaml_path);
}

void print_fit(const AllanFitCommand& c, const analysis::AllanFitOptions& options, const Fitted& r) {
  std::printf("navmc allan --fit: %s, %lld samples at %.6g Hz (%.6g s), fields %s\n", c.log.c_str(),
              static_cast<long long>(r.log.samples), 1.0 / r.log.dt, static_cast<double>(r.log.samples) * r.log.dt,
              join(r.log.columns, ", ").c_str());
  print_triad("gyro", r.fit.gyro, kGyroFitUnits, options.confidence);
  print_triad("accel", r.fit.accel, kAccelFitUnits, options.confidence);
  std::printf("  results: %s, %s\n", r.yaml_path.string().c_str(), r.h5_path.string().c_str());
}

// The plot of the HDF5 file, when Python with h5py and matplotlib is there.
int plot_fit(const AllanFitCommand& c, const Fitted& r) {
  std::string missing;
  const std::string py = find_plot_python(missing);
  if (py.empty()) {
    std::fprintf(stderr, "navmc: note: no plot: it needs Python 3 with h5py and matplotlib; missing: %s (apt-get install %s)\n",
                 missing.c_str(), missing.c_str());
    return kExitOk;
  }
  std::string cmd = py + " " + shell_quote(plot_script()) + " " + shell_quote(r.h5_path.string());
  if (c.quiet) cmd += " > /dev/null";
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    error_line(std::string("the plot failed (") + plot_script() + "); " + r.yaml_path.string() + " and " +
               r.h5_path.string() + " are written");
    return kExitRuntime;
  }
  return kExitOk;
}

}  // namespace

int cmd_allan_fit(const AllanFitCommand& c) {
  const analysis::AllanFitOptions options;
  Fitted r;
  try {
    r = read_log(c);
    if (stop_flag().load()) {
      error_line("interrupted; nothing written");
      return kExitInterrupted;
    }
    fit_log(c, options, r);
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  }
  if (r.log.irregular_steps > 0)
    std::fprintf(stderr,
                 "navmc: warning: %s: %lld time steps outside [0.5, 1.5] x the median %.6g s (first at line %d); "
                 "the Allan deviation assumes uniform sampling\n",
                 c.log.c_str(), static_cast<long long>(r.log.irregular_steps), r.log.dt, r.log.first_irregular_line);
  const std::string created = analysis::h5::iso8601_utc_now();
  const std::string yaml = fitted_imu_yaml(r.fit, yaml_header(c, r, created));
  try {
    write_outputs(c, options, r, yaml, created);
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
  if (!c.quiet) print_fit(c, options, r);
  if (!c.plot) return kExitOk;
  return plot_fit(c, r);
}

}  // namespace navmc::app
