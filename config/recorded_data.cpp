// Recorded data in the KF-GINS and CSV files; see recorded_data.hpp.
#include "config/recorded_data.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "analysis/io/temp_file.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"

namespace navmc::app {
namespace fs = std::filesystem;
namespace io = analysis::io;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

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

std::string yaml_list(const Vector3d& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", v(0), v(1), v(2));
  return buf;
}

std::vector<io::ImuRow> imu_rows(const engine::RecordedData& d) {
  // The time of each row is the end of its interval (KF-GINS's convention).
  std::vector<io::ImuRow> rows;
  for (std::size_t k = 0; k < d.imu.size(); ++k)
    rows.push_back({d.t0 + static_cast<double>(k + 1) * d.dt, d.imu[k].dtheta_ib_b, d.imu[k].dv_ib_b});
  return rows;
}

std::vector<io::FixRow> fix_rows(const engine::RecordedData& d) {
  std::vector<io::FixRow> rows;
  for (const engine::RecordedFix& x : d.gnss) {
    const nav::Geodetic g = nav::ecef_to_geodetic(x.r_ea_e);
    io::FixRow r;
    r.time = x.time;
    r.llh = Vector3d(g.latitude / kDeg, g.longitude / kDeg, g.height);
    r.has_velocity = x.has_velocity;
    r.v_ned = nav::C_e_n(g.latitude, g.longitude) * x.v_ea_e;
    r.position_sigma = x.position_sigma_ned;
    r.velocity_sigma = x.velocity_sigma_ned;
    rows.push_back(r);
  }
  return rows;
}

std::vector<io::TruthRow> truth_rows(const engine::RecordedData& d) {
  std::vector<io::TruthRow> rows;
  for (std::size_t k = 0; k < d.truth->size(); ++k) {
    const Geo g = to_geo((*d.truth)[k]);
    rows.push_back({(*d.truth_time)[k], g.llh, g.v_n, g.rpy_deg});
  }
  return rows;
}

// The initial INS state (and for KF-GINS the rest of its configuration).
std::string initial_yaml(DataFormat f, const DataFiles& files, const engine::RecordedData& d, const engine::Scenario& s) {
  const bool csv = f == DataFormat::csv;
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
  return y;
}

// initpos / initvel / initatt of an initial-state YAML file (KF-GINS's keys).
nav::NavState read_initial_yaml(const std::string& initial) {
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
  return from_geo(vec("initpos"), vec("initvel"), vec("initatt"));
}

// The files' rows as the engine's records (the initial state aside).
engine::RecordedData records_of(const io::ImuText& imu, const std::vector<io::FixRow>& gnss) {
  engine::RecordedData d;
  d.t0 = imu.t0;
  d.dt = imu.dt;
  for (const io::ImuRow& r : imu.rows) {
    nav::ImuIncrement inc;
    inc.dtheta_ib_b = r.dtheta;
    inc.dv_ib_b = r.dv;
    d.imu.push_back(inc);
  }
  for (const io::FixRow& r : gnss) {
    engine::RecordedFix f;
    f.time = r.time;
    const nav::Geodetic g{r.llh(0) * kDeg, r.llh(1) * kDeg, r.llh(2)};
    f.r_ea_e = nav::geodetic_to_ecef(g);
    f.has_velocity = r.has_velocity;
    if (f.has_velocity) f.v_ea_e = nav::C_e_n(g.latitude, g.longitude).transpose() * r.v_ned;
    f.position_sigma_ned = r.position_sigma;
    if (f.has_velocity) f.velocity_sigma_ned = r.velocity_sigma;
    d.gnss.push_back(f);
  }
  return d;
}

}  // namespace

DataFiles data_files(const fs::path& dir, DataFormat f) { return io::text_files(dir, f); }

void write_data(const fs::path& dir, DataFormat f, const engine::RecordedData& d, const engine::Scenario& s) {
  const DataFiles files = data_files(dir, f);
  fs::create_directories(dir);
  io::write_imu_text(files.imu, f, imu_rows(d));
  io::write_gnss_text(files.gnss, f, fix_rows(d));
  if (d.truth && d.truth_time) io::write_truth_text(files.truth, f, truth_rows(d));
  io::write_text_atomically(files.initial, initial_yaml(f, files, d, s));
}

engine::RecordedData read_data(const std::string& imu, const std::string& gnss, const std::string& truth,
                               const std::string& initial) {
  engine::RecordedData d;
  try {
    const io::ImuText ti = io::read_imu_text(imu);
    const std::vector<io::FixRow> tg = io::read_gnss_text(gnss);
    d = records_of(ti, tg);
    if (!truth.empty()) {
      d.truth_time.emplace();
      d.truth.emplace();
      for (const io::TruthRow& r : io::read_truth_text(truth)) {
        d.truth_time->push_back(r.time);
        d.truth->push_back(from_geo(r.llh, r.v_ned, r.rpy));
      }
    }
  } catch (const io::FormatError& e) {
    throw ConfigError(e.what());
  }
  if (!initial.empty()) {
    d.initial = read_initial_yaml(initial);
  } else if (d.truth && !d.truth->empty()) {
    d.initial = d.truth->front();  // (the truth's first row, taken as the state at t0)
  } else {
    throw ConfigError("replay: give the initial state (--initial FILE) or a truth file");
  }
  return d;
}

}  // namespace navmc::app
