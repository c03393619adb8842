// The covariance analysis (engine/covariance.hpp) against independent
// expectations: a matched filter's true covariance is its own; the sources
// add up to the total; free-inertial closed forms; and Monte Carlo (the
// trials of the same scenario, run here one by one) inside chi-square
// intervals of the true sigma and of the expected NEES.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/metrics/chi_square.hpp"
#include "config/scenario.hpp"
#include "engine/covariance.hpp"
#include "engine/trial.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "sim/trajectory/trajectory.hpp"

using namespace navmc;
using engine::CovarianceQuantity;
using engine::CovarianceResult;
using engine::ErrorGroup;

namespace {

std::string data(const std::string& f) { return std::string(NAVMC_SOURCE_DIR) + "/tests/engine/data/" + f; }

struct Analysed {
  engine::Scenario s;
  sim::Truth truth;
  CovarianceResult r;
};

Analysed analyse(const std::string& file, const std::vector<std::string>& set = {}) {
  Analysed a;
  a.s = app::load_scenario(data(file), set);
  a.truth = sim::generate_truth(a.s.trajectory, a.s.imu.rate_hz, a.s.duration);
  a.r = engine::covariance_analysis(a.s, a.truth);
  return a;
}

int source_index(const CovarianceResult& r, const std::string& name) {
  for (std::size_t i = 0; i < r.sources.size(); ++i)
    if (r.sources[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no source " << name;
  return 0;
}

// Monte Carlo of the same scenario, computed here from the trials' records:
// per group, K x m mean square of the error; per NEES block, mean and
// sample variance over the trials.
struct MonteCarlo {
  int trials = 0;
  std::vector<Eigen::MatrixXd> ms;  // per recorded group, in layout order
  std::vector<std::string> names;
  Eigen::MatrixXd nees_mean, nees_var;  // K x 3 (position, velocity, attitude)
};

MonteCarlo monte_carlo(const engine::Scenario& s, const sim::Truth& truth, int trials) {
  const engine::TrialContext ctx(s, truth);
  MonteCarlo mc;
  mc.trials = trials;
  for (const auto& g : ctx.layout.groups) {
    mc.names.push_back(g.name);
    mc.ms.push_back(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(ctx.layout.time.size()), g.dim));
  }
  const auto K = static_cast<Eigen::Index>(ctx.layout.time.size());
  mc.nees_mean = mc.nees_var = Eigen::MatrixXd::Zero(K, 3);
  Eigen::MatrixXd nees_sq = Eigen::MatrixXd::Zero(K, 3);
  analysis::TrialRecord rec(ctx.layout);
  for (int i = 0; i < trials; ++i) {
    engine::run_trial(ctx, i, rec);
    EXPECT_EQ(rec.diverged_epoch, -1) << "trial " << i;
    for (std::size_t g = 0; g < mc.ms.size(); ++g) mc.ms[g] += rec.error[g].cwiseAbs2();
    for (int b = 0; b < 3; ++b) {
      mc.nees_mean.col(b) += rec.nees[static_cast<std::size_t>(b)];
      nees_sq.col(b) += rec.nees[static_cast<std::size_t>(b)].cwiseAbs2();
    }
  }
  for (auto& m : mc.ms) m /= trials;
  mc.nees_mean /= trials;
  mc.nees_var = (nees_sq / trials - mc.nees_mean.cwiseAbs2()) * (static_cast<double>(trials) / (trials - 1));
  return mc;
}

// Share of epochs at which the Monte-Carlo mean square lies in the 99%
// chi-square interval of the predicted sigma^2 + mean^2 (T trials: T ms /
// sigma^2 ~ chi2(T) for a zero-mean Gaussian error), per component.
double inside_share(const Eigen::MatrixXd& ms, const CovarianceQuantity& q, int c, int T, int first_epoch = 1) {
  const double lo = analysis::chi2_quantile(0.005, T) / T, hi = analysis::chi2_quantile(0.995, T) / T;
  int in = 0, n = 0;
  for (Eigen::Index k = first_epoch; k < ms.rows(); ++k) {
    const double pred = q.true_sigma(k, c) * q.true_sigma(k, c) + q.mean(k, c) * q.mean(k, c);
    ++n;
    if (ms(k, c) >= lo * pred && ms(k, c) <= hi * pred) ++in;
  }
  return static_cast<double>(in) / n;
}

// The smallest inside_share over position, velocity and attitude and their
// components: the statistic expect_matches_monte_carlo() bounds by 0.95.
double min_inside_share(const Analysed& a, const MonteCarlo& mc) {
  double m = 1.0;
  for (const ErrorGroup g : {ErrorGroup::position_ned, ErrorGroup::velocity_ned, ErrorGroup::attitude_ned}) {
    const CovarianceQuantity* q = a.r.find(g);
    std::size_t gi = 0;
    while (mc.names[gi] != engine::info(g).name) ++gi;
    for (int c = 0; c < 3; ++c) m = std::min(m, inside_share(mc.ms[gi], *q, c, mc.trials));
  }
  return m;
}

// Share of epochs at which the expected NEES of block b lies in the 99%
// interval of the Monte-Carlo ANEES (its sample standard error).
double nees_inside_share(const Analysed& a, const MonteCarlo& mc, int b) {
  const double z = 2.5758;
  int in = 0, n = 0;
  for (Eigen::Index k = 1; k < mc.nees_mean.rows(); ++k) {
    const double half = z * std::sqrt(mc.nees_var(k, b) / mc.trials);
    ++n;
    if (std::abs(a.r.expected_nees[static_cast<std::size_t>(b)](k) - mc.nees_mean(k, b)) <= half) ++in;
  }
  return static_cast<double>(in) / n;
}

void expect_matches_monte_carlo(const Analysed& a, const MonteCarlo& mc, const std::string& what) {
  for (const ErrorGroup g : {ErrorGroup::position_ned, ErrorGroup::velocity_ned, ErrorGroup::attitude_ned}) {
    const CovarianceQuantity* q = a.r.find(g);
    ASSERT_NE(q, nullptr);
    const std::string name(engine::info(g).name);
    std::size_t gi = 0;
    while (mc.names[gi] != name) ++gi;
    for (int c = 0; c < 3; ++c)
      EXPECT_GE(inside_share(mc.ms[gi], *q, c, mc.trials), 0.95) << what << ": " << name << " component " << c;
  }
}

}  // namespace

TEST(Covariance, MatchedFilterTrueCovarianceIsItsOwn) {
  const Analysed a = analyse("budget_matched.yaml");
  EXPECT_EQ(a.r.state_size, 48);
  EXPECT_GT(a.r.updates, 150);
  double worst = 0.0;
  for (const CovarianceQuantity& q : a.r.quantities)
    for (Eigen::Index k = 0; k < q.true_sigma.rows(); ++k)
      for (Eigen::Index c = 0; c < q.true_sigma.cols(); ++c) {
        const double f = q.filter_sigma(k, c), t = q.true_sigma(k, c);
        ASSERT_GT(f, 0.0) << engine::info(q.group).name;
        worst = std::max(worst, std::abs(t - f) / f);
      }
  EXPECT_LT(worst, 1e-9);
  // and so the expected NEES is the dimension
  for (const auto& e : a.r.expected_nees)
    for (Eigen::Index k = 0; k < e.size(); ++k) EXPECT_NEAR(e(k), 3.0, 1e-6) << k;
}

TEST(Covariance, SourcesAddUpToTheTotal) {
  // Every source present (the tactical preset has no bias random walk: add one).
  const Analysed a = analyse("budget_tactical_rw.yaml",
                             {"imu.accel.random_walk=20 ug/sqrt(s)", "imu.gyro.random_walk=0.05 deg/h/sqrt(s)",
                              "initial_errors.attitude=[0.05 deg, 0.05 deg, 0.5 deg]"});
  const std::vector<std::string> expected = {
      "initial_errors.attitude", "initial_errors.velocity", "initial_errors.position", "imu.accel.bias",
      "imu.accel.bias_instability", "imu.accel.random_walk", "imu.accel.noise", "imu.accel.quantization",
      "imu.accel.scale_factor", "imu.accel.cross_coupling", "imu.gyro.bias", "imu.gyro.bias_instability",
      "imu.gyro.random_walk", "imu.gyro.noise", "imu.gyro.quantization", "imu.gyro.scale_factor",
      "imu.gyro.cross_coupling", "imu.gyro.g_sensitivity", "gnss.position_noise", "gnss.velocity_noise",
      "gnss.correlated_position_error"};
  EXPECT_EQ(a.r.sources, expected);
  double worst = 0.0;
  for (const CovarianceQuantity& q : a.r.quantities)
    for (Eigen::Index k = 0; k < q.true_sigma.rows(); ++k)
      for (Eigen::Index c = 0; c < q.true_sigma.cols(); ++c) {
        double sum = 0.0;
        for (const auto& b : q.budget) {
          EXPECT_GE(b(k, c), -1e-12 * q.true_sigma(k, c) * q.true_sigma(k, c));
          sum += b(k, c);
        }
        const double total = q.true_sigma(k, c) * q.true_sigma(k, c);
        worst = std::max(worst, std::abs(sum - total) / total);
      }
  EXPECT_LT(worst, 1e-9);
}

TEST(Covariance, FreeInertialClosedForms) {
  const Analysed a = analyse("budget_free_inertial.yaml");
  const CovarianceQuantity* p = a.r.find(ErrorGroup::position_ned);
  const CovarianceQuantity* att = a.r.find(ErrorGroup::attitude_ned);
  ASSERT_TRUE(p && att);
  const Eigen::Index k = static_cast<Eigen::Index>(a.r.time.size()) - 1;
  const double t = a.r.time.back();
  ASSERT_DOUBLE_EQ(t, 60.0);
  const double g = nav::gravity_ecef(nav::geodetic_to_ecef({45 * nav::units::deg, 0, 0})).norm();
  const double b = 1e-3 * nav::units::g0, eps = 10 * nav::units::deg / 3600.0;
  const double N = 100e-6 * nav::units::g0;  // 100 ug/sqrt(Hz) [m/s/sqrt(s)]
  const int s_ba = source_index(a.r, "imu.accel.bias"), s_bg = source_index(a.r, "imu.gyro.bias"),
            s_vrw = source_index(a.r, "imu.accel.noise");
  for (int c = 0; c < 2; ++c) {  // north, east
    EXPECT_NEAR(std::sqrt(p->budget[s_ba](k, c)), b * t * t / 2, 0.01 * b * t * t / 2) << c;
    EXPECT_NEAR(std::sqrt(p->budget[s_bg](k, c)), g * eps * t * t * t / 6, 0.01 * g * eps * t * t * t / 6) << c;
    EXPECT_NEAR(std::sqrt(p->budget[s_vrw](k, c)), N * std::pow(t, 1.5) / std::sqrt(3.0),
                0.01 * N * std::pow(t, 1.5) / std::sqrt(3.0))
        << c;
    EXPECT_NEAR(std::sqrt(att->budget[s_bg](k, c)), eps * t, 0.01 * eps * t) << c;
  }
}

TEST(Covariance, MismatchedFilterAgreesWithMonteCarlo) {
  const Analysed a = analyse("budget_tactical_rw.yaml");
  const MonteCarlo mc = monte_carlo(a.s, a.truth, 1000);
  expect_matches_monte_carlo(a, mc, "tactical, 15-state random-walk filter");
  // The expected NEES inside the 99% interval of the Monte-Carlo ANEES.
  for (int b = 0; b < 3; ++b) EXPECT_GE(nees_inside_share(a, mc, b), 0.95) << "NEES block " << b;
}

TEST(Covariance, EachSourceAloneAgreesWithMonteCarlo) {
  // One source at a time under the same mismatched filter: a process the
  // filter models differently (bias instability), an unmodelled constant
  // (scale factor), and a GNSS error the filter takes for white noise.
  struct Case {
    const char* source;
    std::vector<std::string> set;
  };
  const std::string ideal_imu = "imu={rate: 100 Hz, preset: ideal}";
  const std::vector<Case> cases = {
      {"imu.gyro.bias_instability", {ideal_imu, "imu.gyro.bias_instability={sigma: 20 deg/h, correlation_time: 60 s}"}},
      {"imu.accel.scale_factor", {ideal_imu, "imu.accel.scale_factor={sigma: 3000 ppm}"}},
      {"gnss.correlated_position_error", {ideal_imu}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> set = c.set;
    set.push_back("initial_errors={attitude: 0 deg, velocity: 0 m/s, position: 0 m}");
    if (std::string(c.source) != "gnss.correlated_position_error")
      set.push_back("gnss.correlated_position_error={sigma: 0 m, correlation_time: 60 s}");
    set.push_back("gnss.position_noise=0 m");
    set.push_back("gnss.velocity_noise=0 m/s");
    // The filter keeps the beliefs of the full scenario (a tactical IMU, its
    // initial errors and receiver): only the truth loses its other sources.
    set.push_back("filter.model.imu={rate: 100 Hz, preset: tactical}");
    set.push_back("filter.model.initial_errors={attitude: [0.05 deg, 0.05 deg, 0.5 deg], velocity: 0.1 m/s, position: 2 m}");
    set.push_back("filter.model.gnss={rate: 1 Hz, position_noise: [1.5 m, 1.5 m, 3 m], velocity_noise: 0.05 m/s, "
                  "lever_arm: [0.5 m, 0 m, -1.2 m]}");
    const Analysed a = analyse("budget_tactical_rw.yaml", set);
    ASSERT_EQ(a.r.sources, std::vector<std::string>{c.source});
    const MonteCarlo mc = monte_carlo(a.s, a.truth, 400);
    expect_matches_monte_carlo(a, mc, c.source);
  }
}

// Not run in CI (DISABLED_; run with --gtest_also_run_disabled_tests): the
// false-failure rate of the two Monte-Carlo tests above (issue 38). Their
// statistic counts epochs inside a 99% band, and neighbouring epochs are
// correlated, so the share's spread is wider than a binomial one; this runs
// both tests' Monte Carlo over 20 seeds and prints the smallest shares
// (docs/TESTING.md records the result).
TEST(Covariance, DISABLED_FalseFailureRateOverSeeds) {
  int failed_mismatched = 0, failed_each = 0;
  double lowest_mismatched = 1.0, lowest_each = 1.0;
  for (int seed = 1; seed <= 20; ++seed) {
    const std::string seed_set = "seed=" + std::to_string(seed);
    const Analysed a = analyse("budget_tactical_rw.yaml", {seed_set});
    const MonteCarlo mc = monte_carlo(a.s, a.truth, 1000);
    double m = min_inside_share(a, mc);
    for (int b = 0; b < 3; ++b) m = std::min(m, nees_inside_share(a, mc, b));
    lowest_mismatched = std::min(lowest_mismatched, m);
    failed_mismatched += m < 0.95;
    double e = 1.0;
    for (const char* source : {"imu.gyro.bias_instability", "imu.accel.scale_factor", "gnss.correlated_position_error"}) {
      std::vector<std::string> set = {seed_set, "imu={rate: 100 Hz, preset: ideal}",
                                      "initial_errors={attitude: 0 deg, velocity: 0 m/s, position: 0 m}",
                                      "gnss.position_noise=0 m", "gnss.velocity_noise=0 m/s",
                                      "filter.model.imu={rate: 100 Hz, preset: tactical}",
                                      "filter.model.initial_errors={attitude: [0.05 deg, 0.05 deg, 0.5 deg], "
                                      "velocity: 0.1 m/s, position: 2 m}",
                                      "filter.model.gnss={rate: 1 Hz, position_noise: [1.5 m, 1.5 m, 3 m], "
                                      "velocity_noise: 0.05 m/s, lever_arm: [0.5 m, 0 m, -1.2 m]}"};
      if (std::string(source) == "imu.gyro.bias_instability")
        set.push_back("imu.gyro.bias_instability={sigma: 20 deg/h, correlation_time: 60 s}");
      if (std::string(source) == "imu.accel.scale_factor") set.push_back("imu.accel.scale_factor={sigma: 3000 ppm}");
      if (std::string(source) != "gnss.correlated_position_error")
        set.push_back("gnss.correlated_position_error={sigma: 0 m, correlation_time: 60 s}");
      const Analysed b = analyse("budget_tactical_rw.yaml", set);
      e = std::min(e, min_inside_share(b, monte_carlo(b.s, b.truth, 400)));
    }
    lowest_each = std::min(lowest_each, e);
    failed_each += e < 0.95;
    std::printf("seed %2d: MismatchedFilterAgreesWithMonteCarlo smallest share %.4f, EachSourceAlone %.4f\n", seed, m, e);
  }
  std::printf("over 20 seeds: MismatchedFilter failed %d (lowest %.4f), EachSourceAlone failed %d (lowest %.4f)\n",
              failed_mismatched, lowest_mismatched, failed_each, lowest_each);
  EXPECT_EQ(failed_mismatched + failed_each, 0);
}
