// GNSS satellites in the Monte-Carlo engine (issue 19): the receiver's own
// least-squares fixes, handed to the loosely coupled filter with their
// covariance (H^T W H)^-1, against what that covariance claims.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/io/h5.hpp"
#include "analysis/metrics/chi_square.hpp"
#include "app/commands.hpp"
#include "app/run.hpp"
#include "config/scenario.hpp"
#include "engine/gnss_sky.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "sim/trajectory/truth.hpp"

using namespace navmc;
namespace fs = std::filesystem;

namespace {

std::string data(const std::string& f) { return std::string(NAVMC_SOURCE_DIR) + "/tests/app/data/" + f; }

// matched_car.yaml (15 matched states, 1 Hz GNSS, 10 min) with the receiver
// solving its own fixes from the nominal constellation.
const std::vector<std::string> kLeastSquares = {"gnss.solution=least_squares"};
const std::vector<std::string> kWhiteOnly = {"gnss.solution=least_squares", "gnss.signal_in_space=0 m",
                                             "gnss.ionosphere=0 m", "gnss.troposphere=0 m"};
// A receiver clock to estimate: a TCXO's noise (Groves 14.2.7 gives S_cphi ~
// 0.01 m^2/s, S_cf ~ 0.04 m^2/s^3) and an initial uncertainty.
const char* const kClock =
    "gnss.receiver_clock={offset: {value: 10000 m, sigma: 30 m}, drift: {value: 100 m/s, sigma: 1 m/s}, "
    "phase_psd: 0.01 m^2/s, frequency_psd: 0.04 m^2/s^3}";
const char* const kTight = "filter.integration=tightly_coupled";

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct SatRun {
  app::Scenario s;
  sim::Truth truth;
  app::RunResult r;
};

SatRun run(std::vector<std::string> set) {
  SatRun x;
  x.s = app::load_scenario(data("matched_car.yaml"), set);
  x.truth = sim::generate_truth(x.s.trajectory, x.s.imu.rate_hz, x.s.duration);
  app::RunOptions opt;
  opt.quiet = true;
  x.r = app::run_monte_carlo(x.s, x.truth, opt);
  return x;
}

// The gate of Engine.MatchedFilterIsConsistent: ANEES of position, velocity
// and attitude inside the 95% interval at >= 85% of epochs; the mean NIS over
// all updates and trials inside its 99.9% chi-square interval.
void expect_passes_gate(const analysis::EnsembleAccumulator& st) {
  const auto& L = st.layout();
  EXPECT_GE(st.nees_inside_share(L.nees_index("nees_position")), 0.85);
  EXPECT_GE(st.nees_inside_share(L.nees_index("nees_velocity")), 0.85);
  EXPECT_GE(st.nees_inside_share(L.nees_index("nees_attitude")), 0.85);
  const double m = st.overall_mean_nis();
  const auto all = st.nis_count().sum();
  const auto bounds = analysis::chi2_interval(static_cast<double>(all) * L.nis_dof, 0.999);
  EXPECT_GT(m, bounds.lower / static_cast<double>(all));
  EXPECT_LT(m, bounds.upper / static_cast<double>(all));
}

}  // namespace

TEST(Satellites, WhiteCodeNoiseFixesKeepTheFilterConsistent) {
  // Code noise alone (no per-satellite biases): each fix's error is white
  // with the covariance the receiver reports, to first order, so the matched
  // filter passes the gate of Engine.MatchedFilterIsConsistent: ANEES inside
  // the 95% interval at >= 85% of epochs, mean NIS inside its 99.9% interval.
  const SatRun x = run(kWhiteOnly);
  const auto& st = *x.r.stats;
  expect_passes_gate(st);
  EXPECT_GT(st.nis_count().minCoeff(), 0);  // every epoch had a fix (>= 4 satellites)
}

TEST(Satellites, TightlyCoupledMatchedFilterPassesTheGate) {
  // Tight coupling with code and range-rate noise only and a noisy receiver
  // clock, all of which the filter models (two clock states): the same gate
  // as the loose filter above, the NIS with kTightNisDof = 2 dof per epoch
  // (each epoch's chi-square(2 x satellites) NIS mapped to equal probability).
  const SatRun x = run(with(kWhiteOnly, {kClock, kTight}));
  const auto& st = *x.r.stats;
  const auto& L = st.layout();
  EXPECT_EQ(L.nis_dof, 2);
  expect_passes_gate(st);
  EXPECT_EQ(x.r.summary.rejected_updates, 0);
}

TEST(Satellites, TightCouplingWithThreeSatellitesBeatsLooseCoupling) {
  // A street 20 m wide between 20 m walls along the car's heading leaves 3
  // satellites for the whole minute (checked on the sky): the receiver has no
  // fix, so the loose filter coasts on the INS, while the tight filter still
  // updates with 3 pseudoranges and range rates and its clock states.
  // Measured: time-RMS horizontal error 25.9 m loose, 6.26 m tight (x4.1);
  // asserted: tight below half of loose.
  const std::vector<std::string> canyon = {"duration=60 s", "trials=50", "gnss.solution=least_squares",
                                           "gnss.urban_canyon={street_width: 20 m, building_height: 20 m}", kClock};
  const SatRun loose = run(canyon);
  const SatRun tight = run(with(canyon, {kTight}));
  const engine::GnssSky sky = engine::make_gnss_sky(loose.s, loose.truth);
  for (int j = 0; j < sky.epochs(); ++j) ASSERT_EQ(sky.visible_count(j), 3) << "epoch " << j;
  EXPECT_EQ(loose.r.stats->nis_count().sum(), 0);  // no fix: free inertial
  EXPECT_GT(tight.r.stats->nis_count().sum(), 0);
  EXPECT_LT(tight.r.summary.time_rms_horizontal, 0.5 * loose.r.summary.time_rms_horizontal);
}

TEST(Satellites, ConstantPerSatelliteErrorsMakeTheLooseFilterOverconfident) {
  // With the signal-in-space and atmospheric errors on (constant over a
  // satellite's pass), consecutive fixes share their error; a filter that
  // takes each fix as independent averages them as if they were not, so
  // its position sigma is too small: the position ANEES lies above its 95%
  // interval at most epochs. The same run without those terms is consistent
  // (the test above): they alone make the difference.
  const SatRun x = run(kLeastSquares);
  const auto& st = *x.r.stats;
  const int b = st.layout().nees_index("nees_position");
  const auto anees = st.anees(b);
  const auto iv = st.nees_bounds(b);
  int above = 0;
  for (Eigen::Index k = 0; k < anees.size(); ++k) above += anees(k) > iv.upper ? 1 : 0;
  EXPECT_GT(above, anees.size() / 2);
}

TEST(Satellites, SkyOfTheNominalConstellation) {
  // The sky on the truth: one entry per GNSS epoch (1 Hz over 10 min), every
  // listed satellite above the 10 deg mask, between 6 and 12 in view at a
  // mid-latitude (Groves' 30-satellite constellation), DOPs finite and
  // ordered as their definitions require: GDOP^2 = PDOP^2 + TDOP^2,
  // PDOP^2 = HDOP^2 + VDOP^2.
  app::Scenario s = app::load_scenario(data("matched_car.yaml"), kLeastSquares);
  const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
  const engine::GnssSky sky = engine::make_gnss_sky(s, truth);
  ASSERT_EQ(sky.epochs(), 600);
  EXPECT_DOUBLE_EQ(sky.time.front(), 1.0);
  EXPECT_EQ(sky.ids.size(), 30u);
  for (int j = 0; j < sky.epochs(); ++j) {
    EXPECT_GE(sky.visible_count(j), 6);
    EXPECT_LE(sky.visible_count(j), 12);
    const nav::Dop& d = sky.dop[static_cast<std::size_t>(j)];
    EXPECT_NEAR(d.gdop * d.gdop, d.pdop * d.pdop + d.tdop * d.tdop, 1e-9 * d.gdop * d.gdop);
    EXPECT_NEAR(d.pdop * d.pdop, d.hdop * d.hdop + d.vdop * d.vdop, 1e-9 * d.pdop * d.pdop);
  }
  for (double e : sky.elevation) EXPECT_GE(e, 10 * nav::units::deg);
  EXPECT_GE(sky.min_satellites(s.gnss), 6);
}

TEST(Satellites, CanyonAcrossTheStreetLeavesNoFix) {
  // A street 10 m wide between 200 m walls blocks every satellite below
  // atan(200 / 5) = 88.6 deg across it and below atan(200 / (5 / |sin a|))
  // at azimuth a off the street: along a straight street only satellites
  // within about 1.4 deg of its axis plane remain, rarely 4. Epochs with
  // fewer than 4 satellites (or a PDOP above the mask) have no fix: no
  // NIS in that slot, and the run does not diverge.
  const SatRun x = run({"gnss.solution=least_squares", "gnss.urban_canyon={street_width: 10 m, building_height: 200 m}",
                     "trials=8"});
  const engine::GnssSky sky = engine::make_gnss_sky(x.s, x.truth);
  EXPECT_LT(sky.min_satellites(x.s.gnss), 4);
  const auto& st = *x.r.stats;
  EXPECT_EQ(st.trials(), 8);
  const Eigen::VectorXi n = st.nis_count();
  for (int j = 0; j < std::min<int>(static_cast<int>(n.size()), sky.epochs()); ++j)
    if (sky.visible_count(j) < 4) {
      EXPECT_EQ(n(j), 0) << "epoch " << j;
    }
}

TEST(Satellites, ResultFileCarriesTheSkyAndThreadsDoNotChangeABit) {
  // The /gnss group of the result file equals the sky computed here, and the
  // file's statistics are bitwise the same on 1 and 2 threads.
  const fs::path dir = fs::temp_directory_path() / fs::path(std::to_string(::getpid())).concat("_navmc_sat");
  fs::create_directories(dir);
  for (const bool tight : {false, true}) {
  std::vector<std::vector<double>> stats;
  for (int threads : {1, 2}) {
    app::RunCommand c;
    c.scenario = data("matched_car.yaml");
    std::string name = std::to_string(threads);
    name += "threads.h5";
    c.output = (dir / name).string();
    c.threads = threads;
    c.trials = 6;
    c.quiet = true;
    c.force = true;
    c.set = {"duration=2 min", "gnss.solution=least_squares"};
    if (tight) c.set.push_back(kTight);
    ASSERT_EQ(app::cmd_run(c), 0);
    auto f = analysis::h5::File::open_read(c.output);
    stats.push_back(f.root().read("errors/position_ned/rms").data);
    const auto sats = f.root().read("gnss/satellites");
    const auto dop = f.root().read("gnss/dop");
    ASSERT_EQ(sats.shape[0], 120u);
    ASSERT_EQ(dop.shape[1], 5u);
    app::Scenario s = app::load_scenario(c.scenario, c.set);
    const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
    const engine::GnssSky sky = engine::make_gnss_sky(s, truth);
    for (int j = 0; j < sky.epochs(); ++j) {
      EXPECT_EQ(sats.data[static_cast<std::size_t>(j)], sky.visible_count(j));
      EXPECT_EQ(dop.data[static_cast<std::size_t>(5 * j + 1)], sky.dop[static_cast<std::size_t>(j)].pdop);
    }
  }
  ASSERT_EQ(stats[0].size(), stats[1].size());
  for (std::size_t i = 0; i < stats[0].size(); ++i) EXPECT_EQ(stats[0][i], stats[1][i]);
  }
  fs::remove_all(dir);
}
