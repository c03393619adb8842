// Interop (issue 21): exporting trial N and replaying it gives the errors of
// trial N; the KF-GINS files have the columns and units KF-GINS documents
// (README of i2Nav-WHU/KF-GINS, section 2.2, and its file loaders); bad input
// names file:line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/node.hpp"
#include "config/recorded_data.hpp"
#include "config/scenario.hpp"
#include "engine/replay.hpp"
#include "engine/trial.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "sim/trajectory/trajectory.hpp"

using namespace navmc;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("navmc_interop_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

engine::Scenario car(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> set = {"duration=3 min", "gnss.outages=[{start: 100 s, duration: 30 s}]"};
  set.insert(set.end(), extra.begin(), extra.end());
  return app::load_scenario(std::string(NAVMC_SOURCE_DIR) + "/tests/app/data/matched_car.yaml", set);
}

std::vector<std::vector<double>> rows_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::vector<double> r;
    for (double v; ss >> v;) r.push_back(v);
    if (!r.empty()) rows.push_back(r);
  }
  return rows;
}

}  // namespace

TEST(Interop, ExportThenReplayGivesTheTrialsErrors) {
  const engine::Scenario s = car();
  const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
  const engine::TrialContext ctx(s, truth);
  analysis::TrialRecord trial(ctx.layout);
  constexpr int kTrial = 3;
  engine::run_trial(ctx, kTrial, trial);
  ASSERT_EQ(trial.diverged_epoch, -1);
  for (const app::DataFormat f : {app::DataFormat::kf_gins, app::DataFormat::csv}) {
    const fs::path dir = scratch(f == app::DataFormat::csv ? "csv" : "kfgins");
    app::write_data(dir, f, engine::trial_data(s, truth, kTrial), s);
    const app::DataFiles files = app::data_files(dir, f);
    const engine::RecordedData d =
        app::read_data(files.imu.string(), files.gnss.string(), files.truth.string(), files.initial.string());
    const engine::ReplayResult r = engine::replay(s, d);
    // Bound: the files hold 17 significant digits, so the increments, the
    // initial state and the truth round-trip exactly up to the geodetic and
    // Euler conversions (~1e-9 m, ~1e-15 rad); measured: see docs/INTEROP.md.
    const double bound[3] = {1e-7, 1e-9, 1e-10};  // m, m/s, rad (measured 4e-9, 9e-12, 1e-12)
    for (int g = 0; g < 3; ++g) {
      const int tg = ctx.layout.group_index(r.layout.groups[static_cast<std::size_t>(g)].name);
      ASSERT_GE(tg, 0);
      ASSERT_EQ(r.record.error[static_cast<std::size_t>(g)].rows(), trial.error[static_cast<std::size_t>(tg)].rows());
      const double diff =
          (r.record.error[static_cast<std::size_t>(g)] - trial.error[static_cast<std::size_t>(tg)]).cwiseAbs().maxCoeff();
      EXPECT_LT(diff, bound[g]) << r.layout.groups[static_cast<std::size_t>(g)].name;
      std::printf("  %s: largest difference to trial %d %.3g\n", r.layout.groups[static_cast<std::size_t>(g)].name.c_str(),
                  kTrial, diff);
      const double vdiff = (r.record.variance[static_cast<std::size_t>(g)] - trial.variance[static_cast<std::size_t>(tg)])
                               .cwiseAbs()
                               .maxCoeff() /
                           trial.variance[static_cast<std::size_t>(tg)].cwiseAbs().maxCoeff();
      EXPECT_LT(vdiff, 1e-9) << r.layout.groups[static_cast<std::size_t>(g)].name;
    }
    ASSERT_EQ(r.record.nis_count, trial.nis_count);
    for (int j = 0; j < trial.nis_count; ++j) {
      EXPECT_NEAR(r.record.nis_time(j), trial.nis_time(j), 1e-9);
      EXPECT_NEAR(r.record.nis(j), trial.nis(j), 1e-6 * (1.0 + trial.nis(j))) << j;
    }
    fs::remove_all(dir);
  }
}

TEST(Interop, KfGinsFilesHaveTheDocumentedColumnsAndUnits) {
  // An ideal IMU: the exported increments are the truth's, so their units and
  // frame can be checked against the truth directly.
  const engine::Scenario s = car({"imu={rate: 100 Hz, preset: ideal}"});
  const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
  const fs::path dir = scratch("columns");
  app::write_data(dir, app::DataFormat::kf_gins, engine::trial_data(s, truth, 0), s);
  // IMU: 7 columns, time = end of the interval (KF-GINS ImuFileLoader: dt = t_k - t_{k-1}),
  // incremental angles [rad] and velocities [m/s] in the body frame (front-right-down).
  const auto imu = rows_of(dir / "imu.txt");
  ASSERT_EQ(static_cast<std::int64_t>(imu.size()), truth.intervals());
  for (std::size_t k = 0; k < imu.size(); k += 997) {
    ASSERT_EQ(imu[k].size(), 7u);
    EXPECT_NEAR(imu[k][0], static_cast<double>(k + 1) * truth.dt, 1e-12);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(imu[k][1 + i], truth.dtheta_ib_b[k](i));
      EXPECT_EQ(imu[k][4 + i], truth.dv_ib_b[k](i));
    }
  }
  // At rest at the start: the z (down) accelerometer senses -g dt.
  EXPECT_NEAR(imu[0][6] / truth.dt, -9.806, 0.01);
  // GNSS: 13 columns with velocity (KF-GINS GnssFileLoader reads the sigma from column 8 then),
  // latitude/longitude in degrees, height and sigma in metres.
  const auto gnss = rows_of(dir / "gnss.txt");
  ASSERT_FALSE(gnss.empty());
  EXPECT_EQ(gnss.front().size(), 13u);
  EXPECT_NEAR(gnss.front()[1], 45.0, 0.01);
  EXPECT_NEAR(gnss.front()[2], 7.0, 0.01);
  EXPECT_NEAR(gnss.front()[7], 1.5, 1e-12);
  EXPECT_NEAR(gnss.front()[9], 3.0, 1e-12);
  // Without velocity: the 7-column form.
  const engine::Scenario sp = car({"imu={rate: 100 Hz, preset: ideal}", "gnss.velocity=false"});
  const fs::path dir7 = scratch("columns7");
  app::write_data(dir7, app::DataFormat::kf_gins, engine::trial_data(sp, truth, 0), sp);
  EXPECT_EQ(rows_of(dir7 / "gnss.txt").front().size(), 7u);
  // Truth: 11 columns, week, seconds, lat, lon [deg], h [m], v NED [m/s], roll, pitch, yaw [deg].
  const auto nav = rows_of(dir / "truth.nav");
  ASSERT_EQ(static_cast<std::int64_t>(nav.size()), truth.epochs());
  ASSERT_EQ(nav.front().size(), 11u);
  const std::size_t k = nav.size() / 2;
  const nav::Geodetic g = truth.geodetic(static_cast<std::int64_t>(k));
  EXPECT_NEAR(nav[k][2], g.latitude / nav::units::deg, 1e-12);
  EXPECT_NEAR(nav[k][3], g.longitude / nav::units::deg, 1e-12);
  EXPECT_NEAR(nav[k][4], g.height, 1e-6);
  const Eigen::Vector3d v = truth.v_eb_n(static_cast<std::int64_t>(k)), rpy = truth.euler(static_cast<std::int64_t>(k));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(nav[k][5 + i], v(i), 1e-9);
    EXPECT_NEAR(nav[k][8 + i], rpy(i) / nav::units::deg, 1e-9);
  }
  fs::remove_all(dir);
  fs::remove_all(dir7);
}

TEST(Interop, MalformedInputNamesFileAndLine) {
  const fs::path dir = scratch("bad");
  {
    std::ofstream f(dir / "imu.txt");
    f << "0.01 0 0 0 0 0 -0.098\n0.02 0 0 0 0 0 -0.098\n0.03 0 0 x 0 0 -0.098\n";
  }
  {
    std::ofstream f(dir / "gnss.txt");
    f << "1 45 7 300 1 1 2\n";
  }
  try {
    (void)app::read_data((dir / "imu.txt").string(), (dir / "gnss.txt").string(), "", "");
    ADD_FAILURE() << "no error";
  } catch (const app::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.txt:3"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(dir / "imu.txt");
    f << "0.01 0 0 0 0 0 -0.098\n0.02 0 0 0 0 0\n";
  }
  try {
    (void)app::read_data((dir / "imu.txt").string(), (dir / "gnss.txt").string(), "", "");
    ADD_FAILURE() << "no error";
  } catch (const app::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.txt:2: 6 columns"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
