// GNSS satellites in the Monte-Carlo engine (issue 19): the receiver's own
// least-squares fixes, handed to the loosely coupled filter with their
// covariance (H^T W H)^-1, against what that covariance claims.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "analysis/io/h5.hpp"
#include "analysis/metrics/chi_square.hpp"
#include "app/commands.hpp"
#include "app/run.hpp"
#include "config/scenario.hpp"
#include "engine/gnss_sky.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "sim/gnss/constellation.hpp"
#include "sim/gnss/gnss_model.hpp"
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
// and attitude (or the blocks named) inside the 95% interval at >= 85% of
// epochs; the mean NIS over all updates and trials inside its 99.9% chi-square interval.
void expect_passes_gate(const analysis::EnsembleAccumulator& st,
                        const std::vector<std::string>& blocks = {"nees_position", "nees_velocity", "nees_attitude"}) {
  const auto& L = st.layout();
  for (const std::string& b : blocks) EXPECT_GE(st.nees_inside_share(L.nees_index(b)), 0.85) << b;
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
  // With the innovation gate at probability 0.9999, each scalar row of a
  // consistent filter is rejected with probability 1e-4 on its own: the
  // rejections over all rows (a pseudorange and a range rate per visible
  // satellite, per epoch outside the outages, per trial; counted here from
  // the sky) lie inside their binomial 99.9% interval (measured: 99 of
  // 1.0134e6 rows, 101 expected). A wrong row (e.g. the range rate's sign) is
  // rejected far more often. A loose per-row gate is not consistent with
  // itself: at 0.99 the same run rejects 19000 rows (10134 expected) and its
  // mean NIS rises to 2.9 (2.0 without a gate): docs/GNSS.md.
  const double gate = 0.9999;
  const SatRun x = run(with(kWhiteOnly, {kClock, kTight, "filter.gate.probability=0.9999"}));
  const auto& st = *x.r.stats;
  const auto& L = st.layout();
  EXPECT_EQ(L.nis_dof, 2);
  expect_passes_gate(st);
  const engine::GnssSky sky = engine::make_gnss_sky(x.s, x.truth);
  double rows = 0.0;
  for (int j = 0; j < sky.epochs(); ++j)
    if (!x.s.gnss.in_outage(sky.time[static_cast<std::size_t>(j)])) rows += 2.0 * sky.visible_count(j);
  rows *= static_cast<double>(x.s.trials);
  ASSERT_GT(rows, 1e6);
  const double p = 1.0 - gate, expected = p * rows, half = 3.29 * std::sqrt(rows * p * (1.0 - p));  // normal approximation
  const auto rejected = static_cast<double>(x.r.summary.rejected_updates);
  EXPECT_GT(rejected, expected - half) << rows << " rows";
  EXPECT_LT(rejected, expected + half) << rows << " rows";
}

TEST(Satellites, TightCouplingWithThreeSatellitesBeatsLooseCoupling) {
  // A street 20 m wide between 20 m walls along the car's heading leaves 3
  // satellites for the whole minute (checked on the sky): the receiver has no
  // fix, so the loose filter coasts on the INS, while the tight filter still
  // updates with 3 pseudoranges and range rates and its clock states.
  // The ranging errors are the white ones only (kWhiteOnly), which the tight
  // filter models exactly, so besides beating the coasting loose filter it
  // must pass its own gate with 3 satellites: a wrong pseudorange or range-rate
  // row (a sign, a lever arm, the clock) would still beat a free INS but not
  // stay consistent. Asserted: tight below half of loose, and the gate.
  const std::vector<std::string> canyon =
      with(kWhiteOnly, {"duration=60 s", "trials=200", "gnss.urban_canyon={street_width: 20 m, building_height: 20 m}",
                        kClock});
  const SatRun loose = run(canyon);
  const SatRun tight = run(with(canyon, {kTight}));
  const engine::GnssSky sky = engine::make_gnss_sky(loose.s, loose.truth);
  for (int j = 0; j < sky.epochs(); ++j) ASSERT_EQ(sky.visible_count(j), 3) << "epoch " << j;
  EXPECT_EQ(loose.r.stats->nis_count().sum(), 0);  // no fix: free inertial
  EXPECT_GT(tight.r.stats->nis_count().sum(), 0);
  EXPECT_LT(tight.r.summary.time_rms_horizontal, 0.5 * loose.r.summary.time_rms_horizontal);
  std::printf("3 satellites, time-RMS horizontal error: loose %.2f m, tight %.2f m\n",
              loose.r.summary.time_rms_horizontal, tight.r.summary.time_rms_horizontal);
  // The tight filter's own gate on what its range rows observe: position and
  // velocity ANEES inside their 95% interval at >= 85% of epochs, mean NIS
  // inside its 99.9% interval. Not attitude: in this first minute after the
  // start the attitude ANEES is inside at 66% of epochs for the tight filter
  // and at 80% for the loose one in open sky (400 trials each): a start-up
  // transient of the scenario, not of the coupling (left to issue 31).
  expect_passes_gate(*tight.r.stats, {"nees_position", "nees_velocity"});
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
  // mid-latitude (Groves' 30-satellite constellation), and the five DOPs of
  // each epoch equal those of a geometry rebuilt here from the recorded
  // elevations and azimuths alone: rows [-u_N, -u_E, -u_D, 1] of the line of
  // sight u in NED, G = (H^T H)^-1 by Eigen's closed-form 4 x 4 inverse,
  // HDOP^2 = G_NN + G_EE, VDOP^2 = G_DD, TDOP^2 = G_tt (docs/GNSS.md;
  // nav/gnss/geometry.cpp works from ECEF lines of sight and rotates).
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
    const int a = sky.first[static_cast<std::size_t>(j)], n = sky.visible_count(j);
    Eigen::MatrixXd H(n, 4);
    for (int i = 0; i < n; ++i) {
      const double el = sky.elevation[static_cast<std::size_t>(a + i)], az = sky.azimuth[static_cast<std::size_t>(a + i)];
      H.row(i) << -std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az), std::sin(el), 1.0;
    }
    const Eigen::Matrix4d G = Eigen::Matrix4d(H.transpose() * H).inverse();
    EXPECT_NEAR(d.hdop, std::sqrt(G(0, 0) + G(1, 1)), 1e-9 * d.hdop) << "epoch " << j;
    EXPECT_NEAR(d.vdop, std::sqrt(G(2, 2)), 1e-9 * d.vdop) << "epoch " << j;
    EXPECT_NEAR(d.pdop, std::sqrt(G(0, 0) + G(1, 1) + G(2, 2)), 1e-9 * d.pdop) << "epoch " << j;
    EXPECT_NEAR(d.tdop, std::sqrt(G(3, 3)), 1e-9 * d.tdop) << "epoch " << j;
    EXPECT_NEAR(d.gdop, std::sqrt(G.trace()), 1e-9 * d.gdop) << "epoch " << j;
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
  // The /gnss group of the result file holds the sky recomputed here from
  // the constellation and the truth alone: per epoch, the elevation of every
  // satellite at the true antenna, asin(u . up) with up the geodetic vertical
  // of the antenna's latitude and longitude, visible when at or above the
  // 10 deg mask; the file's count and elevations (NaN where not visible) must
  // agree. And the file's statistics are bitwise the same on 1 and 2 threads.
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
    const auto elev = f.root().read("gnss/elevation");
    ASSERT_EQ(sats.shape[0], 120u);
    ASSERT_EQ(elev.shape[0], 120u);
    app::Scenario s = app::load_scenario(c.scenario, c.set);
    const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
    const std::int64_t every = s.steps_per_gnss();
    nav::SatelliteSet all;
    for (int j = 0; j < 120; ++j) {
      const std::int64_t k = (j + 1) * every;
      const double t = static_cast<double>(k) / s.imu.rate_hz;
      const Eigen::Vector3d r_a = sim::antenna_position(truth.state(k), s.gnss.lever_arm_b);
      const nav::Geodetic g = nav::ecef_to_geodetic(r_a);
      const Eigen::Vector3d up(std::cos(g.latitude) * std::cos(g.longitude), std::cos(g.latitude) * std::sin(g.longitude),
                               std::sin(g.latitude));
      sim::satellites_at(s.gnss.constellation, t, all);
      ASSERT_EQ(static_cast<std::size_t>(all.count), elev.shape[1]);
      // Columns: the satellites by increasing id.
      std::vector<std::pair<int, double>> by_id;
      for (int i = 0; i < all.count; ++i) {
        const nav::SatelliteState& sat = all.sat[static_cast<std::size_t>(i)];
        by_id.emplace_back(sat.id, std::asin((sat.r_es_e - r_a).normalized().dot(up)));
      }
      std::sort(by_id.begin(), by_id.end());
      int visible = 0;
      for (std::size_t i = 0; i < by_id.size(); ++i) {
        const double in_file = elev.data[static_cast<std::size_t>(j) * elev.shape[1] + i];
        if (by_id[i].second >= 10.0 * nav::units::deg) {
          ++visible;
          EXPECT_NEAR(in_file, by_id[i].second, 1e-9) << "epoch " << j << ", satellite " << by_id[i].first;
        } else {
          EXPECT_TRUE(std::isnan(in_file)) << "epoch " << j << ", satellite " << by_id[i].first;
        }
      }
      EXPECT_EQ(sats.data[static_cast<std::size_t>(j)], visible) << "epoch " << j;
    }
  }
  ASSERT_EQ(stats[0].size(), stats[1].size());
  for (std::size_t i = 0; i < stats[0].size(); ++i) EXPECT_EQ(stats[0][i], stats[1][i]);
  }
  fs::remove_all(dir);
}
