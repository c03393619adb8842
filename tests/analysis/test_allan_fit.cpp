// `navmc allan --fit` (issue 21): the edf and confidence intervals of the
// overlapping Allan deviation, the weighted NNLS fit of the IEEE Std 952
// terms, and the command from a static log to a loadable imu: block.
//
// Expectations are independent of the code under test: closed forms (the
// chi-square quantile with 2 degrees of freedom, the variance of the m = 1
// estimator of white noise), a Monte-Carlo spread of the estimator, exact
// theoretical curves (allan.hpp) that the fit must invert, and for simulated
// logs the Cramer-Rao bound of the simulated process (Whittle approximation,
// computed here from its power spectral density).
//
// Why the bounds on sigma, K and T of a 4 h log are Cramer-Rao multiples and
// not the "K within 5%, B within 15%": a Gauss-Markov bias with
// T = 100 s has, above 1 / (2 pi T) = 1.6 mHz, the spectrum of a rate random
// walk (K_gm^2 = 2 sigma^2 / T); the two are told apart only by the
// 14400 s / (2 pi 100 s) = 23 Fourier bins below that frequency, so no
// estimator gets K from 4 h to better than about 20% (1-sigma) while the
// Gauss-Markov term is visible (whittle_crb for the two triads below: K 42%
// and 28%, sigma 7.0% and 7.4%, ln T 0.13 and 0.14). The fit was checked
// offline against this bound: over 100 independent 4 h logs of each triad
// below (seeds 100-199) its RMS error was 1.08-1.15 times the bound (sigma,
// K, ln T) and its largest error 4.0 bounds. A bound of 4.5 x CRB is about
// 4 of the fit's own standard deviations. N is determined by ~10^6 samples:
// bound 5% (issue), expected error 0.06%.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <string>
#include <vector>

#include "analysis/allan/allan.hpp"
#include "analysis/allan/allan_fit.hpp"
#include "analysis/io/h5.hpp"
#include "app/allan_fit.hpp"
#include "app/commands.hpp"
#include "config/node.hpp"
#include "config/scenario.hpp"
#include "nav/core/constants.hpp"
#include "sim/imu/imu_allan.hpp"
#include "sim/imu/imu_model.hpp"
#include "sim/random/rng.hpp"

namespace navmc {
namespace {

namespace fs = std::filesystem;
namespace u = nav::units;
using analysis::AllanCurve;
using analysis::AllanFit;
using analysis::AllanTerms;
using analysis::NoiseType;

constexpr double kT = 100.0;  // Gauss-Markov correlation time of the simulated logs [s]

/// A scratch directory of this process, removed at exit unless NAVMC_KEEP_TEST_FILES is set.
fs::path scratch(const std::string& name) {
  struct Root {
    fs::path path = fs::temp_directory_path() / (std::string("navmc_test_allan_fit_") + std::to_string(::getpid()));
    ~Root() {
      std::error_code ec;
      if (std::getenv("NAVMC_KEEP_TEST_FILES") == nullptr) fs::remove_all(path, ec);
    }
  };
  static const Root root;
  const fs::path d = root.path / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// ---------------------------------------------------------------- edf and intervals

TEST(AllanEdf, WhiteRateAtClusterSizeOneMatchesTheEstimatorVariance) {
  // m = 1, white rate y_k of variance s^2: the estimator averages d_k^2 / 2 with
  // d_k = y_{k+1} - y_k ~ N(0, 2 s^2); Var(d^2) = 8 s^4, Cov(d_k^2, d_{k+1}^2) =
  // 2 Cov(d_k, d_{k+1})^2 = 2 s^4, so Var(mean d^2) = 12 s^4 / n and
  // edf = 2 E^2 / Var = 2 (2 s^2)^2 / (12 s^4 / n) = 2n / 3.
  const std::int64_t n = 1'000'000;
  EXPECT_NEAR(analysis::oadev_edf(n, 1, NoiseType::white_rate) / (2.0 * n / 3.0), 1.0, 1e-5);
}

// Overlapping AVAR estimates of `reps` independent series: edf = 2 mean^2 / variance.
template <class Make>
double monte_carlo_edf(std::int64_t n, std::int64_t m, int reps, Make make) {
  std::vector<double> v;
  for (int r = 0; r < reps; ++r) {
    const std::vector<double> theta = analysis::cumulative_sum(make(r));
    const double a = analysis::overlapping_adev(theta.data(), n, 1.0, m);
    v.push_back(a * a);
  }
  double mean = 0.0, var = 0.0;
  for (const double x : v) mean += x / reps;
  for (const double x : v) var += (x - mean) * (x - mean) / (reps - 1);
  return 2.0 * mean * mean / var;
}

TEST(AllanEdf, FormulasAgreeWithTheEstimatorsMonteCarloSpread) {
  // 3000 series: the sample variance of the estimates is good to sqrt(2 / 3000)
  // = 2.6% (1-sigma, near-Gaussian estimates), the edf alike; the simple
  // formulas of Howe, Allan & Barnes are approximations of a few percent.
  // Tolerance 12%: ~4 Monte-Carlo sigma plus the formulas' own approximation.
  const std::int64_t n = 1024;
  const int reps = 3000;
  for (const std::int64_t m : {4, 32}) {
    const double white = monte_carlo_edf(n, m, reps, [&](int r) {
      sim::Rng rng(7, static_cast<std::uint64_t>(r), sim::stream::user);
      std::vector<double> x(static_cast<std::size_t>(n));
      for (double& e : x) e = rng.normal();
      return x;
    });
    EXPECT_NEAR(white / analysis::oadev_edf(n, m, NoiseType::white_rate), 1.0, 0.12) << "white rate, m = " << m;
    const double walk = monte_carlo_edf(n, m, reps, [&](int r) {
      sim::Rng rng(7, static_cast<std::uint64_t>(r), sim::stream::user + 1);
      std::vector<double> x(static_cast<std::size_t>(n));
      double b = 0.0;
      for (double& e : x) e = (b += rng.normal());  // a random-walk rate
      return x;
    });
    EXPECT_NEAR(walk / analysis::oadev_edf(n, m, NoiseType::random_walk_rate), 1.0, 0.12) << "random-walk rate, m = " << m;
  }
}

TEST(AllanEdf, SlopeInterpolationHitsTheNodes) {
  const std::int64_t n = 100000, m = 64;
  EXPECT_DOUBLE_EQ(analysis::oadev_edf_for_slope(n, m, -1.0), analysis::oadev_edf(n, m, NoiseType::white_rate));
  EXPECT_DOUBLE_EQ(analysis::oadev_edf_for_slope(n, m, 0.0), analysis::oadev_edf(n, m, NoiseType::flicker_rate));
  EXPECT_DOUBLE_EQ(analysis::oadev_edf_for_slope(n, m, 1.0), analysis::oadev_edf(n, m, NoiseType::random_walk_rate));
  EXPECT_DOUBLE_EQ(analysis::oadev_edf_for_slope(n, m, 2.0), analysis::oadev_edf(n, m, NoiseType::random_walk_rate));
  EXPECT_DOUBLE_EQ(analysis::oadev_edf_for_slope(n, m, -3.0), analysis::oadev_edf(n, m, NoiseType::white_phase));
}

TEST(AllanInterval, TwoDegreesOfFreedomInClosedForm) {
  // chi2 with 2 dof is exponential: quantile(p) = -2 ln(1 - p).
  const analysis::Interval ci = analysis::adev_interval(1.0, 2.0, 0.95);
  EXPECT_NEAR(ci.lower, std::sqrt(2.0 / (-2.0 * std::log(0.025))), 1e-9);
  EXPECT_NEAR(ci.upper, std::sqrt(2.0 / (-2.0 * std::log(0.975))), 1e-9);
}

TEST(AllanInterval, LargeEdfIsNormal) {
  // edf 1e8 (beyond the chi-square quantile's range): ADEV relative 1-sigma
  // 1 / sqrt(2 edf), interval 1 -+ 1.959964 / sqrt(2e8).
  const analysis::Interval ci = analysis::adev_interval(1.0, 1e8, 0.95);
  EXPECT_NEAR(ci.lower, 1.0 - 1.959964 / std::sqrt(2e8), 2e-8);
  EXPECT_NEAR(ci.upper, 1.0 + 1.959964 / std::sqrt(2e8), 2e-8);
  // the two branches meet at 1e6
  const analysis::Interval a = analysis::adev_interval(1.0, 1e6, 0.95), b = analysis::adev_interval(1.0, 1.000001e6, 0.95);
  EXPECT_NEAR(a.lower, b.lower, 1e-9);
  EXPECT_NEAR(a.upper, b.upper, 1e-9);
}

// ---------------------------------------------------------------- NNLS

TEST(AllanNnls, ActiveConstraint) {
  // Unconstrained solution (2, -1); with x2 = 0 the best x1 is (2 + 1) / 2 = 1.5, and
  // the dual A2^T (b - A x) = -1.5 < 0 confirms the constraint is active.
  Eigen::MatrixXd A(3, 2);
  A << 1, 0, 0, 1, 1, 1;
  const Eigen::Vector3d b(2, -1, 1);
  const Eigen::VectorXd x = analysis::nnls(A, b);
  EXPECT_NEAR(x(0), 1.5, 1e-12);
  EXPECT_EQ(x(1), 0.0);
}

TEST(AllanNnls, InteriorSolutionIsLeastSquares) {
  Eigen::MatrixXd A(4, 3);
  A << 1, 2, 0, 0, 1, 1, 3, 0, 1, 1, 1, 1;
  const Eigen::Vector3d x0(0.5, 2.0, 1e-3);
  const Eigen::VectorXd x = analysis::nnls(A, A * x0);
  EXPECT_LT((x - x0).norm(), 1e-12);
}

// ---------------------------------------------------------------- the fit on exact curves

AllanCurve exact_curve(const std::vector<AllanTerms>& axes, const std::vector<double>& ramp, double dt, std::int64_t n) {
  AllanCurve c;
  c.samples = n;
  c.cluster_size = analysis::octave_cluster_sizes(n);
  for (const std::int64_t m : c.cluster_size) c.tau.push_back(static_cast<double>(m) * dt);
  c.adev.resize(static_cast<Eigen::Index>(c.tau.size()), static_cast<Eigen::Index>(axes.size()));
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (std::size_t i = 0; i < c.tau.size(); ++i) {
      const double t = analysis::theoretical_adev(axes[a], c.tau[i]);
      c.adev(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(a)) =
          std::sqrt(t * t + ramp[a] * ramp[a] * c.tau[i] * c.tau[i] / 2.0);  // + R^2 tau^2 / 2
    }
  return c;
}

TEST(AllanFitExact, RecoversEveryTermAndTheCommonCorrelationTime) {
  // Three axes, one T; axis 0 has all five terms, axis 1 no quantization and
  // no ramp, axis 2 no random walk. A noise-free curve must be inverted exactly.
  const double dt = 0.01;
  const std::int64_t n = 1'440'000;
  const double T = 137.0;
  const std::vector<AllanTerms> axes = {
      {.white = 3e-5, .random_walk = 2e-7, .gm_sigma = 5e-6, .gm_correlation_time = T, .quantization = 4e-6},
      {.white = 2e-5, .random_walk = 1e-7, .gm_sigma = 8e-6, .gm_correlation_time = T, .quantization = 0.0},
      {.white = 5e-5, .random_walk = 0.0, .gm_sigma = 3e-6, .gm_correlation_time = T, .quantization = 1e-6}};
  const std::vector<double> ramp = {1e-8, 0.0, 0.0};
  // keep_threshold 0: on a noise-free curve every present term lowers chi2, and
  // must be kept (the default threshold guards noisy estimates: with edf 2-4 at
  // the longest taus this ramp alone would not be significant).
  analysis::AllanFitOptions o;
  o.keep_threshold = 0.0;
  const AllanFit f = analysis::fit_allan(exact_curve(axes, ramp, dt, n), o);
  ASSERT_EQ(f.axes.size(), 3u);
  EXPECT_NEAR(f.correlation_time / T, 1.0, 1e-5);
  auto rel = [](double got, double want) { return want == 0.0 ? got : got / want - 1.0; };
  for (std::size_t a = 0; a < 3; ++a) {
    const analysis::AxisFit& x = f.axes[a];
    EXPECT_NEAR(rel(x.terms.white, axes[a].white), 0.0, 1e-5) << a;
    EXPECT_NEAR(rel(x.terms.gm_sigma, axes[a].gm_sigma), 0.0, 1e-5) << a;
    EXPECT_NEAR(rel(x.terms.random_walk, axes[a].random_walk), 0.0, 1e-4 * (axes[a].random_walk == 0 ? 1e-6 : 1)) << a;
    EXPECT_NEAR(rel(x.terms.quantization, axes[a].quantization), 0.0, 1e-4 * (axes[a].quantization == 0 ? 1e-6 : 1)) << a;
    EXPECT_NEAR(rel(x.ramp, ramp[a]), 0.0, 1e-4 * (ramp[a] == 0 ? 1e-10 : 1)) << a;
    // IEEE B: the Gauss-Markov ADEV peak 0.61736 sigma (docs/CHECK_VALUES.md) over sqrt(2 ln 2 / pi)
    EXPECT_NEAR(x.bias_instability / (0.61736 * axes[a].gm_sigma / std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi)),
                1.0, 1e-5);
    EXPECT_EQ(x.taus_inside, x.taus_used);
    EXPECT_NEAR(x.chi2, 0.0, 1e-6);
  }
  // Dominance: the white noise (axis 1, no quantization) from the first tau;
  // the random walk of axis 1 to the last; the Gauss-Markov part around its peak 1.89 T.
  const analysis::AxisFit& y = f.axes[1];
  EXPECT_DOUBLE_EQ(y.white_range.lo, dt);
  EXPECT_NEAR(y.random_walk_range.hi, static_cast<double>(analysis::octave_cluster_sizes(n).back()) * dt, 1e-6);
  EXPECT_LT(y.gauss_markov_range.lo, 1.89 * T);
  EXPECT_GT(y.gauss_markov_range.hi, 1.89 * T);
  EXPECT_TRUE(y.ramp_range.empty());
  EXPECT_TRUE(y.quantization_range.empty());
}

// ---------------------------------------------------------------- 4 h simulated log

/// Cramer-Rao bound of a rate of white noise N, Gauss-Markov (sigma, T) and
/// random walk K, sampled for `duration` at `rate`, for `axes` independent
/// axes of the same terms sharing T. Whittle approximation: periodogram
/// ordinates at f_k = k / duration are independent, exponential with mean
/// the two-sided PSD S(f) = N^2 + 2 sigma^2 T / (1 + (2 pi f T)^2) + K^2 / (2 pi f)^2
/// (the PSDs of AVAR N^2 / tau, the Gauss-Markov and K^2 tau / 3), so the
/// Fisher information is sum_k grad ln S grad ln S^T over the log-parameters.
struct Crb {
  double N, sigma, K;  // relative 1-sigma of the amplitudes (half that of the log of the squares)
  double log_T;        // 1-sigma of ln T
};
Crb whittle_crb(double N, double sigma, double K, double T, double duration, double rate, int axes) {
  Eigen::Matrix4d I = Eigen::Matrix4d::Zero();  // one axis: ln N^2, ln sigma^2, ln K^2, ln T
  const auto bins = static_cast<std::int64_t>(duration * rate / 2.0);
  for (std::int64_t k = 1; k <= bins; ++k) {
    const double w = 2.0 * std::numbers::pi * static_cast<double>(k) / duration;
    const double wT2 = w * w * T * T;
    const double W = N * N, G = 2.0 * sigma * sigma * T / (1.0 + wT2), R = K * K / (w * w), S = W + G + R;
    const Eigen::Vector4d g(W / S, G / S, R / S, G * (1.0 - wT2) / (1.0 + wT2) / S);
    I.noalias() += g * g.transpose();
  }
  const int p = 3 * axes + 1;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p, p);
  for (int a = 0; a < axes; ++a) {
    const int idx[4] = {3 * a, 3 * a + 1, 3 * a + 2, p - 1};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) J(idx[i], idx[j]) += I(i, j);
  }
  const Eigen::MatrixXd C = J.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  return {0.5 * std::sqrt(C(0, 0)), 0.5 * std::sqrt(C(1, 1)), 0.5 * std::sqrt(C(2, 2)), std::sqrt(C(p - 1, p - 1))};
}

struct Truth {
  const char* name;
  double N, sigma, K;
};

// Checks one triad's fit of a simulated log; returns the share of taus (pooled
// over the axes) whose interval holds the fitted ADEV.
double check_triad(const Truth& t, const Eigen::MatrixXd& adev, const sim::AllanResult& r) {
  const AllanFit f = analysis::fit_allan({r.tau, r.cluster_size, r.samples, adev});
  const Crb crb = whittle_crb(t.N, t.sigma, t.K, kT, static_cast<double>(r.samples) * r.dt, 1.0 / r.dt, 3);
  constexpr double k = 4.5;  // header: about 4 standard deviations of the fit
  std::printf("  %s: T fitted %.1f s (true %.0f s, CRB of ln T %.3f)\n", t.name, f.correlation_time, kT, crb.log_T);
  std::printf("    %-6s %12s %12s %9s | %12s %12s %9s | %12s %12s %9s\n", "axis", "N", "N true", "err", "sigma",
              "sigma true", "err", "K", "K true", "err");
  int inside = 0, used = 0;
  for (int a = 0; a < 3; ++a) {
    const analysis::AxisFit& x = f.axes[static_cast<std::size_t>(a)];
    const double eN = x.terms.white / t.N - 1.0, eS = x.terms.gm_sigma / t.sigma - 1.0, eK = x.terms.random_walk / t.K - 1.0;
    std::printf("    %-6c %12.5g %12.5g %+8.2f%% | %12.5g %12.5g %+8.2f%% | %12.5g %12.5g %+8.2f%%  (inside %d/%d)\n",
                "xyz"[a], x.terms.white, t.N, 100 * eN, x.terms.gm_sigma, t.sigma, 100 * eS, x.terms.random_walk, t.K,
                100 * eK, x.taus_inside, x.taus_used);
    // N as the other terms: within k Cramer-Rao sigmas (0.06% for 4 h at
    // 100 Hz; measured, seed 21: at most 0.11%, 1.9 sigma, over the six axes).
    EXPECT_LT(std::abs(eN), k * crb.N) << t.name << " N, axis " << a << " (CRB " << crb.N << ")";
    EXPECT_LT(std::abs(eS), k * crb.sigma) << t.name << " GM sigma, axis " << a << " (CRB " << crb.sigma << ")";
    EXPECT_LT(std::abs(eK), k * crb.K) << t.name << " K, axis " << a << " (CRB " << crb.K << ")";
    inside += x.taus_inside;
    used += x.taus_used;
  }
  std::printf("    Cramer-Rao 1-sigma: N %.4f%%, sigma %.1f%%, K %.1f%%; bound %.1f x\n", 100 * crb.N, 100 * crb.sigma,
              100 * crb.K, k);
  EXPECT_LT(std::abs(std::log(f.correlation_time / kT)), k * crb.log_T) << t.name << " T";
  return static_cast<double>(inside) / used;
}

TEST(AllanFitSimulated, FourHourStaticLogRecoversTheTerms) {
  // Both triads, T = 100 s, all three terms dominating somewhere (GM bump visible).
  const Truth gyro{"gyro", 0.05 * u::deg_per_sqrt_hour, 1.0 * u::deg_per_hour, 1.0 * u::deg_per_hour / 60.0};
  const Truth accel{"accel", 50.0 * u::ug, 30.0 * u::ug, 60.0 * u::ug / 60.0};  // ug/sqrt(Hz), ug, ug/sqrt(h)
  sim::ImuSpec spec;
  spec.rate_hz = 100.0;
  spec.gyro.noise.setConstant(gyro.N);
  spec.gyro.bias_instability = {Eigen::Vector3d::Constant(gyro.sigma), kT};
  spec.gyro.random_walk.setConstant(gyro.K);
  spec.accel.noise.setConstant(accel.N);
  spec.accel.bias_instability = {Eigen::Vector3d::Constant(accel.sigma), kT};
  spec.accel.random_walk.setConstant(accel.K);
  const sim::AllanResult r = sim::simulate_allan(spec, 4.0 * 3600.0, /*seed=*/21);
  ASSERT_EQ(r.samples, 1'440'000);
  // The criterion: the fitted ADEV inside the data's 95% intervals at
  // >= 90% of the taus (pooled over a triad's axes; offline, 100 logs per triad: >= 93.3%).
  EXPECT_GE(check_triad(gyro, r.gyro_adev, r), 0.9);
  EXPECT_GE(check_triad(accel, r.accel_adev, r), 0.9);
}

// ---------------------------------------------------------------- the command, end to end

struct Written {
  fs::path log;
  std::int64_t samples;
};

// A static 4 h log at 10 Hz from navmc's own IMU model: level at rest (gravity
// and Earth rate), turn-on biases, the three noise terms and gyro quantization.
// CSV, rates in deg/s and g.
Written write_static_log(const fs::path& dir, const sim::ImuSpec& spec) {
  const double dt = 1.0 / spec.rate_hz;
  const std::int64_t n = std::llround(4.0 * 3600.0 * spec.rate_hz);
  sim::ImuSensor imu = sim::make_imu_sensor(spec, /*seed=*/5, /*trial=*/0);
  const nav::ImuIncrement truth = sim::level_at_rest_increment(45.0 * u::deg, 200.0, dt);
  const fs::path path = dir / "static.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "# a static log written by test_allan_fit\ntime [s],gyro_x (deg/s),gyro_y,gyro_z,acc_x (g),acc_y,acc_z\n");
  for (std::int64_t k = 0; k < n; ++k) {
    const nav::ImuIncrement m = imu.measure(truth);
    const Eigen::Vector3d w = m.dtheta_ib_b / dt / u::deg, a = m.dv_ib_b / dt / u::g0;
    std::fprintf(f, "%.3f,%.12e,%.12e,%.12e,%.12e,%.12e,%.12e\n", static_cast<double>(k + 1) * dt, w(0), w(1), w(2),
                 a(0), a(1), a(2));
  }
  std::fclose(f);
  return {path, n};
}

Eigen::MatrixXd read_matrix(const analysis::h5::Group& g, const std::string& name) {
  const analysis::h5::Array a = g.read(name);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(a.shape.at(0)), static_cast<Eigen::Index>(a.shape.at(1)));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = a(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
  return m;
}

// Share of (tau, axis) whose interval [lower, upper] holds the theory of `s`.
double share_inside(const sim::SensorSpec& s, const std::vector<double>& tau, const Eigen::MatrixXd& lower,
                    const Eigen::MatrixXd& upper) {
  const Eigen::MatrixX3d th = sim::theoretical_adev(s, tau);
  int inside = 0, used = 0;
  for (Eigen::Index i = 0; i < th.rows(); ++i)
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(lower(i, a))) continue;
      ++used;
      if (th(i, a) >= lower(i, a) && th(i, a) <= upper(i, a)) ++inside;
    }
  return static_cast<double>(inside) / used;
}

TEST(AllanFitCommand, WrittenYamlLoadsAndItsAllanDeviationMatchesTheLog) {
  const fs::path dir = scratch("end_to_end");
  sim::ImuSpec spec;
  spec.rate_hz = 10.0;
  spec.gyro.bias.value = Eigen::Vector3d(10, -20, 5) * u::deg_per_hour;
  spec.gyro.noise.setConstant(0.05 * u::deg_per_sqrt_hour);
  spec.gyro.bias_instability = {Eigen::Vector3d::Constant(1.0 * u::deg_per_hour), kT};
  spec.gyro.random_walk.setConstant(1.0 * u::deg_per_hour / 60.0);
  spec.gyro.quantization.setConstant(2e-6);  // rad; below the noise of one increment (4.6 urad), so q / (2 tau) holds
  spec.accel.bias.value = Eigen::Vector3d(1, 2, -1) * u::mg;
  spec.accel.noise.setConstant(50.0 * u::ug);
  spec.accel.bias_instability = {Eigen::Vector3d::Constant(30.0 * u::ug), kT};
  spec.accel.random_walk.setConstant(60.0 * u::ug / 60.0);
  const Written log = write_static_log(dir, spec);

  app::AllanFitCommand c;
  c.log = log.log.string();
  c.output = (dir / "static-imu.yaml").string();
  c.gyro_unit = "deg/s";
  c.accel_unit = "g";
  ASSERT_EQ(app::cmd_allan_fit(c), app::kExitOk);
  ASSERT_TRUE(fs::exists(dir / "static-imu.yaml"));
  ASSERT_TRUE(fs::exists(dir / "static-imu.h5"));
  EXPECT_EQ(app::cmd_allan_fit(c), app::kExitBadInput);  // exists, no --force

  // A scenario that includes the written file.
  {
    std::ofstream s(dir / "scenario.yaml");
    s << "include: static-imu.yaml\nduration: 60 s\n"
         "trajectory:\n  start: {latitude: 45 deg, longitude: 7 deg, height: 100 m, heading: 0 deg}\n"
         "gnss: {enabled: false}\n";
  }
  const app::Scenario sc = app::load_scenario((dir / "scenario.yaml").string());
  EXPECT_NEAR(sc.imu.rate_hz, 10.0, 1e-6);

  analysis::h5::File h5 = analysis::h5::File::open_read(dir / "static-imu.h5");
  const analysis::h5::Group& root = h5.root();
  const std::vector<double> tau = root.read("tau").data;
  EXPECT_EQ(root.attr_int64("samples"), log.samples);
  struct Triad {
    const char* name;
    const sim::SensorSpec& loaded;
  };
  for (const Triad& t : {Triad{"gyro", sc.imu.gyro}, Triad{"accel", sc.imu.accel}}) {
    const analysis::h5::Group g = root.open_group(t.name);
    // The loaded values are the fitted ones (6 significant digits in the YAML).
    const std::vector<double> noise = g.attr_doubles("noise"), sigma = g.attr_doubles("gm_sigma"),
                              rw = g.attr_doubles("random_walk"), q = g.attr_doubles("quantization");
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(t.loaded.noise(a), noise[static_cast<std::size_t>(a)], 1e-5 * noise[static_cast<std::size_t>(a)]) << t.name;
      EXPECT_NEAR(t.loaded.bias_instability.sigma(a), sigma[static_cast<std::size_t>(a)], 1e-5 * sigma[static_cast<std::size_t>(a)]) << t.name;
      EXPECT_NEAR(t.loaded.random_walk(a), rw[static_cast<std::size_t>(a)], 1e-5 * rw[static_cast<std::size_t>(a)]) << t.name;
      EXPECT_NEAR(t.loaded.quantization(a), q[static_cast<std::size_t>(a)], 1e-5 * q[static_cast<std::size_t>(a)]) << t.name;
    }
    EXPECT_NEAR(t.loaded.bias_instability.correlation_time, g.attr_double("correlation_time"),
                1e-5 * g.attr_double("correlation_time"));
    // The loaded SensorSpec's own Allan deviation against the log's intervals.
    const double share = share_inside(t.loaded, tau, read_matrix(g, "lower"), read_matrix(g, "upper"));
    std::printf("  %s: loaded model inside the log's 95%% intervals at %.1f%% of the taus\n", t.name, 100 * share);
    EXPECT_GE(share, 0.9) << t.name;
  }
  // The gyro quantization is found and the accelerometers' (absent) is not.
  EXPECT_GT(sc.imu.gyro.quantization.minCoeff(), 0.5e-6);
  EXPECT_LT(sc.imu.accel.quantization.maxCoeff(), 1e-6);

  std::string missing;
  if (!app::find_plot_python(missing).empty()) {
    EXPECT_TRUE(fs::exists(dir / "static-imu_plots" / "allan_gyro.png"));
    EXPECT_TRUE(fs::exists(dir / "static-imu_plots" / "allan_accel.png"));
  }
}

// ---------------------------------------------------------------- the log reader

// The same 100 samples of rates (t, w [rad/s], f [m/s^2]) in three spellings.
struct Sample {
  double t;
  Eigen::Vector3d w, f;
};
std::vector<Sample> samples_for_reader() {
  std::vector<Sample> s;
  sim::Rng rng(3, 0, sim::stream::user + 2);
  for (int k = 0; k < 100; ++k)
    s.push_back({0.01 * (k + 1), Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 1e-3,
                 Eigen::Vector3d(rng.normal(), rng.normal(), -9.8 + rng.normal())});
  return s;
}

void expect_same(const app::ImuLog& a, const app::ImuLog& b, const char* what) {
  ASSERT_EQ(a.samples, b.samples) << what;
  EXPECT_NEAR(a.dt, b.dt, 1e-15) << what;
  for (std::size_t i = 0; i < a.increments.size(); ++i)
    EXPECT_NEAR(a.increments[i], b.increments[i], 1e-11 * std::max(1.0, std::abs(a.increments[i]))) << what << " " << i;
}

TEST(AllanFitLog, CsvWhitespaceAndIncrementsGiveTheSameSiIncrements) {
  const fs::path dir = scratch("reader");
  const std::vector<Sample> s = samples_for_reader();
  {  // CSV, header with units and aliases, comments and a blank line, SI rates
    std::ofstream o(dir / "a.csv");
    o << "# IMU at rest\n\ntime [s], wx (rad/s), wy, wz, fx (m/s^2), fy, fz\n";
    for (const Sample& x : s)
      o << std::setprecision(17) << x.t << ", " << x.w(0) << "," << x.w(1) << "," << x.w(2) << "," << x.f(0) << ","
        << x.f(1) << "," << x.f(2) << "  # sample\n";
  }
  {  // whitespace, no header, accelerometers first, deg/s and g
    std::ofstream o(dir / "b.txt");
    for (const Sample& x : s)
      o << std::setprecision(17) << x.t << "\t" << x.f(0) / u::g0 << " " << x.f(1) / u::g0 << " " << x.f(2) / u::g0
        << "   " << x.w(0) / u::deg << " " << x.w(1) / u::deg << " " << x.w(2) / u::deg << "\n";
  }
  {  // increments in deg and g*s, default role names in the header
    std::ofstream o(dir / "c.csv");
    o << "t,gx,gy,gz,ax,ay,az\n";
    for (const Sample& x : s)
      o << std::setprecision(17) << x.t << "," << x.w(0) * 0.01 / u::deg << "," << x.w(1) * 0.01 / u::deg << ","
        << x.w(2) * 0.01 / u::deg << "," << x.f(0) * 0.01 / u::g0 << "," << x.f(1) * 0.01 / u::g0 << ","
        << x.f(2) * 0.01 / u::g0 << "\n";
  }
  const app::ImuLog a = app::read_imu_log((dir / "a.csv").string(), {});
  const app::ImuLog b = app::read_imu_log((dir / "b.txt").string(), {"1,5,6,7,2,3,4", "deg/s", "g", false});
  const app::ImuLog c = app::read_imu_log((dir / "c.csv").string(), {"", "deg", "g*s", true});
  EXPECT_NEAR(a.dt, 0.01, 1e-12);
  EXPECT_EQ(a.irregular_steps, 0);
  // independent expectation: increment = rate * 0.01 s, in SI
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_NEAR(a.increments[6 * k + 0], s[k].w(0) * 0.01, 1e-15);
    EXPECT_NEAR(a.increments[6 * k + 5], s[k].f(2) * 0.01, 1e-13);
  }
  expect_same(a, b, "whitespace + --columns");
  expect_same(a, c, "increments");
  EXPECT_EQ(b.columns[4], "#2");
  EXPECT_EQ(a.columns[1], "wx (rad/s)");
}

// The message of the ConfigError thrown by f (empty if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const app::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(AllanFitLog, BadInputNamesFileAndLineAndWritesNothing) {
  const fs::path dir = scratch("bad");
  auto write = [&](const char* name, int bad_line, const std::string& bad) {
    std::ofstream o(dir / name);
    o << "t,gx,gy,gz,ax,ay,az\n";
    for (int k = 2; k <= 80; ++k) {
      if (k == bad_line) {
        o << bad << "\n";
        continue;
      }
      o << 0.01 * k << ",0.001,0,0,0,0,-9.8\n";
    }
    return (dir / name).string();
  };
  const std::string number = write("number.csv", 5, "0.05,0.001,abc,0,0,0,-9.8");
  EXPECT_EQ(error_of([&] { (void)app::read_imu_log(number, {}); }).rfind(number + ":5: ", 0), 0u)
      << error_of([&] { (void)app::read_imu_log(number, {}); });
  const std::string fields = write("fields.csv", 7, "0.07,0.001,0,0,0,0");
  EXPECT_EQ(error_of([&] { (void)app::read_imu_log(fields, {}); }).rfind(fields + ":7: ", 0), 0u);
  const std::string time = write("time.csv", 9, "0.07,0.001,0,0,0,0,-9.8");
  EXPECT_EQ(error_of([&] { (void)app::read_imu_log(time, {}); }).rfind(time + ":9: ", 0), 0u);
  const std::string header = (dir / "header.csv").string();
  {
    std::ofstream o(header);
    o << "# comment\ntime,p,q,r,ax,ay,az\n";
  }
  EXPECT_EQ(error_of([&] { (void)app::read_imu_log(header, {}); }).rfind(header + ":2: ", 0), 0u);
  // option errors name the option
  const std::string ok = write("ok.csv", 0, "");
  EXPECT_NE(error_of([&] { (void)app::read_imu_log(ok, {"", "deg/s", "", true}); }).find("--gyro-unit"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)app::read_imu_log(ok, {"t,gx,gy", "", "", false}); }).find("--columns"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)app::read_imu_log(ok, {"1,2,3,4,5,6,9", "", "", false}); }).find("--columns"),
            std::string::npos);

  // The command: exit 2, one line, no output file.
  app::AllanFitCommand c;
  c.log = number;
  c.output = (dir / "out.yaml").string();
  c.quiet = true;
  EXPECT_EQ(app::cmd_allan_fit(c), app::kExitBadInput);
  EXPECT_FALSE(fs::exists(dir / "out.yaml"));
  EXPECT_FALSE(fs::exists(dir / "out.h5"));
}

}  // namespace
}  // namespace navmc
