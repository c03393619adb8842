#include "app/interop.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/io/temp_file.hpp"
#include "analysis/metrics/ensemble.hpp"
#include "app/commands.hpp"
#include "config/node.hpp"
#include "config/scenario.hpp"
#include "engine/beliefs.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "navmc/version.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::app {
namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::optional<DataFormat> format_from(const std::string& w) {
  if (w == "kf-gins") return DataFormat::kf_gins;
  if (w == "csv") return DataFormat::csv;
  return std::nullopt;
}

// Geodetic position [deg, deg, m], NED velocity, roll/pitch/yaw [deg] of a state.
struct Geo {
  Vector3d llh, v_n, rpy_deg;
};
Geo to_geo(const nav::NavState& s) {
  const nav::Geodetic g = nav::ecef_to_geodetic(s.r_eb_e);
  const Matrix3d C_e_n = nav::C_e_n(g.latitude, g.longitude);
  return {Vector3d(g.latitude / kDeg, g.longitude / kDeg, g.height), C_e_n * s.v_eb_e,
          nav::dcm_to_euler(C_e_n * s.C_b_e) / kDeg};
}
nav::NavState from_geo(const Vector3d& llh, const Vector3d& v_n, const Vector3d& rpy_deg) {
  nav::NavState s;
  s.r_eb_e = nav::geodetic_to_ecef({llh(0) * kDeg, llh(1) * kDeg, llh(2)});
  const Matrix3d C_n_e = nav::C_e_n(llh(0) * kDeg, llh(1) * kDeg).transpose();
  s.v_eb_e = C_n_e * v_n;
  s.C_b_e = C_n_e * nav::euler_to_dcm(rpy_deg * kDeg);
  return s;
}

// One text line of numbers, 17 significant digits, separated by sep.
class Line {
 public:
  explicit Line(char sep) : sep_(sep) {}
  Line& operator<<(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    if (!s_.empty()) s_ += sep_;
    s_ += buf;
    return *this;
  }
  Line& put(const Vector3d& v) { return *this << v(0) << v(1) << v(2); }
  std::string str() const { return s_ + "\n"; }

 private:
  char sep_;
  std::string s_;
};

std::string yaml_list(const Vector3d& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", v(0), v(1), v(2));
  return buf;
}

// The numeric rows of a text file: '#' comments and blank lines skipped, a
// first line that is not numbers is the header (returned); separators are
// commas or whitespace. Every row must have one of `widths` fields.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> line;  // line number of each row
};

Table read_table(const std::string& path, std::initializer_list<std::size_t> widths) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read");
  Table t;
  std::string text;
  int n = 0;
  while (std::getline(in, text)) {
    ++n;
    if (const auto h = text.find('#'); h != std::string::npos) text.erase(h);
    for (char& ch : text)
      if (ch == ',' || ch == '\t' || ch == '\r') ch = ' ';
    std::istringstream ss(text);
    std::vector<std::string> fields;
    for (std::string f; ss >> f;) fields.push_back(f);
    if (fields.empty()) continue;
    std::vector<double> row;
    bool numeric = true;
    for (const std::string& f : fields) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || *end != '\0' || errno == ERANGE) {
        numeric = false;
        break;
      }
      row.push_back(v);
    }
    if (!numeric) {
      if (t.rows.empty() && t.header.empty()) {
        t.header = fields;
        continue;
      }
      throw ConfigError(path + ":" + std::to_string(n) + ": not a number in '" + text + "'");
    }
    if (std::find(widths.begin(), widths.end(), row.size()) == widths.end()) {
      std::string w;
      for (std::size_t x : widths) w += (w.empty() ? "" : " or ") + std::to_string(x);
      throw ConfigError(path + ":" + std::to_string(n) + ": " + std::to_string(row.size()) + " columns, expected " + w);
    }
    if (!t.rows.empty() && row.size() != t.rows.front().size())
      throw ConfigError(path + ":" + std::to_string(n) + ": " + std::to_string(row.size()) +
                        " columns, the rows above have " + std::to_string(t.rows.front().size()));
    t.rows.push_back(std::move(row));
    t.line.push_back(n);
  }
  if (t.rows.empty()) throw ConfigError(path + ": no data rows");
  return t;
}

}  // namespace

DataFiles data_files(const fs::path& dir, DataFormat f) {
  if (f == DataFormat::kf_gins) return {dir / "imu.txt", dir / "gnss.txt", dir / "truth.nav", dir / "kf-gins.yaml"};
  return {dir / "imu.csv", dir / "gnss.csv", dir / "truth.csv", dir / "initial.yaml"};
}

void write_data(const fs::path& dir, DataFormat f, const engine::RecordedData& d, const engine::Scenario& s) {
  const bool csv = f == DataFormat::csv;
  const char sep = csv ? ',' : ' ';
  const DataFiles files = data_files(dir, f);
  fs::create_directories(dir);
  // IMU: the time of each row is the end of its interval (KF-GINS's convention).
  std::string imu = csv ? "time,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z\n" : "";
  for (std::size_t k = 0; k < d.imu.size(); ++k)
    imu += (Line(sep) << d.t0 + static_cast<double>(k + 1) * d.dt).put(d.imu[k].dtheta_ib_b).put(d.imu[k].dv_ib_b).str();
  write_text_atomically(files.imu, imu);
  const bool vel = !d.gnss.empty() && d.gnss.front().has_velocity;
  std::string gnss = csv ? (vel ? "time,latitude,longitude,height,v_n,v_e,v_d,sigma_n,sigma_e,sigma_d,sigma_v_n,sigma_v_e,sigma_v_d\n"
                                : "time,latitude,longitude,height,sigma_n,sigma_e,sigma_d\n")
                         : "";
  for (const engine::RecordedFix& x : d.gnss) {
    const nav::Geodetic g = nav::ecef_to_geodetic(x.r_ea_e);
    Line l(sep);
    l << x.time << g.latitude / kDeg << g.longitude / kDeg << g.height;
    if (vel) l.put(nav::C_e_n(g.latitude, g.longitude) * x.v_ea_e);
    l.put(x.position_sigma_ned);
    if (vel) l.put(x.velocity_sigma_ned);
    gnss += l.str();
  }
  write_text_atomically(files.gnss, gnss);
  if (d.truth && d.truth_time) {
    std::string truth = csv ? "time,latitude,longitude,height,v_n,v_e,v_d,roll,pitch,yaw\n" : "";
    for (std::size_t k = 0; k < d.truth->size(); ++k) {
      const Geo g = to_geo((*d.truth)[k]);
      Line l(sep);
      if (!csv) l << 0.0;  // GNSS week
      l << (*d.truth_time)[k];
      truth += l.put(g.llh).put(g.v_n).put(g.rpy_deg).str();
    }
    write_text_atomically(files.truth, truth);
  }
  // The initial INS state (and for KF-GINS the rest of its configuration).
  const Geo g0 = to_geo(d.initial);
  const engine::InitialErrorSpec& ie = s.filter.model_initial;
  std::string y = "# navmc export: the trial's initial INS state at t = " + std::to_string(d.t0) +
                  " s (KF-GINS keys and units)\n";
  if (!csv) {
    y += "imupath: \"" + files.imu.filename().string() + "\"\ngnsspath: \"" + files.gnss.filename().string() +
         "\"\noutputpath: \".\"\nimudatalen: 7\nimudatarate: " + std::to_string(std::llround(1.0 / d.dt)) +
         "\nstarttime: " + std::to_string(d.t0) + "\nendtime: -1\n";
  }
  y += "initpos: " + yaml_list(g0.llh) + "   # latitude, longitude [deg], height [m]\n";
  y += "initvel: " + yaml_list(g0.v_n) + "   # north, east, down [m/s]\n";
  y += "initatt: " + yaml_list(g0.rpy_deg) + "   # roll, pitch, yaw [deg]\n";
  if (!csv) {
    y += "initposstd: " + yaml_list(ie.position_sigma) + "\ninitvelstd: " + yaml_list(ie.velocity_sigma) +
         "\ninitattstd: " + yaml_list(ie.attitude_sigma / kDeg) + "\nantlever: " + yaml_list(s.filter.model_gnss.lever_arm_b) +
         "   # IMU to antenna, front-right-down [m]\n";
  }
  write_text_atomically(files.initial, y);
}

engine::RecordedData read_data(const std::string& imu, const std::string& gnss, const std::string& truth,
                               const std::string& initial) {
  engine::RecordedData d;
  // IMU: 7 columns (time at the end of each interval).
  const Table ti = read_table(imu, {7});
  if (ti.rows.size() < 2) throw ConfigError(imu + ": at least two IMU rows are needed");
  std::vector<double> steps;
  for (std::size_t k = 1; k < ti.rows.size(); ++k) steps.push_back(ti.rows[k][0] - ti.rows[k - 1][0]);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  d.dt = sorted[sorted.size() / 2];
  if (!(d.dt > 0.0)) throw ConfigError(imu + ": the times do not increase");
  for (std::size_t k = 0; k < steps.size(); ++k)
    if (std::abs(steps[k] - d.dt) > 1e-6 * std::max(1.0, d.dt) + 1e-9)
      throw ConfigError(imu + ":" + std::to_string(ti.line[k + 1]) + ": IMU interval " + std::to_string(steps[k]) +
                        " s differs from the others' " + std::to_string(d.dt) + " s (uniform rates only)");
  d.t0 = ti.rows.front()[0] - d.dt;
  for (const auto& r : ti.rows) {
    nav::ImuIncrement inc;
    inc.dtheta_ib_b = Vector3d(r[1], r[2], r[3]);
    inc.dv_ib_b = Vector3d(r[4], r[5], r[6]);
    d.imu.push_back(inc);
  }
  // GNSS: 7 or 13 columns.
  const Table tg = read_table(gnss, {7, 13});
  for (std::size_t k = 0; k < tg.rows.size(); ++k) {
    const auto& r = tg.rows[k];
    engine::RecordedFix f;
    f.time = r[0];
    if (k > 0 && !(f.time > tg.rows[k - 1][0]))
      throw ConfigError(gnss + ":" + std::to_string(tg.line[k]) + ": fix times must increase");
    const nav::Geodetic g{r[1] * kDeg, r[2] * kDeg, r[3]};
    f.r_ea_e = nav::geodetic_to_ecef(g);
    f.has_velocity = r.size() == 13;
    const std::size_t s0 = f.has_velocity ? 7 : 4;
    if (f.has_velocity) f.v_ea_e = nav::C_e_n(g.latitude, g.longitude).transpose() * Vector3d(r[4], r[5], r[6]);
    f.position_sigma_ned = Vector3d(r[s0], r[s0 + 1], r[s0 + 2]);
    if (f.has_velocity) f.velocity_sigma_ned = Vector3d(r[10], r[11], r[12]);
    if (!(f.position_sigma_ned.minCoeff() > 0.0) || (f.has_velocity && !(f.velocity_sigma_ned.minCoeff() > 0.0)))
      throw ConfigError(gnss + ":" + std::to_string(tg.line[k]) + ": a fix's sigma must be positive");
    d.gnss.push_back(f);
  }
  // Truth: 11 columns (KF-GINS, week first) or 10 (csv).
  if (!truth.empty()) {
    const Table tt = read_table(truth, {10, 11});
    const std::size_t o = tt.rows.front().size() == 11 ? 1 : 0;
    d.truth_time.emplace();
    d.truth.emplace();
    for (const auto& r : tt.rows) {
      d.truth_time->push_back(r[o]);
      d.truth->push_back(from_geo(Vector3d(r[o + 1], r[o + 2], r[o + 3]), Vector3d(r[o + 4], r[o + 5], r[o + 6]),
                                  Vector3d(r[o + 7], r[o + 8], r[o + 9])));
    }
  }
  if (!initial.empty()) {
    YAML::Node y;
    try {
      y = YAML::LoadFile(initial);
    } catch (const YAML::Exception& e) {
      throw ConfigError(initial + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    auto vec = [&](const char* key) {
      const YAML::Node n = y[key];
      if (!n || !n.IsSequence() || n.size() != 3) throw ConfigError(initial + ": " + key + ": expected a list of 3 numbers");
      try {
        return Vector3d(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
      } catch (const YAML::Exception& e) {
        throw ConfigError(initial + ":" + std::to_string(e.mark.line + 1) + ": " + key + ": " + e.msg);
      }
    };
    d.initial = from_geo(vec("initpos"), vec("initvel"), vec("initatt"));
  } else if (d.truth && !d.truth->empty()) {
    d.initial = d.truth->front();  // (the truth's first row, taken as the state at t0)
  } else {
    throw ConfigError("replay: give the initial state (--initial FILE) or a truth file");
  }
  return d;
}

int cmd_export(const ExportCommand& c) {
  engine::Scenario s;
  fs::path dir;
  DataFormat f{};
  try {
    const auto fmt = format_from(c.format);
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
