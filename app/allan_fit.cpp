// `navmc allan --fit LOG`; see allan_fit.hpp for the log format and outputs.
#include "app/allan_fit.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "analysis/allan/allan.hpp"
#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/io/temp_file.hpp"
#include "app/commands.hpp"
#include "config/node.hpp"
#include "config/units.hpp"
#include "navmc/version.hpp"

namespace navmc::app {
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kMinSamples = 64;  // 6 octave taus: enough for the five terms
constexpr double kMaxRateHz = 2000.0;     // navmc's IMU rate limit (sensors_config.cpp)
constexpr int kRoles = 7;
constexpr const char* kRoleNames[kRoles] = {"time", "gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};

[[noreturn]] void fail_at(const std::string& path, int line, const std::string& msg) {
  throw ConfigError(path + ":" + std::to_string(line) + ": " + msg);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

// Fields of a line: comma-separated when it has a comma, else whitespace-separated.
std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> f;
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      f.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return f;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t j = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > j) f.emplace_back(line.substr(j, i - j));
  }
  return f;
}

bool parse_number(std::string_view s, double& v) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

// Header name -> comparable form: a trailing "(unit)" / "[unit]" dropped,
// lower case, without ' ', '_', '-', '.'.
std::string normalize(std::string_view s) {
  s = trim(s);
  if (!s.empty() && (s.back() == ')' || s.back() == ']')) {
    const std::size_t open = s.find_last_of(s.back() == ')' ? '(' : '[');
    if (open != std::string_view::npos && open > 0) s = trim(s.substr(0, open));
  }
  std::string out;
  for (const char ch : s)
    if (ch != ' ' && ch != '_' && ch != '-' && ch != '.') out += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

// The role names a header is searched for (allan_fit.hpp).
std::vector<std::string> aliases(int role) {
  if (role == 0) return {"t", "time", "timestamp", "sec", "seconds"};
  const char axis = "xyz"[(role - 1) % 3];
  static const char* const gyro[] = {"g", "gyro", "gyr", "gyroscope", "w", "omega", "wib", "angvel", "dtheta", "dang"};
  static const char* const accel[] = {"a", "acc", "accel", "accelerometer", "f", "fib", "dv", "dvel"};
  std::vector<std::string> out;
  if (role <= 3) {
    for (const char* p : gyro) out.push_back(std::string(p) + axis);
  } else {
    for (const char* p : accel) out.push_back(std::string(p) + axis);
  }
  return out;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += sep;
    s += v[i];
  }
  return s;
}

// Field index (0-based) of each role.
std::array<std::size_t, kRoles> resolve_columns(const std::string& spec, const std::vector<std::string>* header,
                                                std::size_t nfields, const std::string& path, int line) {
  std::array<std::size_t, kRoles> col{};
  if (spec.empty()) {
    if (!header) {
      if (nfields < kRoles)
        fail_at(path, line,
                "expected at least 7 fields (time, gyro x, y, z, accel x, y, z), found " + std::to_string(nfields));
      for (int r = 0; r < kRoles; ++r) col[static_cast<std::size_t>(r)] = static_cast<std::size_t>(r);
      return col;
    }
    for (int r = 0; r < kRoles; ++r) {
      const std::vector<std::string> names = aliases(r);
      bool found = false;
      for (std::size_t k = 0; k < header->size() && !found; ++k) {
        if (std::find(names.begin(), names.end(), normalize((*header)[k])) != names.end()) {
          col[static_cast<std::size_t>(r)] = k;
          found = true;
        }
      }
      if (!found)
        fail_at(path, line,
                std::string("the header has no ") + kRoleNames[r] + " column (names tried: " + join(names, ", ") +
                    "); name the columns with --columns, e.g. --columns t,gx,gy,gz,ax,ay,az");
    }
  } else {
    std::vector<std::string> items;
    for (const std::string& s : split_fields(spec))
      if (!s.empty()) items.push_back(s);
    if (items.size() != static_cast<std::size_t>(kRoles))
      throw ConfigError("--columns: expected 7 entries (time, gyro x, y, z, accel x, y, z), got " +
                        std::to_string(items.size()));
    for (int r = 0; r < kRoles; ++r) {
      const std::string& it = items[static_cast<std::size_t>(r)];
      std::size_t& c = col[static_cast<std::size_t>(r)];
      if (std::all_of(it.begin(), it.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)) != 0; })) {
        const long k = std::strtol(it.c_str(), nullptr, 10);
        if (k < 1 || static_cast<std::size_t>(k) > nfields)
          throw ConfigError("--columns: field " + it + " of " + kRoleNames[r] + ", but " + path + " has " +
                            std::to_string(nfields) + " fields per line (1 = first)");
        c = static_cast<std::size_t>(k - 1);
        continue;
      }
      if (!header)
        throw ConfigError("--columns: '" + it + "' is a name, but " + path +
                          " has no header line; give field numbers (1 = first)");
      // an exact name first, then the normalized form
      auto exact = std::find(header->begin(), header->end(), it);
      if (exact == header->end())
        exact = std::find_if(header->begin(), header->end(), [&](const std::string& h) { return normalize(h) == normalize(it); });
      if (exact != header->end()) {
        c = static_cast<std::size_t>(exact - header->begin());
        continue;
      }
      {
        throw ConfigError("--columns: no column '" + it + "' in the header of " + path + " (" + join(*header, ", ") + ")");
      }
    }
  }
  for (int a = 0; a < kRoles; ++a)
    for (int b = 0; b < a; ++b)
      if (col[static_cast<std::size_t>(a)] == col[static_cast<std::size_t>(b)])
        throw ConfigError(std::string("--columns: ") + kRoleNames[b] + " and " + kRoleNames[a] + " are the same field (" +
                          std::to_string(col[static_cast<std::size_t>(a)] + 1) + ")");
  return col;
}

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

// ---------------------------------------------------------------- display units

// The display units of one triad's fitted terms (as the presets write them).
struct FitUnits {
  const char* noise;
  Dim noise_dim;
  const char* sigma;
  Dim sigma_dim;
  const char* random_walk;
  Dim random_walk_dim;
  const char* quantization;
  Dim quantization_dim;
  const char* ramp;
  Dim ramp_dim;
};
const FitUnits kGyroUnits{"deg/sqrt(h)", dims::angle_random_walk, "deg/h",  dims::angular_rate,
                          "deg/h/sqrt(h)", dims::rate_random_walk, "rad",  dims::angle,
                          "deg/h^2",     dims::angular_accel};
const FitUnits kAccelUnits{"ug/sqrt(Hz)", dims::velocity_random_walk, "ug",  dims::acceleration,
                           "ug/sqrt(h)",  dims::accel_random_walk,    "m/s", dims::velocity,
                           "ug/h",        dims::jerk};

double per_unit(const char* unit, const Dim& d) { return parse_quantity_as(std::string("1 ") + unit, d); }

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

// "name a-b; c-d; e-f" for each term that dominates somewhere, one per line after `prefix`.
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

// ---------------------------------------------------------------- outputs

analysis::RowMatrixXd row_major(const Eigen::MatrixXd& m) { return m; }

void write_triad(analysis::h5::Group& root, const char* name, const Eigen::MatrixXd& adev, const analysis::AllanFit& f,
                 const char* rate_unit, const char* noise_unit, const char* rw_unit, const char* q_unit,
                 const char* ramp_unit) {
  analysis::h5::Group g = root.require_group(name);
  g.write("adev", row_major(adev)).set_attr("units", rate_unit);
  g.write("lower", row_major(f.lower)).set_attr("units", rate_unit);
  g.write("upper", row_major(f.upper)).set_attr("units", rate_unit);
  g.write("fit", row_major(f.fit)).set_attr("units", rate_unit);
  g.write("edf", row_major(f.edf)).set_attr("units", "1");
  auto put = [&](const char* key, const char* units, auto get) {
    std::vector<double> v;
    for (const analysis::AxisFit& a : f.axes) v.push_back(get(a));
    g.set_attr(key, v);
    g.set_attr(std::string(key) + "_units", units);
  };
  using analysis::AxisFit;
  put("noise", noise_unit, [](const AxisFit& a) { return a.terms.white; });
  put("noise_se", noise_unit, [](const AxisFit& a) { return a.white_se; });
  put("gm_sigma", rate_unit, [](const AxisFit& a) { return a.terms.gm_sigma; });
  put("gm_sigma_se", rate_unit, [](const AxisFit& a) { return a.gm_sigma_se; });
  put("random_walk", rw_unit, [](const AxisFit& a) { return a.terms.random_walk; });
  put("random_walk_se", rw_unit, [](const AxisFit& a) { return a.random_walk_se; });
  put("quantization", q_unit, [](const AxisFit& a) { return a.terms.quantization; });
  put("ramp", ramp_unit, [](const AxisFit& a) { return a.ramp; });
  put("bias_instability", rate_unit, [](const AxisFit& a) { return a.bias_instability; });
  put("min_adev", rate_unit, [](const AxisFit& a) { return a.min_adev; });
  put("taus_inside", "1", [](const AxisFit& a) { return static_cast<double>(a.taus_inside); });
  put("taus_used", "1", [](const AxisFit& a) { return static_cast<double>(a.taus_used); });
  g.set_attr("correlation_time", f.correlation_time);
  g.set_attr("correlation_time_units", "s");
  g.set_attr("correlation_time_log_se", f.correlation_time_log_se);
}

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

}  // namespace

// ---------------------------------------------------------------- reading

ImuLog read_imu_log(const std::string& path, const LogFormat& f) {
  const std::string gu = f.gyro_unit.empty() ? (f.increments ? "rad" : "rad/s") : f.gyro_unit;
  const std::string au = f.accel_unit.empty() ? (f.increments ? "m/s" : "m/s^2") : f.accel_unit;
  const double gyro_si = f.increments ? unit_factor("--gyro-unit", gu, dims::angle, "an angle increment (--increments)")
                                      : unit_factor("--gyro-unit", gu, dims::angular_rate, "an angular rate");
  const double accel_si = f.increments ? unit_factor("--accel-unit", au, dims::velocity, "a velocity increment (--increments)")
                                       : unit_factor("--accel-unit", au, dims::acceleration, "an acceleration");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the log file");

  ImuLog log;
  std::vector<int> line_of;  // line number of each sample (for the irregular-step report)
  std::vector<std::string> header;
  bool have_layout = false;
  std::size_t nfields = 0;
  int layout_line = 0;
  std::array<std::size_t, kRoles> col{};
  std::string raw;
  int lineno = 0;
  while (std::getline(in, raw)) {
    ++lineno;
    std::string_view line = raw;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const std::vector<std::string> fields = split_fields(line);
    if (!have_layout) {
      have_layout = true;
      nfields = fields.size();
      layout_line = lineno;
      double v = 0.0;
      const bool numeric = std::all_of(fields.begin(), fields.end(), [&](const std::string& s) { return parse_number(s, v); });
      if (!numeric) {
        header = fields;
        col = resolve_columns(f.columns, &header, nfields, path, lineno);
        for (std::size_t c : col) log.columns.push_back(header[c]);
        continue;
      }
      col = resolve_columns(f.columns, nullptr, nfields, path, lineno);
      for (std::size_t c : col) log.columns.push_back(std::string("#") += std::to_string(c + 1));
    }
    if (fields.size() != nfields)
      fail_at(path, lineno,
              "expected " + std::to_string(nfields) + " fields (as on line " + std::to_string(layout_line) + "), found " +
                  std::to_string(fields.size()));
    double v[kRoles];
    for (int r = 0; r < kRoles; ++r) {
      const std::string& s = fields[col[static_cast<std::size_t>(r)]];
      if (!parse_number(s, v[r]))
        fail_at(path, lineno,
                std::string(kRoleNames[r]) + " (field " + std::to_string(col[static_cast<std::size_t>(r)] + 1) + ") '" + s +
                    "' is not a finite number");
    }
    if (!log.time.empty() && !(v[0] > log.time.back()))
      fail_at(path, lineno, std::string("time ") + fmt("%.17g", v[0]) + " s is not after the previous " + fmt("%.17g", log.time.back()) + " s");
    log.time.push_back(v[0]);
    line_of.push_back(lineno);
    for (int i = 0; i < 3; ++i) log.increments.push_back(v[1 + i] * gyro_si);
    for (int i = 0; i < 3; ++i) log.increments.push_back(v[4 + i] * accel_si);
  }
  if (in.bad()) throw ConfigError(path + ": read error");
  log.samples = static_cast<std::int64_t>(log.time.size());
  if (log.samples < kMinSamples)
    throw ConfigError(path + ": " + std::to_string(log.samples) + " data lines; the fit needs at least " +
                      std::to_string(kMinSamples));

  // Median time step, then the rate check and the irregular steps.
  std::vector<double> steps(log.time.size() - 1);
  for (std::size_t k = 0; k + 1 < log.time.size(); ++k) steps[k] = log.time[k + 1] - log.time[k];
  std::vector<double> sorted = steps;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  log.dt = *mid;
  if (1.0 / log.dt > kMaxRateHz)
    throw ConfigError(path + ": the median time step " + fmt("%.6g", log.dt) + " s gives " + fmt("%.6g", 1.0 / log.dt) +
                      " Hz, above navmc's IMU limit of 2 kHz (is the time column in seconds?)");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k] < 0.5 * log.dt || steps[k] > 1.5 * log.dt) {
      if (log.irregular_steps == 0) log.first_irregular_line = line_of[k + 1];
      ++log.irregular_steps;
    }
  }
  if (!f.increments)
    for (double& x : log.increments) x *= log.dt;  // rate -> increment over the median step
  return log;
}

// ---------------------------------------------------------------- the fit

ImuAllanFit fit_imu_log(const ImuLog& log, const analysis::AllanFitOptions& options) {
  const std::int64_t n = log.samples;
  if (n < kMinSamples || log.increments.size() != static_cast<std::size_t>(n) * 6 || !(log.dt > 0.0))
    throw std::invalid_argument("fit_imu_log: a log of at least 64 samples with six channels is needed");
  double mean[6] = {0, 0, 0, 0, 0, 0};
  for (std::int64_t k = 0; k < n; ++k)
    for (int c = 0; c < 6; ++c) mean[c] += log.increments[static_cast<std::size_t>(k * 6 + c)];
  for (double& m : mean) m /= static_cast<double>(n);
  analysis::AllanAccumulator acc(n, 6, analysis::octave_cluster_sizes(n));
  double x[6];
  for (std::int64_t k = 0; k < n; ++k) {
    for (int c = 0; c < 6; ++c) x[c] = log.increments[static_cast<std::size_t>(k * 6 + c)] - mean[c];
    acc.add(x);
  }
  ImuAllanFit r;
  r.dt = log.dt;
  r.samples = n;
  r.cluster_size = acc.cluster_sizes();
  for (const std::int64_t m : r.cluster_size) r.tau.push_back(static_cast<double>(m) * log.dt);
  const Eigen::MatrixXd adev = acc.adev(log.dt);
  r.gyro_adev = adev.leftCols(3);
  r.accel_adev = adev.rightCols(3);
  auto fit = [&](const char* triad, const Eigen::MatrixXd& adev) {
    try {
      return analysis::fit_allan({r.tau, r.cluster_size, n, adev}, options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(triad) + " " + e.what());
    }
  };
  r.gyro = fit("gyro", r.gyro_adev);
  r.accel = fit("accel", r.accel_adev);
  return r;
}

std::string fitted_imu_yaml(const ImuAllanFit& fit, const std::string& header) {
  std::ostringstream os;
  os << header;
  if (!header.empty() && header.back() != '\n') os << "\n";
  os << "imu:\n";
  os << "  rate: " << fmt("%.10g", 1.0 / fit.dt) << " Hz\n";
  triad_yaml(os, "gyro", fit.gyro, kGyroUnits);
  triad_yaml(os, "accel", fit.accel, kAccelUnits);
  return os.str();
}

// ---------------------------------------------------------------- the command

int cmd_allan_fit(const AllanFitCommand& c) {
  const analysis::AllanFitOptions options;
  fs::path yaml_path, h5_path;
  ImuLog log;
  ImuAllanFit fit;
  try {
    const std::string stem = fs::path(c.log).stem().string();
    yaml_path = prepare_output(c.output, "results/" + stem + "-imu.yaml", c.force);
    if (yaml_path.extension() == ".h5")
      throw ConfigError(yaml_path.string() + ": the output is the YAML file; the HDF5 file is written beside it");
    h5_path = fs::path(yaml_path).replace_extension(".h5");
    (void)prepare_output(h5_path.string(), "", c.force);
    if (!fs::exists(c.log)) throw ConfigError(c.log + ": no such log file");
    log = read_imu_log(c.log, {c.columns, c.gyro_unit, c.accel_unit, c.increments});
    if (stop_flag().load()) {
      error_line("interrupted; nothing written");
      return kExitInterrupted;
    }
    try {
      fit = fit_imu_log(log, options);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(c.log + ": cannot fit the Allan deviation: " + e.what());
    }
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  }
  if (log.irregular_steps > 0)
    std::fprintf(stderr,
                 "navmc: warning: %s: %lld time steps outside [0.5, 1.5] x the median %.6g s (first at line %d); "
                 "the Allan deviation assumes uniform sampling\n",
                 c.log.c_str(), static_cast<long long>(log.irregular_steps), log.dt, log.first_irregular_line);

  const double duration = static_cast<double>(log.samples) * log.dt;
  const std::string created = analysis::h5::iso8601_utc_now();
  std::ostringstream header;
  header << "# navmc IMU model fitted by `navmc allan --fit` (navmc " << navmc::version << ", " << created << ")\n"
         << "# log: " << c.log << "; " << log.samples << " samples at " << fmt("%.6g", 1.0 / log.dt) << " Hz ("
         << fmt("%.6g", duration) << " s); fields used: " << join(log.columns, ", ") << "\n"
         << "# The in-run terms of IEEE Std 952 fitted to the overlapping Allan variance (weighted least squares,\n"
         << "# one Gauss-Markov correlation time per triad). Load it with `include:` in a scenario, e.g.\n"
         << "#   include: " << yaml_path.filename().string() << "   # a path relative to the scenario file\n"
         << "#   imu: {preset: tactical}   # optional: the terms a static log cannot show (turn-on bias,\n"
         << "#                             # scale factor, ...) from a preset, under the fitted ones\n";
  const std::string yaml = fitted_imu_yaml(fit, header.str());

  try {
    // The YAML goes to its temporary file first, the HDF5 is committed, then the YAML is renamed.
    const fs::path yaml_tmp = analysis::io::temp_path_for(yaml_path);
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
      analysis::h5::AtomicFile file(h5_path);
      auto& root = file.root();
      root.set_attr("navmc_version", std::string(navmc::version));
      root.set_attr("created", created);
      root.set_attr("name", fs::path(c.log).stem().string());
      root.set_attr("log", c.log);
      root.set_attr("columns", log.columns);
      root.set_attr("increments", static_cast<std::int64_t>(c.increments ? 1 : 0));
      root.set_attr("dt", log.dt);
      root.set_attr("samples", static_cast<std::int64_t>(log.samples));
      root.set_attr("duration", duration);
      root.set_attr("confidence", options.confidence);
      root.set_attr("irregular_steps", static_cast<std::int64_t>(log.irregular_steps));
      root.set_attr("imu_yaml", yaml);
      root.write("tau", fit.tau).set_attr("units", "s");
      root.write_int64("cluster_size", fit.cluster_size);
      write_triad(root, "gyro", fit.gyro_adev, fit.gyro, "rad/s", "rad/sqrt(s)", "rad/s/sqrt(s)", "rad", "rad/s^2");
      write_triad(root, "accel", fit.accel_adev, fit.accel, "m/s^2", "m/s/sqrt(s)", "m/s^2/sqrt(s)", "m/s", "m/s^3");
      file.commit();
    } catch (...) {
      std::error_code ec;
      fs::remove(yaml_tmp, ec);
      throw;
    }
    fs::rename(yaml_tmp, yaml_path);
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }

  if (!c.quiet) {
    std::printf("navmc allan --fit: %s, %lld samples at %.6g Hz (%.6g s), fields %s\n", c.log.c_str(),
                static_cast<long long>(log.samples), 1.0 / log.dt, duration, join(log.columns, ", ").c_str());
    print_triad("gyro", fit.gyro, kGyroUnits, options.confidence);
    print_triad("accel", fit.accel, kAccelUnits, options.confidence);
    std::printf("  results: %s, %s\n", yaml_path.string().c_str(), h5_path.string().c_str());
  }
  if (!c.plot) return kExitOk;
  std::string missing;
  const std::string py = find_plot_python(missing);
  if (py.empty()) {
    std::fprintf(stderr, "navmc: note: no plot: it needs Python 3 with h5py and matplotlib; missing: %s (apt-get install %s)\n",
                 missing.c_str(), missing.c_str());
    return kExitOk;
  }
  std::string cmd = py + " " + shell_quote(plot_script()) + " " + shell_quote(h5_path.string());
  if (c.quiet) cmd += " > /dev/null";
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    error_line(std::string("the plot failed (") + plot_script() + "); " + yaml_path.string() + " and " + h5_path.string() +
               " are written");
    return kExitRuntime;
  }
  return kExitOk;
}

}  // namespace navmc::app
