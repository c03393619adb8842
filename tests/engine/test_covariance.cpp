// The covariance analysis (engine/covariance.hpp) against independent
// expectations: a matched filter's true covariance is its own; the sources
// add up to the total; free-inertial closed forms; and Monte Carlo (the
// trials of the same scenario, run here one by one) inside chi-square
// intervals of the true sigma and of the expected NEES.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

// Largest relative difference, over quantities, epochs and components, of
// the sum of the sources' variances from the total true variance.
double worst_budget_sum_error(const CovarianceResult& r) {
  double worst = 0.0;
  for (const CovarianceQuantity& q : r.quantities)
    for (Eigen::Index k = 0; k < q.true_sigma.rows(); ++k)
      for (Eigen::Index c = 0; c < q.true_sigma.cols(); ++c) {
        double sum = 0.0;
        for (const auto& b : q.budget) sum += b(k, c);
        const double total = q.true_sigma(k, c) * q.true_sigma(k, c);
        if (total > 0.0) worst = std::max(worst, std::abs(sum - total) / total);
      }
  return worst;
}

// A matched filter: the true sigma is the filter's own (relative `tol`) for
// every quantity and epoch, and so the expected NEES is the dimension.
void expect_true_is_own(const CovarianceResult& r, double tol) {
  double worst = 0.0;
  for (const CovarianceQuantity& q : r.quantities)
    for (Eigen::Index k = 0; k < q.true_sigma.rows(); ++k)
      for (Eigen::Index c = 0; c < q.true_sigma.cols(); ++c) {
        const double f = q.filter_sigma(k, c), t = q.true_sigma(k, c);
        ASSERT_GT(f, 0.0) << engine::info(q.group).name;
        worst = std::max(worst, std::abs(t - f) / f);
      }
  EXPECT_LT(worst, tol);
  for (const auto& e : r.expected_nees)
    for (Eigen::Index k = 0; k < e.size(); ++k) EXPECT_NEAR(e(k), 3.0, 1e-6) << k;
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

// The Monte-Carlo comparisons test a few epochs well apart (before, at the
// start and at the end of the 40 s outage, and later) with a Bonferroni bound:
// every test of a case lies inside its two-sided interval at level
// alpha = 0.001 / (number of tests), so a correct covariance analysis fails a
// case with probability at most 0.001 whatever the correlation between epochs
// and components. (The earlier statistic, 95% of all epochs inside a per-epoch
// 99% band, failed at 11 and 12 of 20 seeds: the trials' constants move every
// epoch together. DISABLED_FalseFailureRateOverSeeds measures both; docs/TESTING.md.)
const std::vector<double> kTestTimes = {60.0, 100.0, 139.0, 200.0, 240.0};

int epoch_at(const CovarianceResult& r, double t) {
  for (std::size_t k = 0; k < r.time.size(); ++k)
    if (std::abs(r.time[k] - t) < 1e-9) return static_cast<int>(k);
  ADD_FAILURE() << "no output epoch at " << t << " s";
  return 0;
}

// The tests of one case outside their intervals, each named in `failures`:
// per test epoch, group (position, velocity, attitude) and component, the
// Monte-Carlo mean square against the predicted sigma^2 + mean^2 (T trials:
// T ms / pred ~ chi2(T) for a Gaussian error); with `nees`, per epoch and
// block, the expected NEES against the Monte-Carlo ANEES (normal, its sample
// standard error). alpha: the level of each test.
int outside(const Analysed& a, const MonteCarlo& mc, double alpha, bool nees, std::vector<std::string>* failures) {
  const int T = mc.trials;
  const double lo = analysis::chi2_quantile(alpha / 2, T) / T, hi = analysis::chi2_quantile(1 - alpha / 2, T) / T;
  const double z = analysis::normal_quantile(1 - alpha / 2);
  int n = 0;
  for (const double t : kTestTimes) {
    const int k = epoch_at(a.r, t);
    for (const ErrorGroup g : {ErrorGroup::position_ned, ErrorGroup::velocity_ned, ErrorGroup::attitude_ned}) {
      const CovarianceQuantity* q = a.r.find(g);
      std::size_t gi = 0;
      while (mc.names[gi] != engine::info(g).name) ++gi;
      for (int c = 0; c < 3; ++c) {
        const double pred = q->true_sigma(k, c) * q->true_sigma(k, c) + q->mean(k, c) * q->mean(k, c);
        const double ratio = mc.ms[gi](k, c) / pred;
        if (!(ratio >= lo && ratio <= hi)) {
          ++n;
          if (failures)
            failures->push_back(std::string(engine::info(g).name) + "[" + std::to_string(c) + "] at " +
                                std::to_string(t) + " s: MC / predicted " + std::to_string(ratio) + " outside [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
        }
      }
    }
    for (int b = 0; nees && b < 3; ++b) {
      const double e = a.r.expected_nees[static_cast<std::size_t>(b)](k), m = mc.nees_mean(k, b);
      const double half = z * std::sqrt(mc.nees_var(k, b) / T);
      if (!(std::abs(e - m) <= half)) {
        ++n;
        if (failures)
          failures->push_back("NEES block " + std::to_string(b) + " at " + std::to_string(t) + " s: expected " +
                              std::to_string(e) + ", Monte Carlo " + std::to_string(m) + " +- " + std::to_string(half));
      }
    }
  }
  return n;
}

// Tests per case: epochs x 3 groups x 3 components (+ epochs x 3 NEES blocks).
int tests_per_case(bool nees) { return static_cast<int>(kTestTimes.size()) * (9 + (nees ? 3 : 0)); }

void expect_matches_monte_carlo(const Analysed& a, const MonteCarlo& mc, double alpha, bool nees,
                                const std::string& what) {
  std::vector<std::string> failures;
  EXPECT_EQ(outside(a, mc, alpha, nees, &failures), 0) << what;
  for (const std::string& f : failures) ADD_FAILURE() << what << ": " << f;
}

}  // namespace

TEST(Covariance, MatchedFilterTrueCovarianceIsItsOwn) {
  const Analysed a = analyse("budget_matched.yaml");
  EXPECT_EQ(a.r.state_size, 48);
  EXPECT_GT(a.r.updates, 150);
  expect_true_is_own(a.r, 1e-9);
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
  // 1000 trials; 60 tests at alpha = 0.001 / 60 each: mean squares within
  // about +-19% of the prediction, the expected NEES within its z = 4.3
  // standard errors.
  const Analysed a = analyse("budget_tactical_rw.yaml");
  const MonteCarlo mc = monte_carlo(a.s, a.truth, 1000);
  expect_matches_monte_carlo(a, mc, 0.001 / tests_per_case(true), true, "tactical, 15-state random-walk filter");
}

TEST(Covariance, LandVehicleAidsAgreeWithMonteCarlo) {
  // The odometer (scale factor, noise, quantization as its white-noise
  // equivalent), the NHC (slip, suspension, mounting) and ZUPT, each row
  // with the filter's own gain (issue 30); 1000 trials, the Bonferroni
  // criterion of MismatchedFilterAgreesWithMonteCarlo.
  const Analysed a = analyse("budget_car.yaml");
  for (const char* name : {"vehicle.odometer.scale_factor", "vehicle.mounting", "vehicle.odometer.noise",
                           "vehicle.odometer.quantization", "vehicle.constraint_noise", "vehicle.stationary_noise"})
    EXPECT_NE(std::find(a.r.sources.begin(), a.r.sources.end(), name), a.r.sources.end()) << name;
  ASSERT_NE(a.r.find(ErrorGroup::odometer_scale_factor), nullptr);
  EXPECT_LT(worst_budget_sum_error(a.r), 1e-9);  // the sources add up to the total, as without aids
  const MonteCarlo mc = monte_carlo(a.s, a.truth, 1000);
  expect_matches_monte_carlo(a, mc, 0.001 / tests_per_case(true), true, "car: odometer, NHC, ZUPT");
}

TEST(Covariance, SatelliteFixSourcesAddUpToTheTotal) {
  // A receiver's own least-squares fixes (issue 30): every per-satellite
  // term through the fix's sensitivity, passes restarted as satellites set
  // and rise behind the street's walls; the receiver clock is no source (the
  // fix's clock takes it). SatelliteFixesAgreeWithMonteCarlo: against 1000
  // trials, the Bonferroni criterion above.
  const Analysed a = analyse("budget_ls.yaml");
  for (const char* name : {"gnss.signal_in_space", "gnss.ionosphere", "gnss.troposphere", "gnss.multipath",
                           "gnss.code_noise", "gnss.range_rate_noise"})
    EXPECT_NE(std::find(a.r.sources.begin(), a.r.sources.end(), name), a.r.sources.end()) << name;
  for (const std::string& name : a.r.sources) {
    EXPECT_NE(name, "gnss.position_noise");  // the white fix noise of gnss.solution: fix is not this receiver's
    EXPECT_NE(name, "gnss.receiver_clock");
  }
  EXPECT_GT(a.r.updates, 150);
  EXPECT_LT(worst_budget_sum_error(a.r), 1e-9);  // the sources add up to the total
}

TEST(Covariance, SatelliteFixesAgreeWithMonteCarlo) {
  const Analysed a = analyse("budget_ls.yaml");
  const MonteCarlo mc = monte_carlo(a.s, a.truth, 1000);
  expect_matches_monte_carlo(a, mc, 0.001 / tests_per_case(true), true, "least-squares receiver");
}

TEST(Covariance, EachRangingSourceAloneAgreesWithMonteCarlo) {
  // One ranging term at a time in the truth of budget_ls.yaml, the filter's
  // beliefs unchanged: a constant per pass (the ionosphere, mapped by
  // elevation) and the Gauss-Markov multipath. 400 trials each.
  const std::string off_except = "gnss.signal_in_space=0 m";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"gnss.ionosphere", {"gnss.troposphere=0 m", "gnss.multipath={sigma: 0 m, correlation_time: 20 s}"}},
      {"gnss.multipath", {"gnss.troposphere=0 m", "gnss.ionosphere=0 m"}}};
  for (const auto& [source, set0] : cases) {
    std::vector<std::string> set = set0;
    set.push_back(off_except);
    set.push_back("gnss.code_noise=0 m");
    set.push_back("gnss.range_rate_noise=0 m/s");
    set.push_back("imu={rate: 100 Hz, preset: ideal}");
    set.push_back("initial_errors={attitude: 0 deg, velocity: 0 m/s, position: 0 m}");
    set.push_back("filter.model.imu={rate: 100 Hz, preset: tactical}");
    set.push_back("filter.model.initial_errors={attitude: [0.05 deg, 0.05 deg, 0.5 deg], velocity: 0.1 m/s, position: 2 m}");
    // (merged over the truth's gnss: the believed terms given back one by one)
    set.push_back("filter.model.gnss={signal_in_space: 1 m, ionosphere: 2 m, troposphere: 0.2 m, code_noise: 1 m, "
                  "range_rate_noise: 0.02 m/s, multipath: {sigma: 1 m, correlation_time: 20 s}}");
    const Analysed a = analyse("budget_ls.yaml", set);
    ASSERT_EQ(a.r.sources, std::vector<std::string>{source});
    const MonteCarlo mc = monte_carlo(a.s, a.truth, 400);
    expect_matches_monte_carlo(a, mc, 0.001 / (2.0 * tests_per_case(false)), false, source);
  }
}

// A tightly coupled filter with only white ranging errors and the truth's
// clock model believes the truth: each scalar pseudo-range and range-rate
// row, the clock's shear and its exact noise in the joint system reproduce
// the filter's own P (nav/filter) to rounding.
TEST(Covariance, MatchedTightFilterTrueCovarianceIsItsOwn) {
  const Analysed a = analyse(
      "budget_matched.yaml",
      {"gnss.solution=least_squares", "gnss.constellation=nominal", "gnss.elevation_mask=10 deg",
       "gnss.signal_in_space=0 m", "gnss.ionosphere=0 m", "gnss.troposphere=0 m", "gnss.code_noise=1 m",
       "gnss.range_rate_noise=0.02 m/s",
       "gnss.receiver_clock={offset: {value: 10000 m, sigma: 30 m}, drift: {value: 100 m/s, sigma: 1 m/s}, "
       "phase_psd: 0.01 m^2/s, frequency_psd: 0.04 m^2/s^3}",
       "filter.integration=tightly_coupled"});
  EXPECT_EQ(a.r.state_size, 50);
  EXPECT_GT(a.r.updates, 150);
  EXPECT_NE(std::find(a.r.sources.begin(), a.r.sources.end(), "gnss.receiver_clock"), a.r.sources.end());
  expect_true_is_own(a.r, 1e-8);
  EXPECT_LT(worst_budget_sum_error(a.r), 1e-9);
}

TEST(Covariance, TightCouplingAgreesWithMonteCarlo) {
  // budget_tight.yaml: the sky and car of budget_ls.yaml, a tightly coupled
  // filter that takes every per-satellite constant for white noise (issue
  // 30, item 2). Every ranging term and the clock are sources; they add up
  // to the total; 1000 trials, the Bonferroni criterion above.
  const Analysed a = analyse("budget_tight.yaml");
  for (const char* name : {"gnss.signal_in_space", "gnss.ionosphere", "gnss.troposphere", "gnss.multipath",
                           "gnss.code_noise", "gnss.range_rate_noise", "gnss.receiver_clock"})
    EXPECT_NE(std::find(a.r.sources.begin(), a.r.sources.end(), name), a.r.sources.end()) << name;
  EXPECT_EQ(a.r.state_size, 23);
  EXPECT_GT(a.r.updates, 150);
  EXPECT_LT(worst_budget_sum_error(a.r), 1e-9);
  const MonteCarlo mc = monte_carlo(a.s, a.truth, 1000);
  expect_matches_monte_carlo(a, mc, 0.001 / tests_per_case(true), true, "tight coupling");
}

TEST(Covariance, ClockAndAidSourcesAloneAgreeWithMonteCarlo) {
  // One source alone in the truth, the filter's beliefs those of the full
  // scenario: the receiver clock of the tight filter (its initial offset and
  // drift and its phase and frequency noise) and the NHC's slip and
  // suspension noise of the aided car. 400 trials each. (Not the mounting:
  // alone, the filter calibrates it to sub-millimetre errors, below a
  // deterministic error of about 3 mm common to every trial that the
  // analysis does not model; docs/COVARIANCE.md.)
  const std::vector<std::string> still = {"imu={rate: 100 Hz, preset: ideal}",
                                          "initial_errors={attitude: 0 deg, velocity: 0 m/s, position: 0 m}",
                                          "filter.model.imu={rate: 100 Hz, preset: tactical}",
                                          "filter.model.initial_errors={attitude: [0.05 deg, 0.05 deg, 0.5 deg], "
                                          "velocity: 0.1 m/s, position: 2 m}"};
  struct Case {
    const char* file;
    const char* source;
    std::vector<std::string> set;
  };
  const std::vector<Case> cases = {
      {"budget_tight.yaml",
       "gnss.receiver_clock",
       {"gnss.signal_in_space=0 m", "gnss.ionosphere=0 m", "gnss.troposphere=0 m",
        "gnss.multipath={sigma: 0 m, correlation_time: 20 s}", "gnss.code_noise=0 m", "gnss.range_rate_noise=0 m/s",
        "filter.model.gnss={signal_in_space: 1 m, ionosphere: 2 m, troposphere: 0.2 m, code_noise: 1 m, "
        "range_rate_noise: 0.02 m/s, multipath: {sigma: 1 m, correlation_time: 20 s}}"}},
      {"budget_car.yaml",
       "vehicle.constraint_noise",
       {"gnss.position_noise=0 m", "gnss.velocity_noise=0 m/s",
        "gnss.correlated_position_error={sigma: 0 m, correlation_time: 60 s}",
        "vehicle={constraint_noise: {lateral: 0.05 m/s, vertical: 0.03 m/s}, odometer: {rate: 10 Hz, "
        "lever_arm: [-1.4 m, 0.75 m, 0.4 m]}}",
        "filter.model.gnss={rate: 1 Hz, position_noise: [1.5 m, 1.5 m, 3 m], velocity_noise: 0.05 m/s, "
        "lever_arm: [0.5 m, 0 m, -1.2 m], correlated_position_error: {sigma: [0.5 m, 0.5 m, 1 m], "
        "correlation_time: 60 s}}",
        "filter.model.vehicle={mounting: {sigma: [0.2 deg, 0.5 deg, 0.5 deg]}, constraint_noise: {lateral: 0.05 m/s, "
        "vertical: 0.03 m/s}, stationary_noise: {velocity: 0.005 m/s, angular_rate: 0.001 deg/s}, odometer: {rate: "
        "10 Hz, lever_arm: [-1.4 m, 0.75 m, 0.4 m], scale_factor: {sigma: 0.3 %}, noise: 0.02 m/s, "
        "quantization: 0.002 m}}"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> set = still;
    set.insert(set.end(), c.set.begin(), c.set.end());
    const Analysed a = analyse(c.file, set);
    ASSERT_EQ(a.r.sources, std::vector<std::string>{c.source});
    const MonteCarlo mc = monte_carlo(a.s, a.truth, 400);
    expect_matches_monte_carlo(a, mc, 0.001 / (2.0 * tests_per_case(false)), false, c.source);
  }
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
    // 400 trials; 3 cases x 45 tests at alpha = 0.001 / 135 each (mean
    // squares within about +-32% of the prediction).
    const MonteCarlo mc = monte_carlo(a.s, a.truth, 400);
    expect_matches_monte_carlo(a, mc, 0.001 / (3.0 * tests_per_case(false)), false, c.source);
  }
}

// Not run in CI (DISABLED_; run with --gtest_also_run_disabled_tests): the
// false-failure rate of the two Monte-Carlo tests above over 20 seeds (issue
// 38): how many seeds fail each test's Bonferroni criterion, and how many
// would fail the earlier one (95% of all epochs inside a per-epoch 99% band).
// docs/TESTING.md records the result.
double old_share(const Analysed& a, const MonteCarlo& mc) {
  const int T = mc.trials;
  const double lo = analysis::chi2_quantile(0.005, T) / T, hi = analysis::chi2_quantile(0.995, T) / T;
  double m = 1.0;
  for (const ErrorGroup g : {ErrorGroup::position_ned, ErrorGroup::velocity_ned, ErrorGroup::attitude_ned}) {
    const CovarianceQuantity* q = a.r.find(g);
    std::size_t gi = 0;
    while (mc.names[gi] != engine::info(g).name) ++gi;
    for (int c = 0; c < 3; ++c) {
      int in = 0, n = 0;
      for (Eigen::Index k = 1; k < mc.ms[gi].rows(); ++k, ++n) {
        const double pred = q->true_sigma(k, c) * q->true_sigma(k, c) + q->mean(k, c) * q->mean(k, c);
        in += mc.ms[gi](k, c) >= lo * pred && mc.ms[gi](k, c) <= hi * pred;
      }
      m = std::min(m, static_cast<double>(in) / n);
    }
  }
  return m;
}

TEST(Covariance, DISABLED_FalseFailureRateOverSeeds) {
  int failed_mismatched = 0, failed_each = 0, old_mismatched = 0, old_each = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    const std::string seed_set = "seed=" + std::to_string(seed);
    const Analysed a = analyse("budget_tactical_rw.yaml", {seed_set});
    const MonteCarlo mc = monte_carlo(a.s, a.truth, 1000);
    const int n = outside(a, mc, 0.001 / tests_per_case(true), true, nullptr);
    failed_mismatched += n > 0;
    old_mismatched += old_share(a, mc) < 0.95;
    int e = 0;
    bool old_failed = false;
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
      const MonteCarlo mb = monte_carlo(b.s, b.truth, 400);
      e += outside(b, mb, 0.001 / (3.0 * tests_per_case(false)), false, nullptr);
      old_failed = old_failed || old_share(b, mb) < 0.95;
    }
    failed_each += e > 0;
    old_each += old_failed;
    std::printf("seed %2d: MismatchedFilter %d tests outside, EachSourceAlone %d\n", seed, n, e);
  }
  std::printf("over 20 seeds: MismatchedFilter failed %d (earlier statistic %d), EachSourceAlone failed %d (earlier %d)\n",
              failed_mismatched, old_mismatched, failed_each, old_each);
  EXPECT_EQ(failed_mismatched + failed_each, 0);
}

// Not run in CI (DISABLED_): the agreement of a scenario's covariance
// analysis with its Monte Carlo over every output epoch, the figures of the
// issue-30 criterion (docs/COVARIANCE.md): per NED component of position,
// velocity and attitude, the share of epochs whose Monte-Carlo mean square
// lies in the 99% chi-square interval of the predicted sigma^2 + mean^2, and
// the share whose expected NEES lies in the 99% interval of the Monte-Carlo
// ANEES. Run:
//   NAVMC_AGREEMENT_SCENARIO=scenarios/car-odometer.yaml NAVMC_AGREEMENT_TRIALS=1000
//     build/tests/test_covariance --gtest_also_run_disabled_tests --gtest_filter='*AgreementReport'
TEST(Covariance, DISABLED_AgreementReport) {
  const char* file = std::getenv("NAVMC_AGREEMENT_SCENARIO");
  if (file == nullptr) GTEST_SKIP() << "set NAVMC_AGREEMENT_SCENARIO";
  const char* trials_env = std::getenv("NAVMC_AGREEMENT_TRIALS");
  const int T = trials_env ? std::atoi(trials_env) : 1000;
  Analysed a;
  a.s = app::load_scenario(file, {});
  a.truth = sim::generate_truth(a.s.trajectory, a.s.imu.rate_hz, a.s.duration);
  a.r = engine::covariance_analysis(a.s, a.truth);
  const MonteCarlo mc = monte_carlo(a.s, a.truth, T);
  const double lo = analysis::chi2_quantile(0.005, T) / T, hi = analysis::chi2_quantile(0.995, T) / T;
  const double z = analysis::normal_quantile(0.995);
  const auto K = static_cast<Eigen::Index>(a.r.time.size());
  std::printf("%s, %d trials, %lld epochs (the first left out)\n", file, T, static_cast<long long>(K));
  const ErrorGroup groups[3] = {ErrorGroup::position_ned, ErrorGroup::velocity_ned, ErrorGroup::attitude_ned};
  for (int b = 0; b < 3; ++b) {
    const CovarianceQuantity* q = a.r.find(groups[b]);
    std::size_t gi = 0;
    while (mc.names[gi] != engine::info(groups[b]).name) ++gi;
    std::printf("  %-13s", std::string(engine::info(groups[b]).name).c_str());
    for (int c = 0; c < 3; ++c) {
      int in = 0;
      for (Eigen::Index k = 1; k < K; ++k) {
        const double pred = q->true_sigma(k, c) * q->true_sigma(k, c) + q->mean(k, c) * q->mean(k, c);
        in += mc.ms[gi](k, c) >= lo * pred && mc.ms[gi](k, c) <= hi * pred;
      }
      std::printf(" %6.1f%%", 100.0 * in / static_cast<double>(K - 1));
    }
    int in = 0;
    for (Eigen::Index k = 1; k < K; ++k) {
      const double e = a.r.expected_nees[static_cast<std::size_t>(b)](k), m = mc.nees_mean(k, b);
      in += std::abs(e - m) <= z * std::sqrt(mc.nees_var(k, b) / T);
    }
    std::printf("   expected NEES %6.1f%%\n", 100.0 * in / static_cast<double>(K - 1));
  }
}
