// Allan variance: the estimator against its definition, the theoretical
// curves against IEEE 952 / docs/CHECK_VALUES.md, and the simulated IMU against
// the theory of each configured term (the acceptance tests).
//
// Tolerances come from the estimator's spread. For n samples and cluster size
// m the overlapping ADEV has about edf equivalent degrees of freedom and a
// relative standard deviation of about 1 / sqrt(2 edf) (Howe, Allan & Barnes
// 1981): white rate noise edf ~ 3n / (2m) (docs/CHECK_VALUES.md: 95% interval
// [0.982, 1.019] at m = 100 for 1 h at 100 Hz), rate random walk edf ~ n / m.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <vector>

#include "analysis/allan/allan.hpp"
#include "nav/core/constants.hpp"
#include "sim/imu/imu_allan.hpp"

namespace navmc::sim {
namespace {

namespace u = nav::units;
using analysis::AllanTerms;

// ---------------------------------------------------------------- theory

TEST(AllanTheory, WhiteNoiseCheckValues) {
  // docs/CHECK_VALUES.md: ARW 0.01 deg/sqrt(h) gives 0.600 deg/h at 1 s, 0.190 at 10 s, 0.060 at 100 s.
  const AllanTerms t{.white = 0.01 * u::deg_per_sqrt_hour};
  EXPECT_NEAR(analysis::theoretical_adev(t, 1.0) / u::deg_per_hour, 0.600, 0.0005);
  EXPECT_NEAR(analysis::theoretical_adev(t, 10.0) / u::deg_per_hour, 0.190, 0.0005);
  EXPECT_NEAR(analysis::theoretical_adev(t, 100.0) / u::deg_per_hour, 0.060, 0.0005);
}

TEST(AllanTheory, GaussMarkovPeak) {
  // docs/CHECK_VALUES.md: peak 0.61736 sigma_b at tau = 1.89262 T. Golden-section search.
  const double T = 100.0;
  auto f = [&](double tau) { return std::sqrt(analysis::avar_gauss_markov(1.0, T, tau)); };
  double a = 50, b = 500;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (f(c) > f(d)) {
      b = d;  // the maximum lies in [a, d]
    } else {
      a = c;
    }
  }
  const double tau_peak = 0.5 * (a + b);
  EXPECT_NEAR(tau_peak / T, 1.89262, 5e-5);
  EXPECT_NEAR(f(tau_peak), 0.61736, 5e-6);
}

TEST(AllanTheory, GaussMarkovLimits) {
  // tau << T: a random walk of K^2 = 2 sigma^2 / T; tau >> T: white noise of
  // N^2 = 2 sigma^2 T. The series and closed-form branches meet at x = 1e-2.
  const double s = 2.0, T = 50.0;
  EXPECT_NEAR(analysis::avar_gauss_markov(s, T, 1e-4 * T) / analysis::avar_random_walk(std::sqrt(2 * s * s / T), 1e-4 * T),
              1.0, 1e-3);
  EXPECT_NEAR(analysis::avar_gauss_markov(s, T, 1e4 * T) / analysis::avar_white(std::sqrt(2 * s * s * T), 1e4 * T), 1.0,
              1e-3);
  EXPECT_NEAR(analysis::avar_gauss_markov(s, T, 0.999999e-2 * T) / analysis::avar_gauss_markov(s, T, 1.000001e-2 * T), 1.0,
              1e-5);
}

TEST(AllanTheory, QuantizationAndRandomWalk) {
  EXPECT_DOUBLE_EQ(std::sqrt(analysis::avar_quantization(2e-6, 0.5)), 2e-6 / (2 * 0.5));
  EXPECT_DOUBLE_EQ(std::sqrt(analysis::avar_random_walk(3e-6, 3.0)), 3e-6);  // K at tau = 3 s
}

// ---------------------------------------------------------------- estimator

TEST(AllanEstimator, OctaveClusterSizes) {
  // m = 1, 2, 4, ... while n - 2m + 1 >= 2
  EXPECT_EQ(analysis::octave_cluster_sizes(100), (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32}));
  EXPECT_EQ(analysis::octave_cluster_sizes(129), (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32, 64}));
  EXPECT_EQ(analysis::octave_cluster_sizes(128), (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32}));
  const auto tau = analysis::octave_taus(0.01, 100);
  EXPECT_DOUBLE_EQ(tau.back(), 0.32);
}

// The textbook definition: averages of m rate samples starting at every k,
// half the mean square of the difference of adjacent averages.
double adev_by_definition(const std::vector<double>& y, std::int64_t m) {
  const auto n = static_cast<std::int64_t>(y.size());
  double s = 0;
  std::int64_t count = 0;
  for (std::int64_t k = 0; k + 2 * m <= n; ++k) {
    double a = 0, b = 0;
    for (std::int64_t i = 0; i < m; ++i) a += y[static_cast<std::size_t>(k + i)], b += y[static_cast<std::size_t>(k + m + i)];
    const double d = (b - a) / static_cast<double>(m);
    s += d * d;
    ++count;
  }
  return std::sqrt(0.5 * s / static_cast<double>(count));
}

std::vector<double> test_series(std::int64_t n) {
  Rng r(1, 0, stream::user);
  std::vector<double> x(static_cast<std::size_t>(n));
  double walk = 0;
  for (auto& v : x) {
    walk += 0.1 * r.normal();
    v = r.normal() + walk + 0.3;  // white + random walk + a constant
  }
  return x;
}

TEST(AllanEstimator, CumulativeSumFormEqualsTheDefinition) {
  const std::vector<double> y = test_series(1000);
  const double dt = 0.01;
  std::vector<double> inc(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) inc[k] = y[k] * dt;
  const std::vector<double> theta = analysis::cumulative_sum(inc);
  for (const std::int64_t m : {1, 3, 7, 50, 333, 499}) {
    const double fast = analysis::overlapping_adev(theta.data(), 1000, dt, m);
    EXPECT_NEAR(fast / adev_by_definition(y, m), 1.0, 1e-10) << "m = " << m;
    EXPECT_EQ(analysis::overlapping_terms(1000, m), 1000 - 2 * m + 1);
  }
  EXPECT_TRUE(std::isnan(analysis::overlapping_adev(theta.data(), 1000, dt, 501)));
}

TEST(AllanEstimator, AccumulatorStoredStreamedAndStrided) {
  const std::int64_t n = 5000;
  const double dt = 0.01;
  const std::vector<double> y = test_series(n);
  std::vector<double> inc(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) inc[k] = y[k] * dt;
  const std::vector<double> theta = analysis::cumulative_sum(inc);
  const std::vector<std::int64_t> m = {1, 2, 5, 64, 1000, 1024, 2048};
  // Whole series kept: the full estimator.
  {
    analysis::AllanAccumulator acc(n, 2, m);
    for (std::int64_t k = 0; k < n; ++k) {
      const double two[2] = {inc[static_cast<std::size_t>(k)], -2 * inc[static_cast<std::size_t>(k)]};
      acc.add(two);
    }
    EXPECT_EQ(acc.stride(), 1);
    const Eigen::MatrixXd a = acc.adev(dt);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double ref = analysis::overlapping_adev(theta.data(), n, dt, m[i]);
      EXPECT_NEAR(a(static_cast<Eigen::Index>(i), 0) / ref, 1.0, 1e-12);
      EXPECT_NEAR(a(static_cast<Eigen::Index>(i), 1) / ref, 2.0, 1e-12);
    }
  }
  // Bounded memory: stride 16; m < 1024 streamed (exact), m >= 1024 strided.
  {
    analysis::AllanAccumulator acc(n, 1, m, 600);
    for (std::int64_t k = 0; k < n; ++k) acc.add(&inc[static_cast<std::size_t>(k)]);
    EXPECT_EQ(acc.stride(), 16);
    EXPECT_EQ(acc.cluster_sizes(), m);  // all are multiples of 16 or streamed
    const Eigen::MatrixXd a = acc.adev(dt);
    std::vector<double> every16;
    for (std::size_t j = 0; j < theta.size(); j += 16) every16.push_back(theta[j]);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double ref = m[i] < 1024 ? analysis::overlapping_adev(theta.data(), n, dt, m[i])
                                     : analysis::overlapping_adev(every16.data(), n, dt, m[i], 16);
      EXPECT_NEAR(a(static_cast<Eigen::Index>(i), 0) / ref, 1.0, 1e-10) << "m = " << m[i];
    }
    EXPECT_EQ(acc.terms()[0], n - 1);
    EXPECT_EQ(acc.terms()[6], (n / 16) - 2 * (2048 / 16) + 1);
  }
}

// ---------------------------------------------------------------- simulated IMU

double adev_at(const AllanResult& r, const Eigen::MatrixX3d& a, double tau, int axis) {
  for (std::size_t i = 0; i < r.tau.size(); ++i)
    if (std::abs(r.tau[i] - tau) < 1e-9) return a(static_cast<Eigen::Index>(i), axis);
  ADD_FAILURE() << "tau " << tau << " not evaluated";
  return NAN;
}

TEST(AllanImu, AngleAndVelocityRandomWalkReadAtOneSecond) {
  // Issue: ARW read at tau = 1 s matches the configured value within 3%.
  // 3 h at 100 Hz, m = 100: edf ~ 1.6e4, relative sd 0.56%, so 3% is 5.3 sd.
  ImuSpec spec;
  spec.rate_hz = 100;
  spec.gyro.noise = Vector3d(0.01, 0.15, 1.0) * u::deg_per_sqrt_hour;
  spec.accel.noise = Vector3d(20, 100, 1000) * u::ug;  // ug/sqrt(Hz)
  AllanOptions o;
  o.duration_s = 3 * u::hour;
  o.seed = 12;
  o.taus = {0.01, 1.0};
  const AllanResult r = simulate_allan(spec, o);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(adev_at(r, r.gyro_adev, 1.0, a) * std::sqrt(1.0) / spec.gyro.noise(a), 1.0, 0.03) << a;
    EXPECT_NEAR(adev_at(r, r.accel_adev, 1.0, a) / spec.accel.noise(a), 1.0, 0.03) << a;
    EXPECT_NEAR(adev_at(r, r.gyro_theory, 1.0, a), spec.gyro.noise(a), 1e-15);
  }
}

TEST(AllanImu, RateRandomWalkSlopeAndKAtThreeSeconds) {
  // Issue: rate random walk shows its +1/2 slope and its K at tau = 3 s within 10%.
  // edf ~ n/m: at m = 300 relative sd 1.2% (10% = 8 sd); slope from m = 64 to
  // m = 4096: sd ~ 0.045 / ln 64 = 0.011, bound 0.05.
  ImuSpec spec;
  spec.rate_hz = 100;
  spec.gyro.random_walk = Vector3d(1e-6, 3e-6, 1e-5);  // [rad/s/sqrt(s)]
  spec.accel.random_walk = Vector3d(1e-5, 3e-5, 1e-4);  // [m/s^2/sqrt(s)]
  AllanOptions o;
  o.duration_s = 3 * u::hour;
  o.seed = 13;
  o.taus = {0.64, 3.0, 40.96};
  const AllanResult r = simulate_allan(spec, o);
  for (int a = 0; a < 3; ++a) {
    for (const auto* pair : {&r.gyro_adev, &r.accel_adev}) {
      const Eigen::MatrixX3d& adev = *pair;
      const double K = pair == &r.gyro_adev ? spec.gyro.random_walk(a) : spec.accel.random_walk(a);
      EXPECT_NEAR(adev_at(r, adev, 3.0, a) / K, 1.0, 0.10) << "axis " << a;  // K sqrt(3/3)
      const double slope = std::log(adev_at(r, adev, 40.96, a) / adev_at(r, adev, 0.64, a)) / std::log(64.0);
      EXPECT_NEAR(slope, 0.5, 0.05) << "axis " << a;
    }
  }
}

TEST(AllanImu, GaussMarkovMatchesTheExactFormAroundItsPeak) {
  // Issue: a Gauss-Markov bias alone matches the exact GM Allan variance
  // within 10% around its peak (tau = 1.89 T). T = 1 s / 2 s so that 3 h hold
  // ~5000 peak-size clusters: relative sd ~1-2% (10% > 5 sd). The sampled
  // (start-of-interval) process differs from the continuous form by < 1e-4 here.
  ImuSpec spec;
  spec.rate_hz = 100;
  spec.gyro.bias_instability = {Vector3d(1e-4, 2e-4, 5e-5), 1.0};
  spec.accel.bias_instability = {Vector3d(1e-3, 2e-3, 5e-4), 2.0};
  const AllanResult r = simulate_allan(spec, 3 * u::hour, 14);
  int checked = 0;
  for (std::size_t i = 0; i < r.tau.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double tg = r.tau[i] / 1.0, ta = r.tau[i] / 2.0;
      if (tg >= 0.5 && tg <= 6.0) {
        const double exact = std::sqrt(analysis::avar_gauss_markov(spec.gyro.bias_instability.sigma(a), 1.0, r.tau[i]));
        EXPECT_NEAR(r.gyro_adev(static_cast<Eigen::Index>(i), a) / exact, 1.0, 0.10) << "tau " << r.tau[i];
        ++checked;
      }
      if (ta >= 0.5 && ta <= 6.0) {
        const double exact = std::sqrt(analysis::avar_gauss_markov(spec.accel.bias_instability.sigma(a), 2.0, r.tau[i]));
        EXPECT_NEAR(r.accel_adev(static_cast<Eigen::Index>(i), a) / exact, 1.0, 0.10) << "tau " << r.tau[i];
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 2 * 3 * 4);  // 4 octave taus per sensor around the peak
}

TEST(AllanImu, QuantizationWithResidualCarryIsQOverTwoTau) {
  // With white noise of one step per increment the carried residuals are
  // independent and uniform (the distribution of N(0, q^2) mod q is uniform to
  // 3e-9), so AVAR = N^2/tau + q^2/(4 tau^2). At m = 1 the quantization adds
  // 25% to the variance (white alone would be 11% low in ADEV); the estimator's
  // relative sd at m <= 4 over 1 h is <= 0.3%, bound 1.5%. The IEEE form with
  // Q = q (sqrt(3) q / tau) would be 3.6 times too large.
  ImuSpec spec;
  spec.rate_hz = 100;
  const double dt = 0.01, q_g = 2e-6, q_a = 1e-4;
  spec.gyro.quantization = Vector3d::Constant(q_g);
  spec.gyro.noise = Vector3d::Constant(q_g / std::sqrt(dt));
  spec.accel.quantization = Vector3d::Constant(q_a);
  spec.accel.noise = Vector3d::Constant(2 * q_a / std::sqrt(dt));
  AllanOptions o;
  o.duration_s = 1 * u::hour;
  o.seed = 15;
  o.taus = {0.01, 0.02, 0.04};
  const AllanResult r = simulate_allan(spec, o);
  for (std::size_t i = 0; i < r.tau.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const auto row = static_cast<Eigen::Index>(i);
      EXPECT_NEAR(r.gyro_adev(row, a) / r.gyro_theory(row, a), 1.0, 0.015) << "tau " << r.tau[i];
      EXPECT_NEAR(r.accel_adev(row, a) / r.accel_theory(row, a), 1.0, 0.015) << "tau " << r.tau[i];
    }
  }
  // the quantization term is visible: white noise alone is excluded at m = 1
  EXPECT_GT(r.gyro_adev(0, 0) / (spec.gyro.noise(0) / std::sqrt(dt)), 1.08);
}

TEST(AllanImu, AllTermsTogetherFollowTheRootSumSquare) {
  // White + Gauss-Markov + random walk + quantization (residuals independent),
  // 3 h at 100 Hz, tau <= 5.12 s (edf >= ~2000, relative sd <= 1.6%), bound 8%.
  ImuSpec spec;
  spec.rate_hz = 100;
  spec.gyro.noise = Vector3d::Constant(0.05 * u::deg_per_sqrt_hour);  // 1.45e-5 rad/sqrt(s)
  spec.gyro.quantization = Vector3d::Constant(1e-6);
  spec.gyro.bias_instability = {Vector3d::Constant(3 * u::deg_per_hour), 2.0};
  spec.gyro.random_walk = Vector3d::Constant(5e-6);
  spec.gyro.bias = {Vector3d::Constant(100 * u::deg_per_hour), Vector3d::Constant(1e-3)};  // no effect on ADEV
  spec.gyro.scale_factor.sigma = Vector3d::Constant(1e-3);
  spec.accel.noise = Vector3d::Constant(100 * u::ug);
  spec.accel.quantization = Vector3d::Constant(1e-5);
  spec.accel.bias_instability = {Vector3d::Constant(50 * u::ug), 1.0};
  spec.accel.random_walk = Vector3d::Constant(2e-5);
  spec.accel.bias.sigma = Vector3d::Constant(10 * u::mg);
  AllanOptions o;
  o.duration_s = 3 * u::hour;
  o.seed = 16;
  o.truth = level_at_rest_increment(45 * u::deg, 0, 0.01);  // at rest on the Earth
  const AllanResult r = simulate_allan(spec, o);
  int checked = 0;
  for (std::size_t i = 0; i < r.tau.size() && r.tau[i] <= 5.13; ++i) {
    for (int a = 0; a < 3; ++a) {
      const auto row = static_cast<Eigen::Index>(i);
      EXPECT_NEAR(r.gyro_adev(row, a) / r.gyro_theory(row, a), 1.0, 0.08) << "tau " << r.tau[i];
      EXPECT_NEAR(r.accel_adev(row, a) / r.accel_theory(row, a), 1.0, 0.08) << "tau " << r.tau[i];
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10 * 3);
  EXPECT_EQ(r.saturated_samples, 0);
}

TEST(AllanImu, ThreeHoursAt100HzRunsInSeconds) {
  ImuSpec spec;  // every in-run term on, as a preset would have
  spec.rate_hz = 100;
  for (SensorSpec* s : {static_cast<SensorSpec*>(&spec.accel), static_cast<SensorSpec*>(&spec.gyro)}) {
    s->noise = Vector3d::Constant(1e-4);
    s->bias_instability = {Vector3d::Constant(1e-5), 100.0};
    s->random_walk = Vector3d::Constant(1e-7);
    s->quantization = Vector3d::Constant(1e-6);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const AllanResult r = simulate_allan(spec, 3 * u::hour, 1);
  const double s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;  // processor time
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("simulate_allan, 3 h at 100 Hz (%lld samples, %zu taus): %.2f s CPU, %.2f s wall\n",
              static_cast<long long>(r.samples), r.tau.size(), s, wall);
  EXPECT_EQ(r.samples, 1080000);
  EXPECT_EQ(r.tau.size(), 20u);  // m = 1 ... 2^19 (2^19 <= (n - 1) / 2 < 2^20)
  // Processor time, not wall: a guard against a pathological slowdown (about
  // 0.3 s in Release), wide enough for ASan + UBSan; the speed itself is
  // reported by `navmc bench`, not asserted here.
  EXPECT_LT(s, 60.0);
  // Same seed and trial, same numbers; another trial, other numbers.
  const AllanResult again = simulate_allan(spec, 600.0, 1, 3), other = simulate_allan(spec, 600.0, 1, 4);
  EXPECT_EQ(again.gyro_adev, simulate_allan(spec, 600.0, 1, 3).gyro_adev);
  EXPECT_NE(again.gyro_adev, other.gyro_adev);
}

}  // namespace
}  // namespace navmc::sim
