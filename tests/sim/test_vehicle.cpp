// The land vehicle's truth side (issue 20) against independent expectations:
// the per-trial mounting and odometer scale-factor draws (sample moments
// within the standard errors of their estimators, the documented stream
// layout), the odometer (exact without errors, the pulse count's distance
// error below one pulse, white-noise moments) and the stationary periods of a
// segment trajectory (the static segments' times).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "nav/aiding/stationarity.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/rotation.hpp"
#include "sim/random/rng.hpp"
#include "sim/trajectory/trajectory.hpp"
#include "sim/vehicle/vehicle_model.hpp"
#include "support/allocation_counter.hpp"

using namespace navmc;
using namespace navmc::sim;
using nav::Matrix3d;
using nav::Vector3d;
using nav::units::deg;

namespace {

constexpr std::uint64_t kSeed = 20240520;

Segment S(auto motion) { return Segment{motion, std::nullopt}; }

/// Sample mean and (n - 1) variance of a series, two-pass.
struct Moments {
  double mean = 0.0, var = 0.0;
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.var += (v - m.mean) * (v - m.mean);
  m.var /= static_cast<double>(x.size() - 1);
  return m;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Moments ma = moments(a), mb = moments(b);
  double c = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) c += (a[i] - ma.mean) * (b[i] - mb.mean);
  c /= static_cast<double>(a.size() - 1);
  return c / std::sqrt(ma.var * mb.var);
}

/// The sample of N normals of mean mu and sigma: |mean - mu| within 5 standard
/// errors sigma / sqrt(N); the variance ratio s^2 / sigma^2 ~ chi2(N-1)/(N-1),
/// of standard deviation sqrt(2 / (N - 1)), within 5 of those.
void expect_normal_sample(const std::vector<double>& x, double mu, double sigma, const char* what) {
  const double N = static_cast<double>(x.size());
  const Moments m = moments(x);
  EXPECT_NEAR(m.mean, mu, 5.0 * sigma / std::sqrt(N)) << what;
  EXPECT_NEAR(m.var / (sigma * sigma), 1.0, 5.0 * std::sqrt(2.0 / (N - 1.0))) << what;
}

VehicleSpec vehicle_spec() {
  VehicleSpec v;
  v.present = true;
  v.mounting_sigma = Vector3d(0.5 * deg, 1.0 * deg, 2.0 * deg);
  v.mounting_value = Vector3d(0.2 * deg, -0.3 * deg, 1.5 * deg);
  v.odometer.enabled = true;
  v.odometer.scale_factor_sigma = 0.002;
  v.odometer.scale_factor_value = 0.001;
  return v;
}

}  // namespace

// ================================================================ turn-on draws

TEST(VehicleErrors, MountingAndScaleFactorMomentsAcrossTrials) {
  const VehicleSpec spec = vehicle_spec();
  constexpr int N = 20000;
  std::vector<double> roll(N), pitch(N), yaw(N), sf(N);
  for (int t = 0; t < N; ++t) {
    Rng rng(kSeed, static_cast<std::uint64_t>(t), stream::vehicle);
    const VehicleErrors e = draw_vehicle_errors(spec, rng);
    roll[t] = e.mounting(0);
    pitch[t] = e.mounting(1);
    yaw[t] = e.mounting(2);
    sf[t] = e.odometer_scale_factor;
  }
  expect_normal_sample(roll, spec.mounting_value(0), spec.mounting_sigma(0), "roll");
  expect_normal_sample(pitch, spec.mounting_value(1), spec.mounting_sigma(1), "pitch");
  expect_normal_sample(yaw, spec.mounting_value(2), spec.mounting_sigma(2), "yaw");
  expect_normal_sample(sf, spec.odometer.scale_factor_value, spec.odometer.scale_factor_sigma, "scale factor");
  // Independent draws: sample correlations of independent normals have
  // standard error 1 / sqrt(N); within 5 of it.
  const std::vector<double>* x[4] = {&roll, &pitch, &yaw, &sf};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) EXPECT_LT(std::abs(correlation(*x[i], *x[j])), 5.0 / std::sqrt(N)) << i << j;
}

TEST(VehicleErrors, ZeroSigmaGivesExactlyTheValue) {
  VehicleSpec spec = vehicle_spec();
  spec.mounting_sigma.setZero();
  spec.odometer.scale_factor_sigma = 0.0;
  for (std::uint64_t t : {0u, 1u, 977u}) {
    Rng rng(kSeed, t, stream::vehicle);
    const VehicleErrors e = draw_vehicle_errors(spec, rng);
    EXPECT_EQ(e.mounting, spec.mounting_value);
    EXPECT_EQ(e.odometer_scale_factor, spec.odometer.scale_factor_value);
  }
}

TEST(VehicleErrors, MountingDcmIsEulerToDcmAndOrthonormal) {
  const VehicleSpec spec = vehicle_spec();
  for (std::uint64_t t = 0; t < 50; ++t) {
    Rng rng(kSeed, t, stream::vehicle);
    const VehicleErrors e = draw_vehicle_errors(spec, rng);
    EXPECT_EQ(e.C_b_v, nav::euler_to_dcm(e.mounting));
    EXPECT_LT((e.C_b_v.transpose() * e.C_b_v - Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(e.C_b_v.determinant(), 1.0, 1e-15);
  }
  // Convention, independently: an IMU yawed by psi in the vehicle (roll, pitch
  // zero) has its x axis at (cos psi, sin psi, 0) in vehicle axes; pitched up
  // by theta, its x axis points up: (cos theta, 0, -sin theta) (z down).
  VehicleSpec fixed;
  fixed.mounting_value = Vector3d(0.0, 0.0, 3.0 * deg);
  Rng rng(kSeed, 0, stream::vehicle);
  Vector3d x_v = draw_vehicle_errors(fixed, rng).C_b_v * Vector3d::UnitX();
  EXPECT_LT((x_v - Vector3d(std::cos(3.0 * deg), std::sin(3.0 * deg), 0.0)).norm(), 1e-15);
  fixed.mounting_value = Vector3d(0.0, 2.0 * deg, 0.0);
  x_v = draw_vehicle_errors(fixed, rng).C_b_v * Vector3d::UnitX();
  EXPECT_LT((x_v - Vector3d(std::cos(2.0 * deg), 0.0, -std::sin(2.0 * deg))).norm(), 1e-15);
}

TEST(VehicleErrors, ReproducibleAndFollowTheDocumentedLayout) {
  const VehicleSpec spec = vehicle_spec();
  for (std::uint64_t t : {0u, 5u, 12345u}) {
    Rng a(kSeed, t, stream::vehicle), b(kSeed, t, stream::vehicle);
    const VehicleErrors ea = draw_vehicle_errors(spec, a);
    const VehicleErrors eb = draw_vehicle_errors(spec, b);
    EXPECT_EQ(ea.mounting, eb.mounting);
    EXPECT_EQ(ea.C_b_v, eb.C_b_v);
    EXPECT_EQ(ea.odometer_scale_factor, eb.odometer_scale_factor);
    // Drawn from the turn_on sub-stream, the given stream itself untouched.
    EXPECT_EQ(a.words_used(), 0u);
    // Layout (vehicle_model.hpp): 3 mounting normals, then the scale factor.
    Rng sub = Rng(kSeed, t, stream::vehicle).substream(vehicle_sub::turn_on);
    Vector3d n;
    for (int i = 0; i < 3; ++i) n(i) = sub.normal();
    const double n_s = sub.normal();
    EXPECT_EQ(ea.mounting, spec.mounting_value + spec.mounting_sigma.cwiseProduct(n));
    EXPECT_EQ(ea.odometer_scale_factor, spec.odometer.scale_factor_value + spec.odometer.scale_factor_sigma * n_s);
  }
  // Different trials differ.
  Rng r0(kSeed, 0, stream::vehicle), r1(kSeed, 1, stream::vehicle);
  EXPECT_NE(draw_vehicle_errors(spec, r0).mounting, draw_vehicle_errors(spec, r1).mounting);
}

TEST(VehicleErrors, ZeroMountingSigmaDoesNotShiftTheScaleFactor) {
  const VehicleSpec spec = vehicle_spec();
  VehicleSpec no_mount = spec;
  no_mount.mounting_sigma.setZero();
  for (std::uint64_t t = 0; t < 20; ++t) {
    Rng a(kSeed, t, stream::vehicle), b(kSeed, t, stream::vehicle);
    EXPECT_EQ(draw_vehicle_errors(spec, a).odometer_scale_factor,
              draw_vehicle_errors(no_mount, b).odometer_scale_factor);
  }
}

TEST(VehicleErrors, BadSpecsThrow) {
  Rng rng(kSeed, 0, stream::vehicle);
  VehicleSpec s = vehicle_spec();
  s.mounting_sigma(1) = -1e-3;
  EXPECT_THROW(draw_vehicle_errors(s, rng), std::invalid_argument);
  s = vehicle_spec();
  s.mounting_value(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(draw_vehicle_errors(s, rng), std::invalid_argument);
  s = vehicle_spec();
  s.odometer.scale_factor_sigma = -0.1;
  EXPECT_THROW(draw_vehicle_errors(s, rng), std::invalid_argument);
}

// ================================================================ odometer

TEST(Odometer, ExactWithoutNoiseOrQuantization) {
  OdometerSpec spec;
  spec.enabled = true;
  const double s = 0.0125;
  Odometer odo(spec, s, Rng(kSeed, 3, stream::vehicle));
  for (double u : {0.0, 1.0, 13.37, -4.2, 33.3}) EXPECT_EQ(odo.measure(u, 0.1), (1.0 + s) * u) << u;
}

TEST(Odometer, QuantizedDistanceStaysWithinOnePulseOfTheTruth) {
  OdometerSpec spec;
  spec.enabled = true;
  spec.quantization = 0.02;  // [m] per pulse
  const double s = 0.003, T = 0.1, u = 13.37;
  // Not a whole number of pulses per interval: (1 + s) u T / q = 67.05...
  ASSERT_GT(std::abs(std::remainder((1.0 + s) * u * T / spec.quantization, 1.0)), 0.01);
  Odometer odo(spec, s, Rng(kSeed, 0, stream::vehicle));
  double reported = 0.0, truth = 0.0, max_error = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double z = odo.measure(u, T);
    // Every output is a whole number of pulses over T.
    const double pulses = z * T / spec.quantization;
    ASSERT_NEAR(pulses, std::round(pulses), 1e-9) << k;
    reported += z * T;
    truth += (1.0 + s) * u * T;
    // Pulses are counted, never anticipated: 0 <= truth - reported < q.
    const double err = truth - reported;
    ASSERT_GT(err, -1e-7) << k;  // rounding of the two sums over 13 km
    ASSERT_LT(err, spec.quantization + 1e-7) << k;
    max_error = std::max(max_error, err);
  }
  // The remainder sweeps the pulse (0.05 pulse per step): the bound is tight.
  EXPECT_GT(max_error, 0.9 * spec.quantization);
}

TEST(Odometer, ReverseSpeedGivesTheNegatedOutputs) {
  OdometerSpec spec;
  spec.enabled = true;
  spec.quantization = 0.05;
  Odometer fwd(spec, 0.01, Rng(kSeed, 0, stream::vehicle));
  Odometer rev(spec, 0.01, Rng(kSeed, 0, stream::vehicle));
  for (int k = 0; k < 1000; ++k) {
    const double u = 7.3 + 0.01 * k;
    EXPECT_EQ(rev.measure(-u, 0.1), -fwd.measure(u, 0.1)) << k;
  }
}

TEST(Odometer, ZeroSpeedWithQuantizationIsExactlyZero) {
  OdometerSpec spec;
  spec.enabled = true;
  spec.quantization = 0.02;
  Odometer odo(spec, 0.05, Rng(kSeed, 0, stream::vehicle));
  for (int k = 0; k < 100; ++k) EXPECT_EQ(odo.measure(0.0, 0.1), 0.0);
  // A speed below one pulse per interval is reported once a pulse is complete.
  Odometer slow(spec, 0.0, Rng(kSeed, 0, stream::vehicle));
  EXPECT_EQ(slow.measure(0.15, 0.1), 0.0);   // 0.015 m counted
  EXPECT_NEAR(slow.measure(0.15, 0.1), 0.2, 1e-12);  // 0.030 m: one pulse, 0.010 carried
}

TEST(Odometer, WhiteNoiseMomentsAndLayout) {
  OdometerSpec spec;
  spec.enabled = true;
  spec.noise = 0.05;
  const double s = -0.002, u = 12.0;
  Odometer odo(spec, s, Rng(kSeed, 42, stream::vehicle));
  constexpr int N = 20000;
  std::vector<double> z(N);
  for (int k = 0; k < N; ++k) z[k] = odo.measure(u, 0.1);
  expect_normal_sample(z, (1.0 + s) * u, spec.noise, "odometer noise");
  // White: lag-1 sample correlation within 5 standard errors of 0.
  const std::vector<double> a(z.begin(), z.end() - 1), b(z.begin() + 1, z.end());
  EXPECT_LT(std::abs(correlation(a, b)), 5.0 / std::sqrt(N));
  // One normal per output from the odometer sub-stream.
  Odometer again(spec, s, Rng(kSeed, 42, stream::vehicle));
  Rng sub = Rng(kSeed, 42, stream::vehicle).substream(vehicle_sub::odometer);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(again.measure(u, 0.1), (1.0 + s) * u + spec.noise * sub.normal()) << k;
}

TEST(Odometer, BadSpecsAndIntervalsThrow) {
  auto make = [](const OdometerSpec& sp) { return Odometer(sp, 0.0, Rng(kSeed, 0, stream::vehicle)); };
  OdometerSpec sp;
  sp.rate_hz = 0.0;
  EXPECT_THROW(make(sp), std::invalid_argument);
  sp = OdometerSpec{};
  sp.noise = -1.0;
  EXPECT_THROW(make(sp), std::invalid_argument);
  sp = OdometerSpec{};
  sp.quantization = -0.01;
  EXPECT_THROW(make(sp), std::invalid_argument);
  Odometer odo = make(OdometerSpec{});
  EXPECT_THROW(odo.measure(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(odo.measure(1.0, -0.1), std::invalid_argument);
}

// ================================================================ stationary periods

namespace {
TrajectorySpec car_start() {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 30 * deg};
  return spec;
}
}  // namespace

TEST(StationaryIntervals, MatchTheStaticSegmentsOfADrive) {
  // static 10 s | accelerate to 10 m/s over 10 s | cruise 20 s |
  // decelerate to 0 over 10 s | static 5 s: at rest on [0, 10] and [50, 55].
  TrajectorySpec spec = car_start();
  spec.segments = {S(seg::Static{.duration = 10.0}), S(seg::SpeedChange{.to_speed = 10.0, .duration = 10.0}),
                   S(seg::Cruise{.duration = 20.0}),
                   S(seg::SpeedChange{.decelerate = true, .to_speed = 0.0, .duration = 10.0}),
                   S(seg::Static{.duration = 5.0})};
  const double rate = 100.0, dt = 1.0 / rate;
  const Truth truth = generate_truth(spec, rate, natural_duration(spec));
  ASSERT_NEAR(truth.duration(), 55.0, 1e-9);
  const std::vector<StationaryInterval> iv = stationary_intervals(truth);
  ASSERT_EQ(iv.size(), 2u);
  // A speed change starts and ends with a smootherstep ramp of the rate (the
  // speed leaves and reaches 0 as t^4), so the boundaries are the segment
  // boundaries to within one IMU interval.
  EXPECT_EQ(iv[0].start, 0.0);
  EXPECT_NEAR(iv[0].end, 10.0, dt + 1e-9);
  EXPECT_NEAR(iv[1].start, 50.0, dt + 1e-9);
  EXPECT_NEAR(iv[1].end, 55.0, 1e-9);
  // Every epoch strictly inside a moving segment is outside the intervals.
  for (std::int64_t k = 0; k < truth.epochs(); ++k) {
    const double t = truth.time(k);
    const bool inside = (t >= iv[0].start && t <= iv[0].end) || (t >= iv[1].start && t <= iv[1].end);
    if (t > 10.0 + dt && t < 50.0 - dt) {
      EXPECT_FALSE(inside) << t;
    }
    if (t < 10.0 - 1e-9 || t > 50.0 + 1e-9) {
      EXPECT_TRUE(inside) << t;
    }
  }
}

TEST(StationaryIntervals, TurningOnTheSpotIsNotStationary) {
  // A flat turn at speed 0 (rotation about the vertical, no translation):
  // 90 deg at 10 deg/s with 1 s ramps lasts 9 + 1 = 10 s.
  TrajectorySpec spec = car_start();
  spec.segments = {S(seg::Static{.duration = 5.0}), S(seg::Turn{.rate = 10 * deg, .angle = 90 * deg}),
                   S(seg::Static{.duration = 5.0})};
  const double dt = 0.01;
  const Truth truth = generate_truth(spec, 100.0, natural_duration(spec));
  ASSERT_NEAR(truth.duration(), 20.0, 1e-9);
  const std::vector<StationaryInterval> iv = stationary_intervals(truth);
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_EQ(iv[0].start, 0.0);
  EXPECT_NEAR(iv[0].end, 5.0, dt + 1e-9);
  EXPECT_NEAR(iv[1].start, 15.0, dt + 1e-9);
  EXPECT_NEAR(iv[1].end, 20.0, 1e-9);
}

TEST(StationaryIntervals, AtRestThroughoutAndCruisingThroughout) {
  TrajectorySpec rest = car_start();
  const Truth t_rest = generate_truth(rest, 100.0, 30.0);
  const std::vector<StationaryInterval> iv = stationary_intervals(t_rest);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_EQ(iv[0].start, 0.0);
  EXPECT_EQ(iv[0].end, t_rest.duration());

  TrajectorySpec cruise = car_start();
  cruise.start.speed = 5.0;
  EXPECT_TRUE(stationary_intervals(generate_truth(cruise, 100.0, 30.0)).empty());
  EXPECT_THROW(stationary_intervals(t_rest, -1.0), std::invalid_argument);
  EXPECT_THROW(stationary_intervals(t_rest, 1e-9, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(StationaryIntervals, ASingleRestingEpochIsNoInterval) {
  // Accelerate from rest at t = 0: only epoch 0 is at rest (the speed is
  // 2.5 r tau (t / tau)^4, 2.5e-8 m/s at the first epoch), below two epochs.
  TrajectorySpec spec = car_start();
  spec.segments = {S(seg::SpeedChange{.to_speed = 10.0, .duration = 10.0})};
  EXPECT_TRUE(stationary_intervals(generate_truth(spec, 100.0, 20.0)).empty());
}

// ================================================================ no heap allocation per step

TEST(VehicleAiding, NoHeapAllocationPerStep) {
#if !defined(NAVMC_COUNT_ALLOCATIONS)
  GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
#else
  OdometerSpec spec;
  spec.enabled = true;
  spec.noise = 0.02;
  spec.quantization = 0.01;
  Odometer odo(spec, 0.001, Rng(kSeed, 0, stream::vehicle));
  nav::StationarityDetector det(nav::StationarityThresholds{});
  nav::ImuIncrement inc;
  inc.dv_ib_b = Vector3d(0.0, 0.0, -0.0981);
  double sink = 0.0;
  ASSERT_EQ(allocations_of_one_malloc(), 1);  // the counter counts

  g_allocations.store(0);
  g_counting.store(true);
  for (int k = 0; k < 1000; ++k) {
    sink += odo.measure(10.0 + 0.001 * k, 0.1);
    if (det.add(inc, 0.01)) sink += det.last_accel_std();
  }
  g_counting.store(false);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
#endif
}
