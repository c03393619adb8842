// The IMU stationarity detector (issue 20) on synthetic increments: an IMU at
// rest with white noise is declared stationary, vibration or a turn is not,
// the window statistics equal a two-pass computation over the same samples
// done here, and the verdict arrives once per window.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "nav/aiding/stationarity.hpp"
#include "nav/core/constants.hpp"
#include "sim/random/rng.hpp"

using navmc::nav::ImuIncrement;
using navmc::nav::StationarityDetector;
using navmc::nav::StationarityThresholds;
using navmc::nav::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80620;      // |g| at 45 deg latitude, sea level (about) [m/s^2]
constexpr double kLat = 45.0 * kPi / 180.0;
constexpr double kDt = 0.01;        // 100 Hz
constexpr std::uint64_t kSeed = 777;

/// A level IMU at rest in NED at 45 deg: f_b = (0, 0, -g), w_b = w_ie_n.
Vector3d f_rest() { return {0.0, 0.0, -kG}; }
Vector3d w_rest() {
  const double W = navmc::nav::wgs84::omega_ie;
  return {W * std::cos(kLat), 0.0, -W * std::sin(kLat)};
}

/// Increments of sample k with white noise of sigma_f [m/s^2] and sigma_w
/// [rad/s] per sample on each axis.
ImuIncrement increment(const Vector3d& f, const Vector3d& w, double sigma_f, double sigma_w,
                       navmc::sim::Rng& rng) {
  ImuIncrement inc;
  for (int i = 0; i < 3; ++i) {
    inc.dv_ib_b(i) = (f(i) + sigma_f * rng.normal()) * kDt;
    inc.dtheta_ib_b(i) = (w(i) + sigma_w * rng.normal()) * kDt;
  }
  return inc;
}

/// Window statistics computed here, two-pass: population std of |f~| and |mean w~|.
struct WindowStats {
  double accel_std = 0.0, mean_rate = 0.0;
};
WindowStats two_pass(const std::vector<ImuIncrement>& w, double dt) {
  double mean = 0.0;
  Vector3d rate = Vector3d::Zero();
  for (const ImuIncrement& s : w) {
    mean += s.dv_ib_b.norm() / dt;
    rate += s.dtheta_ib_b / dt;
  }
  const double n = static_cast<double>(w.size());
  mean /= n;
  double var = 0.0;
  for (const ImuIncrement& s : w) var += (s.dv_ib_b.norm() / dt - mean) * (s.dv_ib_b.norm() / dt - mean);
  return {std::sqrt(var / n), (rate / n).norm()};
}

}  // namespace

TEST(StationarityDetector, RestWithNoiseIsStationary) {
  // Tactical-grade noise per 100 Hz sample: 0.01 m/s^2 (std of |f| about
  // the vertical's, 0.01, a fifth of the 0.05 threshold) and 1e-3 rad/s
  // (the window mean of 100 samples: 1e-4 per axis, far below 0.01 rad/s).
  StationarityDetector det(StationarityThresholds{.window = 1.0, .accel_std = 0.05, .gyro_rate = 0.01});
  navmc::sim::Rng rng(kSeed, 0, navmc::sim::stream::user);
  int windows = 0;
  for (int k = 0; k < 1000; ++k) {
    if (det.add(increment(f_rest(), w_rest(), 0.01, 1e-3, rng), kDt)) {
      ++windows;
      EXPECT_TRUE(det.stationary()) << k;
      // std of |f| ~ 0.01: the sample std of 100 normals lies within 50%.
      EXPECT_NEAR(det.last_accel_std(), 0.01, 0.005) << k;
      EXPECT_LT(det.last_mean_rate(), 1e-3);
    }
  }
  EXPECT_EQ(windows, 10);
}

TEST(StationarityDetector, WindowStatisticsEqualATwoPassComputation) {
  StationarityDetector det(StationarityThresholds{.window = 0.5, .accel_std = 0.05, .gyro_rate = 0.01});
  navmc::sim::Rng rng(kSeed, 1, navmc::sim::stream::user);
  std::vector<ImuIncrement> window;
  int checked = 0;
  for (int k = 0; k < 500; ++k) {
    // Alternate rest and a mild vibration, so that both small and large stds are checked.
    const double t = k * kDt;
    const bool vib = (k / 50) % 2 == 1;
    Vector3d f = f_rest();
    if (vib) f.z() -= 0.3 * std::sin(2.0 * kPi * 7.0 * t);
    const ImuIncrement inc = increment(f, w_rest() + Vector3d(0.0, 0.0, vib ? 0.02 : 0.0), 0.01, 1e-3, rng);
    window.push_back(inc);
    if (det.add(inc, kDt)) {
      ASSERT_EQ(window.size(), 50u) << k;
      const WindowStats s = two_pass(window, kDt);
      EXPECT_NEAR(det.last_accel_std(), s.accel_std, 1e-10 * s.accel_std) << k;
      EXPECT_NEAR(det.last_mean_rate(), s.mean_rate, 1e-12 * s.mean_rate) << k;
      EXPECT_EQ(det.stationary(), s.accel_std <= 0.05 && s.mean_rate <= 0.01) << k;
      EXPECT_EQ(det.stationary(), !vib) << k;
      window.clear();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10);
}

TEST(StationarityDetector, VibrationIsNotStationary) {
  // |f| = g + A sin(2 pi 3 t), no noise: over a 1 s window of 100 samples (3
  // whole periods) the population std is exactly A / sqrt(2) (the sum of
  // sin^2 over the samples is 50), here 0.354 m/s^2, 7 times the threshold.
  const double A = 0.5;
  StationarityDetector det(StationarityThresholds{});
  navmc::sim::Rng rng(kSeed, 2, navmc::sim::stream::user);
  int windows = 0;
  for (int k = 0; k < 300; ++k) {
    const Vector3d f(0.0, 0.0, -(kG + A * std::sin(2.0 * kPi * 3.0 * k * kDt)));
    if (det.add(increment(f, w_rest(), 0.0, 0.0, rng), kDt)) {
      ++windows;
      EXPECT_FALSE(det.stationary());
      EXPECT_NEAR(det.last_accel_std(), A / std::sqrt(2.0), 1e-9);
      EXPECT_NEAR(det.last_mean_rate(), w_rest().norm(), 1e-15);  // the gyro test alone would pass
    }
  }
  EXPECT_EQ(windows, 3);
}

TEST(StationarityDetector, TurnIsNotStationary) {
  // A slow turn (0.05 rad/s about the vertical, 5 times the threshold) with a
  // quiet accelerometer: rejected by the gyro test alone.
  StationarityDetector det(StationarityThresholds{});
  navmc::sim::Rng rng(kSeed, 3, navmc::sim::stream::user);
  const Vector3d w = w_rest() + Vector3d(0.0, 0.0, 0.05);
  int windows = 0;
  for (int k = 0; k < 500; ++k) {
    if (det.add(increment(f_rest(), w, 0.01, 1e-3, rng), kDt)) {
      ++windows;
      EXPECT_FALSE(det.stationary());
      EXPECT_LT(det.last_accel_std(), 0.05);
      EXPECT_NEAR(det.last_mean_rate(), w.norm(), 5e-4);  // window mean of the noise: 1e-4 per axis
    }
  }
  EXPECT_EQ(windows, 5);
}

TEST(StationarityDetector, WindowsAreIndependent) {
  // A moving window followed by rest: the sums restart, the rest is stationary again.
  StationarityDetector det(StationarityThresholds{});
  navmc::sim::Rng rng(kSeed, 4, navmc::sim::stream::user);
  std::vector<bool> verdicts;
  for (int k = 0; k < 400; ++k) {
    const Vector3d w = k < 100 ? Vector3d(0.3, 0.0, 0.0) : w_rest();
    if (det.add(increment(f_rest(), w, 0.01, 1e-3, rng), kDt)) verdicts.push_back(det.stationary());
  }
  EXPECT_EQ(verdicts, (std::vector<bool>{false, true, true, true}));
}

TEST(StationarityDetector, OneVerdictPerWindow) {
  StationarityDetector det(StationarityThresholds{.window = 1.0, .accel_std = 0.05, .gyro_rate = 0.01});
  EXPECT_FALSE(det.stationary());  // before the first window
  EXPECT_EQ(det.last_accel_std(), 0.0);
  navmc::sim::Rng rng(kSeed, 5, navmc::sim::stream::user);
  int verdicts = 0;
  for (int k = 1; k <= 1000; ++k) {  // 10 s at 100 Hz (dt = 0.01 is not exact in binary)
    const bool done = det.add(increment(f_rest(), w_rest(), 0.01, 1e-3, rng), kDt);
    EXPECT_EQ(done, k % 100 == 0) << k;
    if (k < 100) {
      EXPECT_FALSE(det.stationary()) << k;
    }
    verdicts += done ? 1 : 0;
  }
  EXPECT_EQ(verdicts, 10);

  // A window that is not a whole number of samples closes at the first
  // sample that reaches it: 0.255 s at 100 Hz = 26 samples.
  StationarityDetector odd(StationarityThresholds{.window = 0.255, .accel_std = 0.05, .gyro_rate = 0.01});
  int first = 0;
  for (int k = 1; k <= 100 && first == 0; ++k)
    if (odd.add(increment(f_rest(), w_rest(), 0.0, 0.0, rng), kDt)) first = k;
  EXPECT_EQ(first, 26);
}

TEST(StationarityDetector, InvalidThresholdsAndIntervalsThrow) {
  const double bad[] = {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    StationarityThresholds t;
    t.window = b;
    EXPECT_THROW(StationarityDetector{t}, std::invalid_argument) << b;
    t = StationarityThresholds{};
    t.accel_std = b;
    EXPECT_THROW(StationarityDetector{t}, std::invalid_argument) << b;
    t = StationarityThresholds{};
    t.gyro_rate = b;
    EXPECT_THROW(StationarityDetector{t}, std::invalid_argument) << b;
  }
  StationarityDetector det(StationarityThresholds{});
  EXPECT_THROW(det.add(ImuIncrement{}, 0.0), std::invalid_argument);
  EXPECT_THROW(det.add(ImuIncrement{}, -0.01), std::invalid_argument);
}
