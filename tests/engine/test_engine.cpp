// The Monte-Carlo engine against theory: Schuler responses of free inertial,
// thread-count and instruction-set independence of the result file, per-trial data read back and
// recomputed independently, and a matched filter's consistency.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/io/h5.hpp"
#include "app/commands.hpp"
#include "app/run.hpp"
#include "config/scenario.hpp"
#include "engine/trial.hpp"
#include "nav/ins/error_state.hpp"
#include "nav/core/cpu.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "sim/trajectory/truth.hpp"

using namespace navmc;
namespace fs = std::filesystem;

namespace {

std::string data(const std::string& f) { return std::string(NAVMC_SOURCE_DIR) + "/tests/app/data/" + f; }

struct EngineRun {
  app::Scenario s;
  app::RunResult r;
};

EngineRun run(const std::string& file, const std::vector<std::string>& set = {}, int threads = 0) {
  EngineRun out;
  out.s = app::load_scenario(data(file), set);
  const sim::Truth truth = sim::generate_truth(out.s.trajectory, out.s.imu.rate_hz, out.s.duration);
  app::RunOptions opt;
  opt.quiet = true;
  opt.threads = threads;
  out.r = app::run_monte_carlo(out.s, truth, opt);
  return out;
}

// Schuler frequency at 45 deg: w_s = sqrt(g / R) with the local gravity and
// the geometric-mean radius of curvature (docs/CHECK_VALUES.md: 84.4 min period).
double schuler_omega() {
  const double L = 45 * nav::units::deg;
  const double g = nav::gravity_ecef(nav::geodetic_to_ecef({L, 0, 0})).norm();
  const double R = std::sqrt(nav::meridian_radius(L) * nav::transverse_radius(L));
  return std::sqrt(g / R);
}

}  // namespace

TEST(Engine, SchulerResponseToAccelerometerBias) {
  // b / w_s^2 (1 - cos w_s t) north, within 2% of its peak over 45 minutes.
  const EngineRun x = run("schuler_accel.yaml");
  const int g = x.r.stats->layout().group_index("position_ned");
  const auto mean = x.r.stats->mean(g);
  const double b = 100e-6 * nav::units::g0, ws = schuler_omega();
  const double peak = 2.0 * b / (ws * ws);
  const auto& t = x.r.stats->layout().time;
  double worst = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double expected = b / (ws * ws) * (1.0 - std::cos(ws * t[k]));
    ASSERT_TRUE(std::isfinite(mean(static_cast<Eigen::Index>(k), 0))) << k;
    worst = std::max(worst, std::abs(mean(static_cast<Eigen::Index>(k), 0) - expected));
  }
  EXPECT_LT(worst, 0.02 * peak) << "peak " << peak << " m";
  // 10 min: 168.5 m (docs/CHECK_VALUES.md)
  EXPECT_NEAR(mean(60, 0), 168.5, 0.02 * 168.5);
}

TEST(Engine, SchulerResponseToGyroBias) {
  // A gyro bias eps about east tilts the platform: the north error is
  // -R eps (t - sin(w_s t) / w_s) (the tilt makes the INS see -g eps t north).
  const EngineRun x = run("schuler_gyro.yaml");
  const int g = x.r.stats->layout().group_index("position_ned");
  const auto mean = x.r.stats->mean(g);
  const double eps = 0.01 * nav::units::deg_per_hour, ws = schuler_omega();
  const double L = 45 * nav::units::deg;
  const double R = std::sqrt(nav::meridian_radius(L) * nav::transverse_radius(L));
  const auto& t = x.r.stats->layout().time;
  const double T = t.back();
  const double peak = R * eps * (T - std::sin(ws * T) / ws);
  double worst = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double expected = -R * eps * (t[k] - std::sin(ws * t[k]) / ws);
    ASSERT_TRUE(std::isfinite(mean(static_cast<Eigen::Index>(k), 0))) << k;
    worst = std::max(worst, std::abs(mean(static_cast<Eigen::Index>(k), 0) - expected));
  }
  EXPECT_LT(worst, 0.02 * peak) << "peak " << peak << " m";
  EXPECT_NEAR(std::abs(mean(60, 0)), 16.65, 0.02 * 16.65);  // docs/CHECK_VALUES.md, 10 min
}

TEST(Engine, MatchedFilterIsConsistent) {
  // Every IMU error is modelled by the 15-state filter: ANEES of position and
  // attitude inside the 95% interval at >= 85% of epochs, mean NIS inside its
  // interval (issue 5).
  const EngineRun x = run("matched_car.yaml");
  const auto& st = *x.r.stats;
  const auto& L = st.layout();
  EXPECT_EQ(st.trials(), 100);
  EXPECT_GE(st.nees_inside_share(L.nees_index("nees_position")), 0.85);
  EXPECT_GE(st.nees_inside_share(L.nees_index("nees_attitude")), 0.85);
  EXPECT_GE(st.nees_inside_share(L.nees_index("nees_velocity")), 0.85);
  // Overall mean NIS over all updates and trials, against its 99.9% interval
  // (a 95% interval would fail a consistent filter 5% of the time).
  const double m = st.overall_mean_nis();
  const auto all = st.nis_count().sum();
  const auto bounds = analysis::chi2_interval(static_cast<double>(all) * L.nis_dof, 0.999);
  EXPECT_GT(m, bounds.lower / static_cast<double>(all));
  EXPECT_LT(m, bounds.upper / static_cast<double>(all));
}

TEST(Engine, FullStateNeesLeavesOutTheDegenerateStates) {
  // The matched car with scale-factor and cross-coupling states that neither
  // the truth nor the filter's model has (issue 31): their error stays 0
  // against the floored prior. Left out, the full NEES of the other 15 states
  // is a chi-square(15) and its ANEES lies inside its interval like the
  // blocks'; counted, it would sit near 15 / 33 of its expected value.
  const EngineRun x = run("matched_car.yaml", {"filter.states=cross_couplings"});
  const nav::StateLayout L = nav::state_layout(x.s.filter.options);
  ASSERT_EQ(L.size, 33);
  std::vector<int> expected;
  for (int i = 15; i < 33; ++i) expected.push_back(i);  // every scale-factor and cross-coupling state
  EXPECT_EQ(engine::degenerate_states(x.s), expected);
  const auto& st = *x.r.stats;
  const auto& lay = st.layout();
  const int full = lay.nees_index("nees");
  EXPECT_EQ(lay.nees[static_cast<std::size_t>(full)].dof, 15);
  EXPECT_EQ(lay.nees[static_cast<std::size_t>(full)].left_out, 18);
  EXPECT_GE(st.nees_inside_share(full), 0.85);
  // and a state with a term in the truth stays in: the accelerometer scale factor
  const EngineRun y =
      run("matched_car.yaml", {"filter.states=cross_couplings", "duration=4 min", "imu.accel.scale_factor={sigma: 300 ppm}"});
  EXPECT_EQ(engine::degenerate_states(y.s).size(), 15u);
}

namespace {
// Every dataset under a group, recursively, with its path.
void collect(const analysis::h5::Group& g, const std::string& prefix,
             std::vector<std::pair<std::string, analysis::h5::Array>>& out) {
  for (const auto& name : g.children()) {
    const std::string path = prefix + "/" + name;
    if (g.is_group(name)) {
      collect(g.open_group(name), path, out);
    } else {
      out.emplace_back(path, g.read(name));
    }
  }
}
}  // namespace

using H5Contents = std::vector<std::pair<std::string, analysis::h5::Array>>;

// Runs tests/app/data/matched_car.yaml (13 trials, per-trial output on) and
// returns every dataset of the result file.
H5Contents run_matched_car(const fs::path& file, int threads, const std::vector<std::string>& extra_set = {}) {
  app::RunCommand c;
  c.scenario = data("matched_car.yaml");
  c.output = file.string();
  c.threads = threads;
  c.trials = 13;  // not a multiple of the block size
  c.quiet = true;
  c.force = true;
  c.set = {"duration=3 min", "output.per_trial=true"};
  c.set.insert(c.set.end(), extra_set.begin(), extra_set.end());
  EXPECT_EQ(app::cmd_run(c), 0);
  auto f = analysis::h5::File::open_read(c.output);
  H5Contents out;
  collect(f.root(), "", out);
  return out;
}

void expect_same_bits(const H5Contents& x, const H5Contents& y) {
  ASSERT_EQ(x.size(), y.size());
  ASSERT_GT(x.size(), 20u);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].first, y[i].first);
    EXPECT_EQ(x[i].second.shape, y[i].second.shape) << x[i].first;
    // bitwise: NaN == NaN by bits. An empty dataset has data() == nullptr, and
    // memcmp(nullptr, nullptr, 0) is undefined behaviour (UBSan: nonnull
    // argument), so empty ones are compared by size alone (the shapes above).
    const auto& a = x[i].second.data;
    const auto& b = y[i].second.data;
    ASSERT_EQ(a.size(), b.size()) << x[i].first;
    if (!a.empty()) {
      EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double))) << x[i].first;
    }
  }
}

// Schmidt consider states in a run: the considered cross-couplings are
// recorded (and the scale factors, neither estimated nor considered, are
// not); their estimate stays zero and their covariance is never updated nor
// driven, so every epoch has the same error (minus the truth, constant) and
// the same sigma (the prior's, 300 ppm) as the first, to the bit; the full
// NEES has 15 + 12 dof.
TEST(Engine, ConsideredTermsKeepTheirPriorAndAreRecorded) {
  const fs::path file = fs::temp_directory_path() / ("navmc_consider_" + std::to_string(getpid()) + ".h5");
  const std::string cc = "[[0, 300 ppm, 300 ppm], [300 ppm, 0, 300 ppm], [300 ppm, 300 ppm, 0]]";
  const H5Contents h = run_matched_car(
      file, 2, {"imu.accel.cross_coupling.sigma=" + cc, "imu.gyro.cross_coupling.sigma=" + cc, "filter.consider=[cross_couplings]"});
  auto find = [&](const std::string& path) -> const analysis::h5::Array* {
    for (const auto& [p, a] : h)
      if (p == path) return &a;
    return nullptr;
  };
  EXPECT_EQ(find("/errors/accel_scale_factor/rms"), nullptr);
  for (const std::string q : {"accel_cross_coupling", "gyro_cross_coupling"}) {
    const analysis::h5::Array* sigma = find("/errors/" + q + "/sigma");
    const analysis::h5::Array* rms = find("/errors/" + q + "/rms");
    ASSERT_NE(sigma, nullptr) << q;
    ASSERT_NE(rms, nullptr) << q;
    ASSERT_EQ(sigma->shape.at(1), 6u);
    for (std::size_t k = 0; k < sigma->shape.at(0); ++k)
      for (std::size_t j = 0; j < 6; ++j) {
        EXPECT_NEAR((*sigma)(k, j), 300e-6, 1e-18) << q << " epoch " << k;
        EXPECT_EQ((*rms)(k, j), (*rms)(0, j)) << q << " epoch " << k;
      }
  }
  auto f = analysis::h5::File::open_read(file.string());
  EXPECT_EQ(f.root().open_group("consistency").open_dataset("nees").attr_double("dof"), 27.0);
  fs::remove(file);
}

TEST(Engine, ThreadCountDoesNotChangeABit) {
  const fs::path dir = fs::temp_directory_path() / ("navmc_threads_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Not `"t" + std::to_string(threads)`: GCC 12's -Wrestrict gives a false
  // positive for operator+(const char*, std::string&&) with a one-character
  // literal (a memcpy "overlap" of 2^63 bytes inside std::string::insert;
  // GCC PR 105329/105651, fixed in later GCC). Appending says the same.
  const H5Contents one = run_matched_car((dir / "t").string() + "1.h5", 1);
  const H5Contents two = run_matched_car((dir / "t").string() + "2.h5", 2);
  expect_same_bits(one, two);
  fs::remove_all(dir);
}

// The AVX2 builds of the kernels (nav/core/cpu.hpp) against the baseline
// (SSE2) build, for each state size and both loop architectures: the same bits.
TEST(Engine, SimdPathDoesNotChangeABit) {
  if (nav::cpu::simd() != nav::cpu::Simd::avx2) GTEST_SKIP() << "this CPU (or NAVMC_SIMD) runs the baseline kernels only";
  const fs::path dir = fs::temp_directory_path() / ("navmc_simd_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::string states : {"biases", "scale_factors", "cross_couplings", "biases+gauss_markov+consider"}) {
    for (const std::string loop : {"closed_loop", "open_loop"}) {
      std::vector<std::string> set = {"filter.states=" + states.substr(0, states.find('+')), "filter.architecture=" + loop};
      if (states.find('+') != std::string::npos) {  // the shipped default's 48 states
        set.push_back("filter.bias_model=gauss_markov");
        set.push_back("filter.consider=[scale_factors, cross_couplings, g_sensitivity]");
      }
      const H5Contents wide = run_matched_car(dir / "avx2.h5", 2, set);
      nav::cpu::limit_simd(nav::cpu::Simd::baseline);
      const H5Contents base = run_matched_car(dir / "baseline.h5", 2, set);
      nav::cpu::limit_simd(nav::cpu::Simd::avx2);
      ASSERT_EQ(nav::cpu::simd(), nav::cpu::Simd::avx2);
      SCOPED_TRACE(states + " " + loop);
      expect_same_bits(wide, base);
    }
  }
  fs::remove_all(dir);
}

TEST(Engine, PerTrialDataReproduceTheStatistics) {
  // /errors/<q>/{mean,rms} recomputed here from /trials/<q> (N x K x 3).
  const fs::path out = fs::temp_directory_path() / ("navmc_pertrial_" + std::to_string(::getpid()) + ".h5");
  app::RunCommand c;
  c.scenario = data("matched_car.yaml");
  c.output = out.string();
  c.trials = 7;
  c.quiet = true;
  c.force = true;
  c.set = {"duration=2 min", "output.per_trial=true"};
  ASSERT_EQ(app::cmd_run(c), 0);
  auto f = analysis::h5::File::open_read(out);
  for (const std::string q : {"position_ned", "velocity_ned", "attitude_ned", "accel_bias", "gyro_bias"}) {
    const auto tr = f.root().read("trials/" + q);
    const auto mean = f.root().read("errors/" + q + "/mean");
    const auto rms = f.root().read("errors/" + q + "/rms");
    ASSERT_EQ(tr.shape.size(), 3u);
    const std::size_t N = tr.shape[0], K = tr.shape[1], m = tr.shape[2];
    EXPECT_EQ(N, 7u);
    ASSERT_EQ(mean.shape[0], K);
    EXPECT_EQ(f.root().open_group("errors/" + q).attr_string("units").empty(), false);
    for (std::size_t k = 0; k < K; k += 7)
      for (std::size_t j = 0; j < m; ++j) {
        double s = 0, s2 = 0;
        for (std::size_t n = 0; n < N; ++n) {
          s += tr(n, k, j);
          s2 += tr(n, k, j) * tr(n, k, j);
        }
        const double scale = std::sqrt(s2 / N) + 1e-300;
        EXPECT_NEAR(mean(k, j), s / N, 1e-12 * scale) << q;
        EXPECT_NEAR(rms(k, j), std::sqrt(s2 / N), 1e-12 * scale) << q;
      }
  }
  fs::remove(out);
}

namespace {
double time_rms_horizontal(const app::RunResult& r) {
  const auto& st = *r.stats;
  const auto rms = st.rms(st.layout().group_index("position_ned"));
  double s = 0;
  for (Eigen::Index k = 0; k < rms.rows(); ++k) s += rms(k, 0) * rms(k, 0) + rms(k, 1) * rms(k, 1);
  return std::sqrt(s / static_cast<double>(rms.rows()));
}
}  // namespace

TEST(Engine, OpenAndClosedLoopAgreeForANavigationGradeImu) {
  // Over 10 minutes a navigation-grade INS stays close enough to the truth for
  // the open-loop linearization to hold: both architectures within 5% (issue 5).
  const std::vector<std::string> base = {"imu.preset=navigation", "trials=30", "duration=10 min"};
  auto closed = base, open = base;
  closed.push_back("filter.architecture=closed_loop");
  open.push_back("filter.architecture=open_loop");
  const double c = time_rms_horizontal(run("matched_car.yaml", closed).r);
  const double o = time_rms_horizontal(run("matched_car.yaml", open).r);
  EXPECT_NEAR(o / c, 1.0, 0.05) << "closed " << c << " m, open " << o << " m";
}

TEST(Engine, OpenLoopDegradesWithAConsumerImuOverAnHour) {
  // Open loop, the uncorrected consumer-grade INS drifts kilometres in an hour
  // and its linearized error model fails; closed loop stays at the GNSS level.
  // Measured (20 trials): time-RMS horizontal 0.40 m closed, 1.8e4 m open.
  const std::vector<std::string> base = {"trials=6"};
  auto closed = base, open = base;
  closed.push_back("filter.architecture=closed_loop");
  open.push_back("filter.architecture=open_loop");
  const double c = time_rms_horizontal(run("consumer_hour.yaml", closed).r);
  const double o = time_rms_horizontal(run("consumer_hour.yaml", open).r);
  EXPECT_LT(c, 2.0);
  EXPECT_GT(o, 10.0 * c) << "closed " << c << " m, open " << o << " m";
}
