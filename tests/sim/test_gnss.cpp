// GNSS receiver: the antenna lever arm (position exactly, velocity against a
// numerical derivative of the antenna position along a rotating body on the
// rotating Earth), the noise statistics in NED, the correlated error's
// Gauss-Markov statistics, epochs, outages and stream separation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/ins/mechanization.hpp"
#include "sim/gnss/gnss_model.hpp"

namespace navmc::sim {
namespace {

namespace u = nav::units;

nav::NavState some_state() {
  nav::NavState x;
  x.r_eb_e = nav::geodetic_to_ecef({45 * u::deg, 7 * u::deg, 300});
  const Matrix3d C_e_n = nav::C_e_n(45 * u::deg, 7 * u::deg);
  x.C_b_e = C_e_n.transpose() * nav::euler_to_dcm(Vector3d(2 * u::deg, -3 * u::deg, 30 * u::deg));
  x.v_eb_e = C_e_n.transpose() * Vector3d(10, 5, -1);
  return x;
}

TEST(GnssLeverArm, PositionIsBodyPlusRotatedLeverArm) {
  const nav::NavState x = some_state();
  const Vector3d l(0.5, 0, -1.2);
  // the sum is rounded at |r| = 6.4e6 m: ulp 9.3e-10 m
  const Vector3d d = antenna_position(x, l) - x.r_eb_e;
  EXPECT_NEAR(d.norm(), l.norm(), 4e-9);
  EXPECT_LT((x.C_b_e.transpose() * d - l).norm(), 4e-9);
  nav::NavState at_origin = x;
  at_origin.r_eb_e.setZero();
  EXPECT_LT((antenna_position(at_origin, l) - x.C_b_e * l).norm(), 1e-15);
}

TEST(GnssLeverArm, VelocityIsTheDerivativeOfTheAntennaPosition) {
  // Body moving at constant v_eb_e, turning at constant w_ib_b; attitude
  // propagated exactly: C(t) = C_e(t) C(0) exp([w_ib_b x] t), C_e = Earth rotation.
  const nav::NavState x0 = some_state();
  const Vector3d w_ib_b(0.02, -0.1, 0.3), l(1.5, -0.4, -1.2);
  auto r_antenna = [&](double t) {
    nav::NavState x = x0;
    x.C_b_e = nav::earth_rotation(t) * x0.C_b_e * nav::exp_so3(w_ib_b * t);
    x.r_eb_e = x0.v_eb_e * t;  // offset from r_eb_e(0): keeps the difference free of rounding at 6e6 m
    return antenna_position(x, l);
  };
  const double h = 1e-3;
  const Vector3d numeric = (r_antenna(h) - r_antenna(-h)) / (2 * h);
  const Vector3d analytic = antenna_velocity(x0, w_ib_b, l);
  // central difference error ~ h^2 |w|^3 |l| / 6 ~ 1e-8 m/s
  EXPECT_LT((numeric - analytic).norm(), 1e-7);
  // and the lever-arm term is not negligible here (|w x l| ~ 0.5 m/s)
  EXPECT_GT((analytic - x0.v_eb_e).norm(), 0.1);
}

TEST(GnssFixes, NoiselessFixIsTheAntennaTruth) {
  GnssSpec s;
  s.lever_arm_b = Vector3d(0.3, 0.2, -1);
  GnssReceiver rx(s, Rng(1, 0, stream::gnss_noise));
  const nav::NavState x = some_state();
  const Vector3d w(0, 0, 0.2);
  const GnssFix f = rx.measure(1.0, x, w);
  EXPECT_EQ(f.r_ea_e, antenna_position(x, s.lever_arm_b));
  EXPECT_EQ(f.v_ea_e, antenna_velocity(x, w, s.lever_arm_b));
  EXPECT_TRUE(f.has_velocity);
  EXPECT_EQ(f.time, 1.0);
}

TEST(GnssFixes, NoiseHasTheConfiguredNedSigmasAndCovariance) {
  GnssSpec s;
  s.position_noise = Vector3d(1.5, 2.0, 3.0);
  s.velocity_noise = Vector3d(0.05, 0.05, 0.1);
  GnssReceiver rx(s, Rng(3, 4, stream::gnss_noise));
  const nav::NavState x = some_state();
  const Matrix3d C_e_n = nav::C_e_n(45 * u::deg, 7 * u::deg);
  const int n = 20000;
  Vector3d sp = Vector3d::Zero(), sv = Vector3d::Zero();
  double cross = 0, nees = 0;
  for (int k = 0; k < n; ++k) {
    const GnssFix f = rx.measure(k, x, Vector3d::Zero());
    const Vector3d ep = C_e_n * (f.r_ea_e - x.r_eb_e), ev = C_e_n * (f.v_ea_e - x.v_eb_e);
    sp += ep.cwiseAbs2(), sv += ev.cwiseAbs2();
    cross += ep.x() * ep.y() / (1.5 * 2.0);
    nees += (f.r_ea_e - x.r_eb_e).dot(f.R_position_e.llt().solve(f.r_ea_e - x.r_eb_e));
  }
  for (int i = 0; i < 3; ++i) {
    // relative standard error of a sample sigma 1/sqrt(2n) = 0.5%; 5 sigma
    EXPECT_NEAR(std::sqrt(sp(i) / n) / s.position_noise(i), 1.0, 5 / std::sqrt(2.0 * n));
    EXPECT_NEAR(std::sqrt(sv(i) / n) / s.velocity_noise(i), 1.0, 5 / std::sqrt(2.0 * n));
  }
  EXPECT_NEAR(cross / n, 0.0, 5 / std::sqrt(n));
  // mean of chi2(3): 3 +- 5 sqrt(6/n)
  EXPECT_NEAR(nees / n, 3.0, 5 * std::sqrt(6.0 / n));
}

TEST(GnssFixes, CorrelatedErrorIsAGaussMarkovAcrossGaps) {
  GnssSpec s;
  const double sigma = 2.0, T = 60.0;
  s.correlated_position_error = {Vector3d::Constant(sigma), T};
  const nav::NavState x = some_state();
  // 3000 trials: the state at t = 0 (stationary), at 30 s, then at 90 s after a gap.
  const int trials = 3000;
  double v0 = 0, v1 = 0, v2 = 0, c01 = 0, c12 = 0;
  for (int k = 0; k < trials; ++k) {
    GnssReceiver rx(s, Rng(5, static_cast<std::uint64_t>(k), stream::gnss_noise));
    const Vector3d e0 = rx.correlated_error_ned();
    rx.measure(30.0, x, Vector3d::Zero());
    const Vector3d e1 = rx.correlated_error_ned();
    rx.measure(90.0, x, Vector3d::Zero());
    const Vector3d e2 = rx.correlated_error_ned();
    v0 += e0.squaredNorm(), v1 += e1.squaredNorm(), v2 += e2.squaredNorm();
    c01 += e0.dot(e1), c12 += e1.dot(e2);
  }
  const double n = 3.0 * trials, s2 = sigma * sigma;
  for (double v : {v0, v1, v2}) EXPECT_NEAR(v / n / s2, 1.0, 4.5 * std::sqrt(2.0 / n));
  const double r01 = std::exp(-30.0 / T), r12 = std::exp(-60.0 / T);
  EXPECT_NEAR(c01 / std::sqrt(v0 * v1), r01, 4.5 * (1 - r01 * r01) / std::sqrt(n));
  EXPECT_NEAR(c12 / std::sqrt(v1 * v2), r12, 4.5 * (1 - r12 * r12) / std::sqrt(n));
}

TEST(GnssFixes, VelocitySwitchDoesNotShiftThePositionNoise) {
  GnssSpec a;
  a.position_noise = Vector3d::Constant(2.0);
  a.velocity_noise = Vector3d::Constant(0.1);
  GnssSpec b = a;
  b.velocity = false;
  GnssReceiver ra(a, Rng(6, 1, stream::gnss_noise)), rb(b, Rng(6, 1, stream::gnss_noise));
  const nav::NavState x = some_state();
  for (int k = 0; k < 50; ++k) {
    const GnssFix fa = ra.measure(k, x, Vector3d::Zero()), fb = rb.measure(k, x, Vector3d::Zero());
    EXPECT_EQ(fa.r_ea_e, fb.r_ea_e);
    EXPECT_FALSE(fb.has_velocity);
    EXPECT_EQ(fb.v_ea_e, Vector3d::Zero());
  }
}

TEST(GnssEpochs, MultiplesOfTheIntervalOutsideOutages) {
  GnssSpec s;
  s.rate_hz = 10;
  s.outages = {{1.0, 0.5}, {3.0, 0.25}};
  const double imu = 100;
  const std::int64_t n = gnss_steps_per_fix(s, imu);
  EXPECT_EQ(n, 10);
  EXPECT_TRUE(is_fix_epoch(s, 0, n, imu));
  EXPECT_TRUE(is_fix_epoch(s, 90, n, imu));
  EXPECT_FALSE(is_fix_epoch(s, 95, n, imu));
  EXPECT_FALSE(is_fix_epoch(s, 100, n, imu));  // t = 1.0: first instant of the outage
  EXPECT_FALSE(is_fix_epoch(s, 140, n, imu));
  EXPECT_TRUE(is_fix_epoch(s, 150, n, imu));   // t = 1.5: the outage is over
  EXPECT_FALSE(is_fix_epoch(s, 320, n, imu));
  EXPECT_TRUE(is_fix_epoch(s, 330, n, imu));
  int fixes = 0;
  for (std::int64_t k = 0; k <= 500; ++k) fixes += is_fix_epoch(s, k, n, imu);
  EXPECT_EQ(fixes, 51 - 5 - 3);  // 0..5 s at 10 Hz, minus 1.0-1.4 and 3.0-3.2
  s.enabled = false;
  for (std::int64_t k = 0; k <= 500; ++k) EXPECT_FALSE(is_fix_epoch(s, k, n, imu));
}

TEST(GnssEpochs, RatesThatDoNotDivideAreRejected) {
  GnssSpec s;
  s.rate_hz = 3;
  EXPECT_THROW(gnss_steps_per_fix(s, 100), std::invalid_argument);
  s.rate_hz = 200;
  EXPECT_THROW(gnss_steps_per_fix(s, 100), std::invalid_argument);
  s.rate_hz = 20;
  EXPECT_EQ(gnss_steps_per_fix(s, 2000), 100);
}

TEST(GnssSpecCheck, RejectsBadSpecs) {
  GnssSpec s;
  s.correlated_position_error.sigma = Vector3d::Constant(1.0);  // no correlation time
  EXPECT_THROW(GnssReceiver(s, Rng(1, 0, stream::gnss_noise)), std::invalid_argument);
  s = GnssSpec{};
  s.position_noise.z() = -1;
  EXPECT_THROW(GnssReceiver(s, Rng(1, 0, stream::gnss_noise)), std::invalid_argument);
  s = GnssSpec{};
  GnssReceiver rx(s, Rng(1, 0, stream::gnss_noise));
  rx.measure(2.0, some_state(), Vector3d::Zero());
  EXPECT_THROW(rx.measure(1.0, some_state(), Vector3d::Zero()), std::logic_error);
}

}  // namespace
}  // namespace navmc::sim
