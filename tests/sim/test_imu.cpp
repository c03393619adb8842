// IMU error model, seed (4) / Groves (4.18)-(4.19): each deterministic term
// alone changes the increments by exactly that term applied to the true
// motion; per-trial draws have the configured mean and sigma; the in-run
// processes have their exact discrete statistics; quantization, saturation,
// stream separation, thread independence and no heap allocation per step.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <new>
#include <vector>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/imu/imu_model.hpp"

// ---- heap-allocation counter for the whole test binary (counts only while armed)
namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace
// GCC 12 flags the malloc/free pairing of a replaced operator new/delete as a
// mismatch when it inlines the standard allocator; the pairing is correct.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace navmc::sim {
namespace {

using nav::ImuIncrement;
namespace u = nav::units;

// A true interval with motion on every axis (any values would do).
ImuIncrement moving_truth() {
  ImuIncrement t;
  t.dtheta_ib_b = Vector3d(0.012, -0.021, 0.0047);  // [rad] over dt
  t.dv_ib_b = Vector3d(0.093, -0.011, -0.0981);     // [m/s]
  return t;
}

constexpr double kDt = 0.01;

// Runs one sample of an IMU whose only error is set by `set`.
ImuIncrement one_sample(void (*set)(ImuSpec&), const ImuIncrement& truth) {
  ImuSpec spec;
  spec.rate_hz = 1.0 / kDt;
  set(spec);
  ImuSensor imu = make_imu_sensor(spec, 7, 0);
  return imu.measure(truth);
}

void expect_vec_eq(const Vector3d& got, const Vector3d& want, double scale, const char* what) {
  // exact up to the rounding of one addition and one product per element
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got(i), want(i), 4e-16 * scale) << what << " axis " << i;
}

TEST(ImuEq4, IdealImuReturnsTruth) {
  const ImuIncrement t = moving_truth();
  const ImuIncrement m = one_sample([](ImuSpec&) {}, t);
  EXPECT_EQ(m.dv_ib_b, t.dv_ib_b);
  EXPECT_EQ(m.dtheta_ib_b, t.dtheta_ib_b);
}

TEST(ImuEq4, AccelBiasAlone) {
  const ImuIncrement t = moving_truth();
  const ImuIncrement m = one_sample([](ImuSpec& s) { s.accel.bias.value = Vector3d(1e-3, -2e-3, 5e-4); }, t);
  expect_vec_eq(m.dv_ib_b - t.dv_ib_b, Vector3d(1e-3, -2e-3, 5e-4) * kDt, 0.1, "dv");
  EXPECT_EQ(m.dtheta_ib_b, t.dtheta_ib_b);
}

TEST(ImuEq4, GyroBiasAlone) {
  const ImuIncrement t = moving_truth();
  const ImuIncrement m = one_sample([](ImuSpec& s) { s.gyro.bias.value = Vector3d(0, 10 * u::deg_per_hour, 0); }, t);
  expect_vec_eq(m.dtheta_ib_b - t.dtheta_ib_b, Vector3d(0, 10 * u::deg_per_hour * kDt, 0), 0.03, "dtheta");
  EXPECT_EQ(m.dv_ib_b, t.dv_ib_b);
}

TEST(ImuEq4, OneAccelScaleFactor) {
  const ImuIncrement t = moving_truth();
  const ImuIncrement m = one_sample([](ImuSpec& s) { s.accel.scale_factor.value = Vector3d(0, 500e-6, 0); }, t);
  expect_vec_eq(m.dv_ib_b - t.dv_ib_b, Vector3d(0, 500e-6 * t.dv_ib_b.y(), 0), 0.1, "dv");
  EXPECT_EQ(m.dtheta_ib_b, t.dtheta_ib_b);
}

TEST(ImuEq4, OneGyroScaleFactor) {
  const ImuIncrement t = moving_truth();
  const ImuIncrement m = one_sample([](ImuSpec& s) { s.gyro.scale_factor.value = Vector3d(0, 0, -300e-6); }, t);
  expect_vec_eq(m.dtheta_ib_b - t.dtheta_ib_b, Vector3d(0, 0, -300e-6 * t.dtheta_ib_b.z()), 0.03, "dtheta");
  EXPECT_EQ(m.dv_ib_b, t.dv_ib_b);
}

TEST(ImuEq4, OneAccelCrossCoupling) {
  // M_a(x, z): the x accelerometer senses part of the z specific force.
  const ImuIncrement t = moving_truth();
  const ImuIncrement m = one_sample([](ImuSpec& s) { s.accel.cross_coupling.value(0, 2) = 1e-3; }, t);
  expect_vec_eq(m.dv_ib_b - t.dv_ib_b, Vector3d(1e-3 * t.dv_ib_b.z(), 0, 0), 0.1, "dv");
  EXPECT_EQ(m.dtheta_ib_b, t.dtheta_ib_b);
}

TEST(ImuEq4, OneGyroCrossCoupling) {
  const ImuIncrement t = moving_truth();
  const ImuIncrement m = one_sample([](ImuSpec& s) { s.gyro.cross_coupling.value(2, 1) = -2e-4; }, t);
  expect_vec_eq(m.dtheta_ib_b - t.dtheta_ib_b, Vector3d(0, 0, -2e-4 * t.dtheta_ib_b.y()), 0.03, "dtheta");
  EXPECT_EQ(m.dv_ib_b, t.dv_ib_b);
}

TEST(ImuEq4, GDependentGyroBiasAlone) {
  // G_g(y, x): the y gyro senses the x specific force: dtheta_y += G dv_x.
  const double G = 1.9 * u::deg_per_hour / u::g0;  // 1.9 deg/h/g [rad/s per m/s^2]
  const ImuIncrement t = moving_truth();
  ImuSpec spec;
  spec.rate_hz = 100;
  spec.gyro.g_sensitivity.value(1, 0) = G;
  ImuSensor imu = make_imu_sensor(spec, 7, 0);
  const ImuIncrement m = imu.measure(t);
  expect_vec_eq(m.dtheta_ib_b - t.dtheta_ib_b, Vector3d(0, G * t.dv_ib_b.x(), 0), 0.03, "dtheta");
  EXPECT_EQ(m.dv_ib_b, t.dv_ib_b);
}

TEST(ImuEq4, PureFunctionMatchesTheFormula) {
  // All deterministic terms at once through apply_error_model: the sum of the parts.
  const ImuIncrement t = moving_truth();
  const Vector3d b_a(1e-3, 2e-3, -3e-3), b_g(1e-5, -2e-5, 3e-5);
  Matrix3d M_a, M_g, G_g;
  M_a << 1e-4, 2e-4, -3e-4, 4e-4, -5e-4, 6e-4, 7e-4, 8e-4, -9e-4;
  M_g << -1e-4, 2e-5, 3e-5, 0, 4e-4, -5e-5, 0, 0, 6e-4;
  G_g << 1e-6, 0, 2e-6, 0, -3e-6, 0, 4e-6, 0, 5e-6;
  const ImuIncrement m = apply_error_model(t, b_a, b_g, M_a, M_g, G_g, kDt);
  for (int i = 0; i < 3; ++i) {
    double dv = b_a(i) * kDt + t.dv_ib_b(i), dth = b_g(i) * kDt + t.dtheta_ib_b(i);
    for (int j = 0; j < 3; ++j) {
      dv += M_a(i, j) * t.dv_ib_b(j);
      dth += M_g(i, j) * t.dtheta_ib_b(j) + G_g(i, j) * t.dv_ib_b(j);
    }
    EXPECT_NEAR(m.dv_ib_b(i), dv, 1e-17);
    EXPECT_NEAR(m.dtheta_ib_b(i), dth, 1e-17);
  }
}

TEST(ImuEq4, BiasOverAnIntervalIsItsValueAtTheStart) {
  // Gauss-Markov + random walk, nothing else: the output of each interval is
  // (bias before the call) dt, and the states then step.
  ImuSpec spec;
  spec.rate_hz = 100;
  spec.gyro.bias_instability = {Vector3d::Constant(1e-4), 10.0};
  spec.gyro.random_walk = Vector3d::Constant(1e-5);
  spec.accel.bias_instability = {Vector3d::Constant(1e-3), 5.0};
  ImuSensor imu = make_imu_sensor(spec, 3, 1);
  for (int k = 0; k < 100; ++k) {
    const Vector3d bg = imu.gyro_bias(), ba = imu.accel_bias();
    const ImuIncrement m = imu.measure(ImuIncrement{});
    EXPECT_EQ(m.dtheta_ib_b, bg * kDt);
    EXPECT_EQ(m.dv_ib_b, ba * kDt);
  }
}

// ---------------------------------------------------------------- per-trial draws

TEST(ImuDraws, TurnOnTermsHaveConfiguredMeanAndSigmaOver10000Trials) {
  ImuSpec spec;
  spec.accel.bias = {Vector3d(100, 200, 300) * u::ug, Vector3d(0, 50, 0) * u::ug};
  spec.gyro.bias = {Vector3d(1, 2, 3) * u::deg_per_hour, Vector3d(-5, 0, 0) * u::deg_per_hour};
  spec.accel.scale_factor = {Vector3d(100, 300, 1000) * 1e-6, Vector3d(0, 0, 200e-6)};
  spec.gyro.scale_factor = {Vector3d(50, 500, 20) * 1e-6, Vector3d::Zero()};
  spec.accel.cross_coupling.sigma = Matrix3d::Constant(1e-4);
  spec.accel.cross_coupling.sigma.diagonal().setZero();
  spec.gyro.cross_coupling.sigma = Matrix3d::Constant(3e-4);
  spec.gyro.cross_coupling.sigma.diagonal().setZero();
  spec.gyro.g_sensitivity.sigma = Matrix3d::Constant(1e-7);
  spec.gyro.bias_instability = {Vector3d::Constant(0.1 * u::deg_per_hour), 100.0};

  const int N = 10000;
  // columns: b_a(3), b_g(3), s_a(3), s_g(3), off-diag M_a(6), M_g(6), G_g(9), gm_g(3)
  constexpr int Q = 36;
  std::vector<std::array<double, Q>> v(N);
  for (int k = 0; k < N; ++k) {
    Rng rng(99, static_cast<std::uint64_t>(k), stream::imu_turn_on);
    const ImuErrors e = draw_imu_errors(spec, rng);
    auto& r = v[static_cast<std::size_t>(k)];
    int j = 0;
    for (int i = 0; i < 3; ++i) r[j++] = e.b_a(i);
    for (int i = 0; i < 3; ++i) r[j++] = e.b_g(i);
    for (int i = 0; i < 3; ++i) r[j++] = e.M_a(i, i);
    for (int i = 0; i < 3; ++i) r[j++] = e.M_g(i, i);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) r[j++] = e.M_a(a, b);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) r[j++] = e.M_g(a, b);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r[j++] = e.G_g(a, b);
    for (int i = 0; i < 3; ++i) r[j++] = e.b_g_gm0(i);
  }
  std::array<double, Q> want_mean{}, want_sigma{};
  {
    int j = 0;
    for (int i = 0; i < 3; ++i) want_mean[j] = spec.accel.bias.value(i), want_sigma[j++] = spec.accel.bias.sigma(i);
    for (int i = 0; i < 3; ++i) want_mean[j] = spec.gyro.bias.value(i), want_sigma[j++] = spec.gyro.bias.sigma(i);
    for (int i = 0; i < 3; ++i)
      want_mean[j] = spec.accel.scale_factor.value(i), want_sigma[j++] = spec.accel.scale_factor.sigma(i);
    for (int i = 0; i < 3; ++i)
      want_mean[j] = spec.gyro.scale_factor.value(i), want_sigma[j++] = spec.gyro.scale_factor.sigma(i);
    for (int i = 0; i < 6; ++i) want_sigma[j++] = 1e-4;
    for (int i = 0; i < 6; ++i) want_sigma[j++] = 3e-4;
    for (int i = 0; i < 9; ++i) want_sigma[j++] = 1e-7;
    for (int i = 0; i < 3; ++i) want_sigma[j++] = 0.1 * u::deg_per_hour;
  }
  for (int q = 0; q < Q; ++q) {
    double s = 0, s2 = 0;
    for (const auto& r : v) s += r[static_cast<std::size_t>(q)];
    const double mean = s / N;
    for (const auto& r : v) s2 += (r[static_cast<std::size_t>(q)] - mean) * (r[static_cast<std::size_t>(q)] - mean);
    const double sd = std::sqrt(s2 / (N - 1));
    const double sigma = want_sigma[static_cast<std::size_t>(q)];
    // mean: within 4.5 sigma / sqrt(N) of the value (false alarm 7e-6 per quantity)
    EXPECT_NEAR(mean, want_mean[static_cast<std::size_t>(q)], 4.5 * sigma / std::sqrt(N)) << "quantity " << q;
    // sigma: within 3% (the bound) = 4.2 standard errors of the sample
    // standard deviation, 1/sqrt(2(N-1)) = 0.71% (false alarm 3e-5 per quantity)
    EXPECT_NEAR(sd / sigma, 1.0, 0.03) << "quantity " << q;
  }
  // Different terms are independent: correlation of b_a.x with b_g.x and with s_a.x.
  auto corr = [&](int a, int b) {
    double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
    for (const auto& r : v) {
      sa += r[static_cast<std::size_t>(a)];
      sb += r[static_cast<std::size_t>(b)];
    }
    sa /= N, sb /= N;
    for (const auto& r : v) {
      const double x = r[static_cast<std::size_t>(a)] - sa, y = r[static_cast<std::size_t>(b)] - sb;
      sab += x * y, saa += x * x, sbb += y * y;
    }
    return sab / std::sqrt(saa * sbb);
  };
  EXPECT_NEAR(corr(0, 3), 0.0, 4.5 / std::sqrt(N));
  EXPECT_NEAR(corr(0, 6), 0.0, 4.5 / std::sqrt(N));
}

TEST(ImuDraws, LayoutDoesNotDependOnWhichSigmasAreSet) {
  // Turning on a scale-factor sigma does not change the trial's biases.
  ImuSpec a;
  a.accel.bias.sigma = Vector3d::Constant(1e-3);
  ImuSpec b = a;
  b.gyro.scale_factor.sigma = Vector3d::Constant(1e-3);
  b.gyro.g_sensitivity.sigma = Matrix3d::Constant(1e-6);
  Rng ra(4, 12, stream::imu_turn_on), rb(4, 12, stream::imu_turn_on);
  EXPECT_EQ(draw_imu_errors(a, ra).b_a, draw_imu_errors(b, rb).b_a);
  EXPECT_EQ(ra.words_used(), rb.words_used());
}

TEST(ImuDraws, InRunTermsUseSeparateStreams) {
  // Switching the Gauss-Markov term on leaves the white noise of every sample unchanged.
  ImuSpec a;
  a.gyro.noise = Vector3d::Constant(0.01 * u::deg_per_sqrt_hour);
  ImuSpec b = a;
  b.accel.bias_instability = {Vector3d::Constant(1e-3), 100.0};
  b.gyro.random_walk = Vector3d::Constant(1e-6);
  ImuSensor ia = make_imu_sensor(a, 1, 5), ib = make_imu_sensor(b, 1, 5);
  for (int k = 0; k < 1000; ++k) {
    const Vector3d ga = ia.measure(ImuIncrement{}).dtheta_ib_b;
    const Vector3d bias = ib.gyro_bias();
    const Vector3d gb = ib.measure(ImuIncrement{}).dtheta_ib_b;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(gb(i) - bias(i) * kDt, ga(i), 1e-20);
  }
}

// ---------------------------------------------------------------- in-run statistics

TEST(ImuInRun, WhiteNoiseIncrementSigmaIsRootPsdTimesSqrtDt) {
  ImuSpec spec;
  spec.rate_hz = 200;
  spec.gyro.noise = Vector3d(0.01, 0.1, 1.0) * u::deg_per_sqrt_hour;
  spec.accel.noise = Vector3d(20, 100, 1000) * u::ug;  // ug/sqrt(Hz) = ug * sqrt(s)
  ImuSensor imu = make_imu_sensor(spec, 21, 0);
  const int n = 200000;
  Vector3d s2g = Vector3d::Zero(), s2a = Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const ImuIncrement m = imu.measure(ImuIncrement{});
    s2g += m.dtheta_ib_b.cwiseAbs2();
    s2a += m.dv_ib_b.cwiseAbs2();
  }
  const double dt = 1.0 / spec.rate_hz;
  for (int i = 0; i < 3; ++i) {
    // sample sigma (known zero mean): relative standard error 1/sqrt(2n) = 0.16%; 5 sigma
    EXPECT_NEAR(std::sqrt(s2g(i) / n) / (spec.gyro.noise(i) * std::sqrt(dt)), 1.0, 5 / std::sqrt(2.0 * n));
    EXPECT_NEAR(std::sqrt(s2a(i) / n) / (spec.accel.noise(i) * std::sqrt(dt)), 1.0, 5 / std::sqrt(2.0 * n));
  }
}

TEST(ImuInRun, GaussMarkovIsStationaryWithExponentialCorrelation) {
  // Exact recursion: variance sigma^2 at every step (drawn stationary at the
  // start), correlation e^-1 after one correlation time. 4000 trials x 3 axes.
  ImuSpec spec;
  spec.rate_hz = 10;
  const double sigma = 0.5 * u::deg_per_hour, T = 50.0;
  spec.gyro.bias_instability = {Vector3d::Constant(sigma), T};
  const int trials = 4000, steps = 500;  // 500 steps = T
  double v0 = 0, v1 = 0, c01 = 0;
  for (int k = 0; k < trials; ++k) {
    ImuSensor imu = make_imu_sensor(spec, 8, static_cast<std::uint64_t>(k));
    const Vector3d b0 = imu.gyro_bias();
    for (int s = 0; s < steps; ++s) imu.measure(ImuIncrement{});
    const Vector3d b1 = imu.gyro_bias();
    v0 += b0.squaredNorm(), v1 += b1.squaredNorm(), c01 += b0.dot(b1);
  }
  const double n = 3.0 * trials;
  // variance: relative standard error sqrt(2/n) = 1.3%; 4.5 sigma
  EXPECT_NEAR(v0 / n / (sigma * sigma), 1.0, 4.5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(v1 / n / (sigma * sigma), 1.0, 4.5 * std::sqrt(2.0 / n));
  // correlation: standard error ~ (1 - rho^2) / sqrt(n) = 0.0079; 4.5 sigma
  const double rho = c01 / std::sqrt(v0 * v1);
  EXPECT_NEAR(rho, std::exp(-1.0), 4.5 * (1 - std::exp(-2.0)) / std::sqrt(n));
}

TEST(ImuInRun, RandomWalkVarianceGrowsAsKSquaredT) {
  ImuSpec spec;
  spec.rate_hz = 10;
  const double K = 1e-6;  // [rad/s/sqrt(s)]
  spec.gyro.random_walk = Vector3d::Constant(K);
  spec.accel.random_walk = Vector3d::Constant(1e-4);
  const int trials = 4000, steps = 1000;  // t = 100 s
  double vg = 0, va = 0;
  for (int k = 0; k < trials; ++k) {
    ImuSensor imu = make_imu_sensor(spec, 8, static_cast<std::uint64_t>(k));
    EXPECT_EQ(imu.gyro_bias(), Vector3d::Zero());
    for (int s = 0; s < steps; ++s) imu.measure(ImuIncrement{});
    vg += imu.gyro_bias().squaredNorm();
    va += imu.accel_bias().squaredNorm();
  }
  const double n = 3.0 * trials, t = 100.0;
  EXPECT_NEAR(vg / n / (K * K * t), 1.0, 4.5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(va / n / (1e-8 * t), 1.0, 4.5 * std::sqrt(2.0 / n));
}

// ---------------------------------------------------------------- quantization and range

TEST(ImuQuantization, OutputsAreMultiplesOfTheStepAndTheResidualIsCarried) {
  ImuSpec spec;
  spec.accel.quantization = Vector3d::Constant(1e-4);  // [m/s]
  spec.gyro.quantization = Vector3d::Constant(2e-6);   // [rad]
  ImuSensor imu = make_imu_sensor(spec, 1, 0);
  Vector3d sum_true_v = Vector3d::Zero(), sum_out_v = Vector3d::Zero();
  Vector3d sum_true_t = Vector3d::Zero(), sum_out_t = Vector3d::Zero();
  for (int k = 0; k < 5000; ++k) {
    ImuIncrement t;
    const double a = 0.001 * k;
    t.dv_ib_b = Vector3d(0.0981 + 1e-3 * std::sin(a), 3.3e-5 * std::cos(7 * a), -0.0981);
    t.dtheta_ib_b = Vector3d(7.3e-7, 1e-4 * std::sin(3 * a), -5.1e-7);
    const ImuIncrement m = imu.measure(t);
    sum_true_v += t.dv_ib_b, sum_out_v += m.dv_ib_b;
    sum_true_t += t.dtheta_ib_b, sum_out_t += m.dtheta_ib_b;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(m.dv_ib_b(i) / 1e-4, std::round(m.dv_ib_b(i) / 1e-4), 1e-9);
      EXPECT_NEAR(m.dtheta_ib_b(i) / 2e-6, std::round(m.dtheta_ib_b(i) / 2e-6), 1e-9);
      // the cumulative output never strays more than half a step from the truth
      ASSERT_LE(std::abs(sum_out_v(i) - sum_true_v(i)), 0.5e-4 * (1 + 1e-9)) << k;
      ASSERT_LE(std::abs(sum_out_t(i) - sum_true_t(i)), 1e-6 * (1 + 1e-9)) << k;
    }
  }
}

TEST(ImuRange, SaturatedSamplesAreClampedAndCounted) {
  ImuSpec spec;
  spec.accel.range = Vector3d::Constant(10.0);        // [m/s^2]
  spec.gyro.range = Vector3d::Constant(100 * u::deg);  // [rad/s]
  ImuSensor imu = make_imu_sensor(spec, 1, 0);
  ImuIncrement t;
  t.dv_ib_b = Vector3d(0.15, -0.2, 0.05);  // 15, -20, 5 m/s^2
  t.dtheta_ib_b = Vector3d(0.5 * u::deg, 0, 0);  // 50 deg/s
  for (int k = 0; k < 10; ++k) {
    const ImuIncrement m = imu.measure(t);
    EXPECT_DOUBLE_EQ(m.dv_ib_b.x(), 0.1);
    EXPECT_DOUBLE_EQ(m.dv_ib_b.y(), -0.1);
    EXPECT_EQ(m.dv_ib_b.z(), 0.05);
    EXPECT_EQ(m.dtheta_ib_b, t.dtheta_ib_b);
  }
  t.dv_ib_b.setZero();
  t.dtheta_ib_b = Vector3d(0, 0, -2 * u::deg);  // -200 deg/s
  const ImuIncrement m = imu.measure(t);
  EXPECT_DOUBLE_EQ(m.dtheta_ib_b.z(), -100 * u::deg * kDt);
  EXPECT_EQ(imu.accel_saturated_samples(), 10);
  EXPECT_EQ(imu.gyro_saturated_samples(), 1);
  EXPECT_EQ(imu.saturated_samples(), 11);
  EXPECT_EQ(imu.samples(), 11);
}

TEST(ImuSpecCheck, RejectsInconsistentSpecs) {
  ImuSpec s;
  s.gyro.bias_instability.sigma = Vector3d::Constant(1e-5);  // no correlation time
  EXPECT_THROW(make_imu_sensor(s, 1, 0), std::invalid_argument);
  s = ImuSpec{};
  s.accel.cross_coupling.value(1, 1) = 1e-3;  // a scale factor in disguise
  EXPECT_THROW(make_imu_sensor(s, 1, 0), std::invalid_argument);
  s = ImuSpec{};
  s.accel.noise.x() = -1;
  EXPECT_THROW(make_imu_sensor(s, 1, 0), std::invalid_argument);
  s = ImuSpec{};
  s.rate_hz = 4000;
  EXPECT_THROW(make_imu_sensor(s, 1, 0), std::invalid_argument);
  s = ImuSpec{};
  Rng turn_on(1, 0, stream::imu_turn_on);
  const Rng in_run(1, 0, stream::imu_in_run);
  EXPECT_THROW(ImuSensor(s, draw_imu_errors(s, turn_on), 0.02, in_run), std::invalid_argument);  // dt != 1/rate
}

TEST(ImuAtRest, LevelImuSensesGravityAndEarthRate) {
  const double L = 45 * u::deg, dt = 0.01;
  const ImuIncrement t = level_at_rest_increment(L, 0.0, dt);
  // |g| at 45 deg, h = 0 from docs/CHECK_VALUES.md (J2 model + centrifugal): 9.80624568
  EXPECT_NEAR(t.dv_ib_b.norm() / dt, 9.80624568, 1e-7);
  EXPECT_LT(t.dv_ib_b.z(), 0.0);  // specific force points up: -z in NED
  EXPECT_NEAR(t.dtheta_ib_b.x() / dt, nav::wgs84::omega_ie * std::cos(L), 1e-18);
  EXPECT_NEAR(t.dtheta_ib_b.z() / dt, -nav::wgs84::omega_ie * std::sin(L), 1e-18);
}

// ---------------------------------------------------------------- determinism, threads, allocation

ImuSpec full_spec() {
  ImuSpec s;
  s.rate_hz = 100;
  for (SensorSpec* p : {static_cast<SensorSpec*>(&s.accel), static_cast<SensorSpec*>(&s.gyro)}) {
    p->bias = {Vector3d::Constant(1e-3), Vector3d(1e-4, 0, 0)};
    p->bias_instability = {Vector3d::Constant(1e-4), 100.0};
    p->random_walk = Vector3d::Constant(1e-6);
    p->noise = Vector3d::Constant(1e-4);
    p->scale_factor = {Vector3d::Constant(1e-3), Vector3d::Zero()};
    p->cross_coupling.sigma = Matrix3d::Constant(1e-4);
    p->cross_coupling.sigma.diagonal().setZero();
    p->quantization = Vector3d::Constant(1e-6);
    p->range = Vector3d::Constant(100.0);
  }
  s.gyro.g_sensitivity.sigma = Matrix3d::Constant(1e-6);
  return s;
}

TEST(ImuDeterminism, ThreadCountAndOrderDoNotChangeABit) {
  const ImuSpec spec = full_spec();
  const int trials = 16, steps = 2000;
  auto run = [&](int trial) {
    ImuSensor imu = make_imu_sensor(spec, 77, static_cast<std::uint64_t>(trial));
    double h = 0;  // order-sensitive digest of every output
    for (int k = 0; k < steps; ++k) {
      const ImuIncrement m = imu.measure(moving_truth());
      h = h * 1.0000001 + m.dv_ib_b.sum() + 1e3 * m.dtheta_ib_b.sum();
    }
    return h;
  };
  std::vector<double> serial(trials), parallel(trials);
  for (int t = 0; t < trials; ++t) serial[static_cast<std::size_t>(t)] = run(t);
#pragma omp parallel for num_threads(4) schedule(dynamic, 1)
  for (int i = 0; i < trials; ++i) {
    const int t = trials - 1 - i;  // reverse order, interleaved across threads
    parallel[static_cast<std::size_t>(t)] = run(t);
  }
  for (int t = 0; t < trials; ++t) EXPECT_EQ(serial[static_cast<std::size_t>(t)], parallel[static_cast<std::size_t>(t)]);
  EXPECT_NE(serial[0], serial[1]);
}

TEST(ImuAllocation, MeasureNeverAllocates) {
  ImuSensor imu = make_imu_sensor(full_spec(), 1, 2);
  GnssSpec gs;
  gs.position_noise = Vector3d(1.5, 1.5, 3);
  gs.velocity_noise = Vector3d::Constant(0.05);
  gs.correlated_position_error = {Vector3d::Constant(1.0), 300.0};
  gs.lever_arm_b = Vector3d(0.5, 0, -1.2);
  GnssReceiver rx(gs, Rng(1, 2, stream::gnss_noise));
  nav::NavState x;
  x.r_eb_e = nav::geodetic_to_ecef({0.7, 0.1, 100});
  const ImuIncrement t = moving_truth();
  // positive control: the counter sees an allocation
  g_allocations = 0;
  g_armed = true;
  { auto* v = new std::vector<double>(10); delete v; }
  g_armed = false;
  ASSERT_GE(g_allocations.load(), 1);
  g_allocations = 0;
  g_armed = true;
  double sink = 0;
  for (int k = 0; k < 10000; ++k) sink += imu.measure(t).dv_ib_b.x();
  for (int k = 0; k < 100; ++k) sink += rx.measure(k, x, Vector3d(0, 0, 0.1)).r_ea_e.x();
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// Not an assertion, so not run in CI (DISABLED_; run with --gtest_also_run_disabled_tests).
TEST(ImuSpeed, DISABLED_Report) {
  ImuSensor imu = make_imu_sensor(full_spec(), 1, 2);
  const ImuIncrement t = moving_truth();
  const int n = 2000000;
  double sink = 0;
  const std::clock_t c0 = std::clock();  // processor time: the machine may be shared
  for (int k = 0; k < n; ++k) sink += imu.measure(t).dtheta_ib_b.y();
  const double ns = 1e9 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / n;
  std::printf("ImuSensor::measure, every term on: %.1f ns CPU per step (checksum %g)\n", ns, sink);
  RecordProperty("ns_per_imu_step", std::to_string(ns));
  SUCCEED();
}

}  // namespace
}  // namespace navmc::sim
