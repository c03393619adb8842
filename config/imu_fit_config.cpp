// The units of a log and the fitted `imu:` block; see imu_fit_config.hpp.
#include "config/imu_fit_config.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/io/imu_log.hpp"
#include "analysis/strings.hpp"
#include "config/units.hpp"

namespace navmc::app {

using analysis::fmt;

namespace {

// SI value of one unit of `unit`, which must have dimension `d`.
double unit_factor(const char* option, const std::string& unit, const Dim& d, const char* what) {
  Quantity q;
  try {
    q = parse_quantity("1 " + unit);
  } catch (const UnitError& e) {
    throw ConfigError(std::string(option) + " '" + unit + "': " + e.what());
  }
  if (!q.had_unit || !(q.dim == d))
    throw ConfigError(std::string(option) + " '" + unit + "' is " + (q.had_unit ? si_unit(q.dim) : "not a unit") +
                      ", expected " + what + " (" + si_unit(d) + ")");
  return q.value;
}

std::string value(double si, const char* unit, const Dim& d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g %s", si / per_unit(unit, d), unit);
  return buf;
}

template <class Get>
std::string list3(const analysis::AllanFit& f, Get get, const char* unit, const Dim& d) {
  std::string s = "[";
  for (std::size_t a = 0; a < f.axes.size(); ++a) {
    if (a) s += ", ";
    s += value(get(f.axes[a]), unit, d);
  }
  return s + "]";
}

std::string range_text(const analysis::TauRange& r) {
  if (r.empty()) return "-";
  return fmt("%.3g", r.lo) + "-" + fmt("%.3g", r.hi);
}

template <class Get>
std::string ranges3(const analysis::AllanFit& f, Get get) {
  std::string s;
  for (std::size_t a = 0; a < f.axes.size(); ++a) {
    if (a) s += "; ";
    s += range_text(get(f.axes[a]));
  }
  return s;
}

void triad_yaml(std::ostringstream& os, const char* name, const analysis::AllanFit& f, const FitUnits& u) {
  using analysis::AxisFit;
  os << "  " << name << ":\n";
  os << "    # tau [s] where each term dominates (x; y; z):\n" << dominance_lines(f, "    #   ");
  os << "    noise: " << list3(f, [](const AxisFit& a) { return a.terms.white; }, u.noise, u.noise_dim)
     << "  # white noise N (" << (std::string(name) == "gyro" ? "ARW" : "VRW") << ")\n";
  os << "    bias_instability: {sigma: " << list3(f, [](const AxisFit& a) { return a.terms.gm_sigma; }, u.sigma, u.sigma_dim);
  if (f.correlation_time > 0.0) os << ", correlation_time: " << fmt("%.6g", f.correlation_time) << " s";
  os << "}  # first-order Gauss-Markov";
  if (f.correlation_time > 0.0 && std::isfinite(f.correlation_time_log_se))
    os << ", T 1-sigma factor " << fmt("%.3g", std::exp(f.correlation_time_log_se));
  os << "\n";
  os << "    random_walk: " << list3(f, [](const AxisFit& a) { return a.terms.random_walk; }, u.random_walk, u.random_walk_dim)
     << "  # rate random walk K\n";
  os << "    quantization: " << list3(f, [](const AxisFit& a) { return a.terms.quantization; }, u.quantization, u.quantization_dim)
     << "  # increment step q (ADEV q / (2 tau))\n";
  os << "    # IEEE bias instability B = peak ADEV of the Gauss-Markov part / 0.664: "
     << list3(f, [](const AxisFit& a) { return a.bias_instability; }, u.sigma, u.sigma_dim) << "\n";
  os << "    # minimum of the fitted ADEV (datasheet \"bias stability\" = minimum / 0.664): "
     << list3(f, [](const AxisFit& a) { return a.min_adev; }, u.sigma, u.sigma_dim) << " at tau [";
  for (std::size_t a = 0; a < f.axes.size(); ++a) os << (a ? ", " : "") << fmt("%.3g", f.axes[a].tau_at_min_adev);
  os << "] s\n";
  os << "    # rate ramp R (AVAR R^2 tau^2 / 2; navmc does not simulate it): "
     << list3(f, [](const AxisFit& a) { return a.ramp; }, u.ramp, u.ramp_dim) << "\n";
}

}  // namespace

double per_unit(const char* unit, const Dim& d) { return parse_quantity_as(std::string("1 ") + unit, d); }

ImuLog read_imu_log(const std::string& path, const LogFormat& f) {
  const std::string gu = f.gyro_unit.empty() ? (f.increments ? "rad" : "rad/s") : f.gyro_unit;
  const std::string au = f.accel_unit.empty() ? (f.increments ? "m/s" : "m/s^2") : f.accel_unit;
  analysis::io::ImuLogLayout layout;
  layout.columns = f.columns;
  layout.increments = f.increments;
  layout.gyro_si = f.increments ? unit_factor("--gyro-unit", gu, dims::angle, "an angle increment (--increments)")
                                : unit_factor("--gyro-unit", gu, dims::angular_rate, "an angular rate");
  layout.accel_si = f.increments ? unit_factor("--accel-unit", au, dims::velocity, "a velocity increment (--increments)")
                                 : unit_factor("--accel-unit", au, dims::acceleration, "an acceleration");
  try {
    return analysis::io::read_imu_log(path, layout);
  } catch (const analysis::io::FormatError& e) {
    throw ConfigError(e.what());
  }
}

std::string dominance_lines(const analysis::AllanFit& f, const std::string& prefix) {
  using analysis::AxisFit;
  using analysis::TauRange;
  struct Term {
    const char* name;
    TauRange AxisFit::*range;
  };
  static constexpr Term terms[] = {{"quantization", &AxisFit::quantization_range},
                                   {"noise", &AxisFit::white_range},
                                   {"bias instability", &AxisFit::gauss_markov_range},
                                   {"random walk", &AxisFit::random_walk_range},
                                   {"rate ramp", &AxisFit::ramp_range}};
  std::string out;
  for (const Term& t : terms) {
    bool any = false;
    for (const AxisFit& a : f.axes) any = any || !(a.*t.range).empty();
    if (!any) continue;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%-17s", t.name);
    out += prefix + buf + ranges3(f, [&](const AxisFit& a) { return a.*t.range; }) + "\n";
  }
  return out;
}

std::string fitted_imu_yaml(const ImuAllanFit& fit, const std::string& header) {
  std::ostringstream os;
  os << header;
  if (!header.empty() && header.back() != '\n') os << "\n";
  os << "imu:\n";
  os << "  rate: " << fmt("%.10g", 1.0 / fit.dt) << " Hz\n";
  triad_yaml(os, "gyro", fit.gyro, kGyroFitUnits);
  triad_yaml(os, "accel", fit.accel, kAccelFitUnits);
  return os.str();
}

}  // namespace navmc::app
