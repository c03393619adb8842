// The truth generator against independent physics: a body at rest, a level
// eastward cruise (transport rate and Coriolis), level and coordinated turns,
// plus the segment semantics (end conditions, shaping, continuation,
// errors), waypoints and memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/ins/mechanization.hpp"
#include "sim/trajectory/kinematics.hpp"
#include "sim/trajectory/segments.hpp"
#include "sim/trajectory/trajectory.hpp"
#include "sim/trajectory/waypoints.hpp"

using namespace navmc;
using namespace navmc::sim;
using nav::Matrix3d;
using nav::Vector3d;
using nav::units::deg;

namespace {

Segment S(auto motion, std::optional<double> transition = std::nullopt) { return Segment{motion, transition}; }

std::size_t ix(std::int64_t k) { return static_cast<std::size_t>(k); }

double wrap_pi(double a) { return std::remainder(a, 2.0 * nav::units::pi); }

/// Local-level quantities at epoch k, computed from the truth's own position.
struct Local {
  double L, h, R_N, R_E;
  Matrix3d C_e_n;
  Vector3d w_ie_n, g_n;
};
Local local(const Truth& t, std::int64_t k) {
  Local o;
  const nav::Geodetic p = t.geodetic(k);
  o.L = p.latitude;
  o.h = p.height;
  o.R_N = nav::meridian_radius(p.latitude) + p.height;
  o.R_E = nav::transverse_radius(p.latitude) + p.height;
  o.C_e_n = nav::C_e_n(p.latitude, p.longitude);
  o.w_ie_n = nav::wgs84::omega_ie * Vector3d(std::cos(p.latitude), 0.0, -std::sin(p.latitude));
  o.g_n = o.C_e_n * nav::gravity_ecef(t.r_eb_e[ix(k)]);
  return o;
}

std::string error_of(const TrajectorySpec& spec, double duration = 100.0) {
  try {
    (void)generate_truth(spec, 100.0, duration);
  } catch (const TrajectoryError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---------------------------------------------------------------- at rest

TEST(TrajectoryPhysics, AtRestSensesMinusGravityAndEarthRate) {
  // docs/CHECK_VALUES.md: |g| = 9.80316076 m/s^2 at 45 deg N, 0 E, 1000 m.
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 0.0, .height = 1000.0, .heading = 30 * deg, .pitch = 3 * deg,
                .roll = -2 * deg};
  const Truth t = generate_truth(spec, 100.0, 10.0);
  ASSERT_EQ(t.epochs(), 1001);
  for (std::int64_t k : {std::int64_t{0}, std::int64_t{500}, std::int64_t{1000}}) {
    const Matrix3d C = t.C_b_e(k);
    EXPECT_NEAR(t.f_ib_b[ix(k)].norm(), 9.80316076, 5e-9);
    EXPECT_LT((t.f_ib_b[ix(k)] + C.transpose() * nav::gravity_ecef(t.r_eb_e[ix(k)])).norm(), 1e-12);
    EXPECT_LT((t.w_ib_b[ix(k)] - C.transpose() * nav::omega_ie_e()).norm(), 1e-18);
    EXPECT_EQ(t.v_eb_e[ix(k)].norm(), 0.0);
    EXPECT_EQ((t.r_eb_e[ix(k)] - t.r_eb_e[0]).norm(), 0.0);
    // The increments of the interval are the same quantities times dt: the
    // mechanization's average attitude equals C_b_e to O(dt^2 w_ie^2) at rest.
    if (k < t.intervals()) {
      EXPECT_LT((t.dv_ib_b[ix(k)] / t.dt - t.f_ib_b[ix(k)]).norm(), 1e-12);
      EXPECT_LT((t.dtheta_ib_b[ix(k)] / t.dt - t.w_ib_b[ix(k)]).norm(), 1e-18);
    }
  }
  // The attitude is the start's (yaw 30, pitch 3, roll -2 deg).
  const Vector3d e = t.euler(1000);
  EXPECT_NEAR(e.x(), -2 * deg, 1e-13);
  EXPECT_NEAR(e.y(), 3 * deg, 1e-13);
  EXPECT_NEAR(e.z(), 30 * deg, 1e-13);
}

TEST(TrajectoryPhysics, NoSegmentsIsABodyAtRestForTheWholeDuration) {
  TrajectorySpec spec;
  spec.start = {.latitude = -30 * deg, .longitude = 30 * deg, .height = 500.0, .heading = 0.0};
  const Truth t = generate_truth(spec, 50.0, 120.0);
  EXPECT_EQ(t.epochs(), 6001);
  EXPECT_DOUBLE_EQ(t.duration(), 120.0);
  double max_v = 0.0, max_dr = 0.0;
  for (std::int64_t k = 0; k < t.epochs(); ++k) {
    max_v = std::max(max_v, t.v_eb_e[ix(k)].norm());
    max_dr = std::max(max_dr, (t.r_eb_e[ix(k)] - t.r_eb_e[0]).norm());
  }
  EXPECT_EQ(max_v, 0.0);
  EXPECT_EQ(max_dr, 0.0);
  // docs/CHECK_VALUES.md: |g| = 9.79173740 m/s^2 at (-30, 30, 500 m).
  EXPECT_NEAR(t.f_ib_b.back().norm(), 9.79173740, 5e-9);
}

// ---------------------------------------------------- level eastward cruise

TEST(TrajectoryPhysics, EastwardCruiseShowsTransportRateAndCoriolis) {
  // Level, constant 20 m/s east at L = 45 deg: dv_n/dt = 0, so (Groves 5.54)
  //   f_n = -g_n + (w_en + 2 w_ie) x v, w_ib_n = w_ie + w_en, with
  //   w_en = (v_E/(R_E+h), 0, -v_E tan L/(R_E+h)) (Groves 5.44). By hand:
  //   f_N = -g_N + v_E^2 tan L/(R_E+h) + 2 w_ie sin L v_E
  //   f_E = -g_E
  //   f_D = -g_D + v_E^2/(R_E+h) + 2 w_ie cos L v_E        (Eotvos effect)
  //   w_N = w_ie cos L + v_E/(R_E+h), w_E = 0, w_D = -w_ie sin L - v_E tan L/(R_E+h)
  const double vE = 20.0, w = nav::wgs84::omega_ie;
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 90 * deg, .speed = vE};
  const Truth t = generate_truth(spec, 100.0, 60.0);
  const Matrix3d C_b_n = nav::euler_to_dcm(Vector3d(0.0, 0.0, 90 * deg));  // x_b east, y_b south, z_b down
  for (std::int64_t k : {std::int64_t{0}, std::int64_t{3000}, std::int64_t{6000}}) {
    const Local o = local(t, k);
    EXPECT_NEAR(o.L, 45 * deg, 1e-12);  // constant NED velocity east keeps the latitude
    const double tL = std::tan(o.L);
    const Vector3d f_n(-o.g_n.x() + vE * vE * tL / o.R_E + 2.0 * w * std::sin(o.L) * vE, -o.g_n.y(),
                       -o.g_n.z() + vE * vE / o.R_E + 2.0 * w * std::cos(o.L) * vE);
    const Vector3d w_n(w * std::cos(o.L) + vE / o.R_E, 0.0, -w * std::sin(o.L) - vE * tL / o.R_E);
    const Vector3d f_b = C_b_n.transpose() * f_n, w_b = C_b_n.transpose() * w_n;
    EXPECT_LT((t.f_ib_b[ix(k)] - f_b).norm(), 1e-10) << k;
    EXPECT_LT((t.w_ib_b[ix(k)] - w_b).norm(), 1e-15) << k;
    EXPECT_LT((t.v_eb_n(k) - Vector3d(0.0, vE, 0.0)).norm(), 1e-12);
    // The Coriolis + centripetal terms are far above the tolerance: 2.1e-3 m/s^2 down, 1.4e-3 north.
    EXPECT_GT(std::abs(f_n.z() + o.g_n.z()), 2e-3);
    if (k < t.intervals()) {
      // Increments: the mechanization's discrete model differs from the
      // instantaneous rates by O(dt): gravity at the interval start
      // (1/2 dt |grad g| v ~ 2e-7 m/s^2), Coriolis of the start velocity.
      EXPECT_LT((t.dv_ib_b[ix(k)] / t.dt - f_b).norm(), 1e-6);
      EXPECT_LT((t.dtheta_ib_b[ix(k)] / t.dt - w_b).norm(), 1e-12);
    }
  }
  // The distance covered is 60 s * 20 m/s along the parallel.
  const nav::Geodetic p = t.geodetic(6000);
  EXPECT_NEAR((p.longitude - 7 * deg) * (nav::transverse_radius(45 * deg) + 300.0) * std::cos(45 * deg), 1200.0, 1e-6);
}

// ---------------------------------------------------------------- turns

TEST(TrajectoryPhysics, ConstantRateLevelTurnShowsTheYawRateAboutTheLocalVertical) {
  const double rate = 5 * deg, v = 10.0;
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 0.0, .speed = v};
  spec.segments = {S(seg::Turn{.rate = rate, .duration = 60.0})};
  const Truth t = generate_truth(spec, 100.0, 60.0);
  // Inside the held part (after the 1 s transition) the body turns at `rate`
  // about the local down axis: C_b_n w_ib_b - w_ie_n - w_en_n = (0, 0, rate).
  int checked = 0;
  for (std::int64_t k = 200; k <= 5800; k += 700) {
    const Local o = local(t, k);
    const Vector3d vn = t.v_eb_n(k);
    const Vector3d w_en_n(vn.y() / o.R_E, -vn.x() / o.R_N, -vn.y() * std::tan(o.L) / o.R_E);
    const Matrix3d C_b_n = t.C_b_n(k);
    const Vector3d w_nb_n = C_b_n * t.w_ib_b[ix(k)] - o.w_ie_n - w_en_n;
    EXPECT_LT((w_nb_n - Vector3d(0.0, 0.0, rate)).norm(), 1e-14) << k;
    // Flat turn: the lateral specific force is the centripetal v * rate (plus
    // Coriolis/transport terms of order 2 w_ie v = 1.5e-3 m/s^2).
    EXPECT_NEAR(t.f_ib_b[ix(k)].y(), v * rate, 2e-3);
    // Heading advances at the rate: heading(t) = rate (t - tau/2).
    EXPECT_NEAR(wrap_pi(t.euler(k).z() - rate * (t.time(k) - 0.5)), 0.0, 1e-11);
    ++checked;
  }
  EXPECT_EQ(checked, 9);
}

TEST(TrajectoryPhysics, CoordinatedTurnHasNoLateralSpecificForce) {
  // bank 30 deg at 100 m/s: yaw rate g tan(30 deg)/v = 3.25 deg/s and, in the
  // held part, the specific force lies in the body x-z plane: f_y is only the
  // Earth-rate and transport terms (|2 w_ie x v| <= 1.5e-2 m/s^2), against
  // g tan(30 deg) = 5.7 m/s^2 for a flat turn.
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 1000.0, .heading = 0.0, .speed = 100.0};
  spec.segments = {S(seg::Turn{.bank = 30 * deg, .duration = 60.0})};
  const Truth t = generate_truth(spec, 100.0, 60.0);
  const double g = nav::gravity_ecef(t.r_eb_e[0]).norm();
  for (std::int64_t k = 300; k <= 5700; k += 900) {
    EXPECT_NEAR(t.euler(k).x(), 30 * deg, 1e-12) << k;  // bank = roll
    EXPECT_LT(std::abs(t.f_ib_b[ix(k)].y()), 1.6e-2) << k;
    EXPECT_NEAR(t.f_ib_b[ix(k)].z(), -g / std::cos(30 * deg), 2e-2) << k;  // load factor 1/cos(bank)
    const Local o = local(t, k);
    const Vector3d vn = t.v_eb_n(k);
    const Vector3d w_en_n(vn.y() / o.R_E, -vn.x() / o.R_N, -vn.y() * std::tan(o.L) / o.R_E);
    const Vector3d w_nb_n = t.C_b_n(k) * t.w_ib_b[ix(k)] - o.w_ie_n - w_en_n;
    EXPECT_NEAR(w_nb_n.z(), g * std::tan(30 * deg) / 100.0, 1e-13) << k;
    // Steady turn: f and w are constant in body axes, so the increments are f dt and w dt
    // up to the mechanization's O(dt) model terms.
    EXPECT_LT((t.dv_ib_b[ix(k)] / t.dt - t.f_ib_b[ix(k)]).norm(), 1e-5) << k;
  }
}

// ----------------------------------------------------- segment semantics

TEST(TrajectorySegments, EndConditionsAreMetAndDurationsFollowTheShaping) {
  // Sketch of the issue: 60 s static, accelerate to 15 m/s over 10 s, turn to 210 deg at 9 deg/s.
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 30 * deg};
  spec.segments = {S(seg::Static{.duration = 60.0}), S(seg::SpeedChange{.to_speed = 15.0, .duration = 10.0}),
                   S(seg::Turn{.rate = 9 * deg, .to_heading = 210 * deg}), S(seg::Cruise{.distance = 150.0})};
  const SegmentPlan plan = plan_segments(spec, 1e9);
  ASSERT_EQ(plan.pieces.size(), 4u);
  // A 180 deg change at 9 deg/s with a 1 s transition: 180/9 + 1 = 21 s.
  EXPECT_NEAR(plan.pieces[2].duration, 21.0, 1e-12);
  EXPECT_NEAR(plan.pieces[3].duration, 10.0, 1e-12);  // 150 m at 15 m/s
  EXPECT_NEAR(natural_duration(spec), 60 + 10 + 21 + 10, 1e-9);
  const Truth t = generate_truth(spec, 100.0, 101.0);
  EXPECT_NEAR(t.v_eb_n(7000).norm(), 15.0, 1e-12);                // end of the acceleration
  EXPECT_NEAR(wrap_pi(t.euler(9100).z() - 210 * deg), 0.0, 1e-12);  // end of the turn
  // Before 60 s the body is at rest; after the acceleration the speed is held.
  EXPECT_EQ(t.v_eb_e[5999].norm(), 0.0);
  EXPECT_NEAR(t.v_eb_n(8000).norm(), 15.0, 1e-12);
}

TEST(TrajectorySegments, ClimbLevelsOffAtTheHeightAndRollComesBackLevel) {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 1000.0, .heading = 0.0, .speed = 100.0};
  spec.segments = {S(seg::VerticalChange{.rate = 10.0, .to_height = 1500.0}),
                   S(seg::Rotation{.axis = seg::Rotation::Axis::roll, .rate = 60 * deg, .angle = 360 * deg}),
                   S(seg::VerticalChange{.descend = true, .pitch = 3 * deg, .by = 200.0})};
  const SegmentPlan plan = plan_segments(spec, 1e9);
  ASSERT_EQ(plan.pieces.size(), 3u);
  EXPECT_NEAR(plan.pieces[0].duration, 500.0 / 10.0 + 1.0, 1e-12);
  EXPECT_NEAR(plan.pieces[1].duration, 6.0 + 1.0, 1e-12);
  const double T0 = plan.pieces[1].t0, T1 = plan.pieces[2].t0, T2 = plan.t_end;
  const Truth t = generate_truth(spec, 100.0, T2 + 5.0);
  const auto k_at = [&](double time) { return static_cast<std::int64_t>(std::llround(time * 100.0)); };
  // Height from the integrated position: the kinematic plan is met to the
  // integration's precision (trapezoidal, far below 1 mm).
  EXPECT_NEAR(t.geodetic(k_at(T0)).height, 1500.0, 1e-3);
  EXPECT_NEAR(t.v_eb_n(k_at(T0)).z(), 0.0, 1e-12);
  EXPECT_NEAR(t.geodetic(k_at(T2)).height, 1300.0, 1e-3);
  // Mid-roll the body is inverted at some point, and level again at the end.
  double max_roll = 0.0;
  for (std::int64_t k = k_at(T0); k <= k_at(T1); ++k) max_roll = std::max(max_roll, std::abs(t.euler(k).x()));
  EXPECT_GT(max_roll, 179 * deg);
  EXPECT_NEAR(t.euler(k_at(T1)).x(), 0.0, 1e-11);
  // Peak roll rate 60 deg/s about the body x axis.
  double max_wx = 0.0;
  for (std::int64_t k = k_at(T0); k <= k_at(T1); ++k) max_wx = std::max(max_wx, t.w_ib_b[ix(k)].x());
  EXPECT_NEAR(max_wx, 60 * deg, 1e-4);
}

namespace {
struct Jumps {
  double dw = 0.0, df = 0.0;  // largest per-sample change of w_ib_b [rad/s] and f_ib_b [m/s^2]
};
Jumps max_jumps(const Truth& t) {
  Jumps j;
  for (std::int64_t k = 0; k + 1 < t.epochs(); ++k) {
    j.dw = std::max(j.dw, (t.w_ib_b[ix(k + 1)] - t.w_ib_b[ix(k)]).norm());
    j.df = std::max(j.df, (t.f_ib_b[ix(k + 1)] - t.f_ib_b[ix(k)]).norm());
  }
  return j;
}
}  // namespace

TEST(TrajectorySegments, RatesAndSpecificForceAreContinuousWithinTheShapingBounds) {
  // Smootherstep shaping (kinematics.hpp): a shaped rate r changes by at most
  // 1.875 r dt/tau per sample; a shaped velocity V (climb) gives an
  // acceleration changing by at most 5.774 V dt/tau^2; a coordinated turn's
  // bank atan(tan(bank) S) changes its rate by at most 5.774 tan(bank) dt/tau^2.
  // Continuity itself: the largest change per sample scales with dt (a jump would not).
  const double tau = 1.0, v0 = 100.0, g = 9.806;
  struct Case {
    const char* name;
    Segment seg;
    double bound_dw, bound_df;
  };
  const double roll_rate = 60 * deg, accel = 2.0, bank = 30 * deg, climb = 10.0;
  const Case cases[] = {
      // rolling at 60 deg/s also rotates f (|f| ~ g) in body axes: g * 60 deg/s * dt
      {"roll", S(seg::Rotation{.axis = seg::Rotation::Axis::roll, .rate = roll_rate, .angle = 360 * deg}),
       1.875 * roll_rate / tau, g * roll_rate},
      {"accelerate", S(seg::SpeedChange{.rate = accel, .duration = 10.0}), 1e-6, 1.875 * accel / tau},
      // bank: roll rate; f_z = -g/cos(bank) grows by g sin/cos^2 per rad of bank
      {"coordinated turn", S(seg::Turn{.bank = bank, .angle = 90 * deg}), 5.774 * std::tan(bank) / (tau * tau),
       g * std::sin(bank) / std::pow(std::cos(bank), 2) * 1.875 * std::tan(bank) / tau},
      // pull-up: v * gamma'' bounded by 5.774 V/tau^2 in the vertical
      {"climb", S(seg::VerticalChange{.rate = climb, .by = 100.0}), 5.774 * climb / v0 / (tau * tau),
       5.774 * climb / (tau * tau)},
  };
  for (const Case& c : cases) {
    TrajectorySpec spec;
    spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 1000.0, .heading = 0.0, .speed = v0};
    spec.transition = tau;
    spec.segments = {c.seg};
    const double T = natural_duration(spec) + 1.0;
    const Jumps j100 = max_jumps(generate_truth(spec, 100.0, T));
    const Jumps j400 = max_jumps(generate_truth(spec, 400.0, T));
    std::cout << "    " << c.name << ": max per-sample |dw| = " << j100.dw << " rad/s, |df| = " << j100.df
              << " m/s^2 at 100 Hz; ratio to 400 Hz " << j100.dw / j400.dw << ", " << j100.df / j400.df << "\n";
    EXPECT_LT(j100.dw, 1.02 * c.bound_dw * 0.01 + 1e-6) << c.name;
    EXPECT_LT(j100.df, 1.02 * c.bound_df * 0.01 + 1e-6) << c.name;
    EXPECT_NEAR(j100.df / j400.df, 4.0, 0.2) << c.name;
    if (j100.dw > 1e-5) {
      EXPECT_NEAR(j100.dw / j400.dw, 4.0, 0.2) << c.name;
    }
  }
}

TEST(TrajectorySegments, IncrementsFollowTheInstantaneousRates) {
  // An aircraft rolling, accelerating, turning and climbing. Over every
  // interval the increments agree with the integral of the instantaneous f
  // and w, evaluated by the end-corrected trapezoid (Euler-Maclaurin,
  // integral = dt/2 (x_k + x_k+1) - dt/24 (x_k+2 - x_k+1 - x_k + x_k-1) + O(dt^5)),
  // up to what separates the mechanization's discrete model from the
  // continuous one: coning, dt^3/12 |w x w'|, and for dv the second-order
  // rotation terms of resolving a specific force that is not constant in body
  // axes with the mechanization's average attitude (which assumes a constant
  // rate), of order (|w| dt)^2 |f| dt + dt^3/12 (|w'| |f| + |w| |f'|) (sculling;
  // 1e-5 m/s while rolling at 60 deg/s), plus the start-of-interval gravity
  // and Coriolis (1/2 dt^2 (|grad g| v + 2 w_ie |a|) ~ 1e-7 m/s).
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 1000.0, .heading = 0.0, .speed = 100.0};
  spec.segments = {S(seg::Rotation{.axis = seg::Rotation::Axis::roll, .rate = 60 * deg, .angle = 360 * deg}),
                   S(seg::SpeedChange{.rate = 2.0, .duration = 10.0}), S(seg::Turn{.bank = 30 * deg, .angle = 90 * deg}),
                   S(seg::VerticalChange{.rate = 10.0, .by = 100.0})};
  const Truth t = generate_truth(spec, 100.0, natural_duration(spec) + 2.0);
  const auto integral = [&t](const std::vector<Vector3d>& x, std::int64_t k) -> Vector3d {
    return 0.5 * t.dt * (x[ix(k)] + x[ix(k + 1)]) - t.dt / 24.0 * (x[ix(k + 2)] - x[ix(k + 1)] - x[ix(k)] + x[ix(k - 1)]);
  };
  const double dt = t.dt;
  // The quadrature needs smooth integrands: skip stencils [k-1, k+2] that hold a
  // ramp end, where the third derivative of the shaping pulse jumps.
  std::vector<double> kinks;
  for (const Piece& p : plan_segments(spec, 1e9).pieces)
    for (double tk : {p.t0, p.t0 + p.tau, p.t0 + p.duration - p.tau, p.t0 + p.duration}) kinks.push_back(tk);
  const auto near_kink = [&](std::int64_t k) {
    for (double tk : kinks)
      if (tk >= t.time(k - 1) - 1e-9 && tk <= t.time(k + 2) + 1e-9) return true;
    return false;
  };
  double worst_dv = 0.0, worst_dth = 0.0;  // error / bound
  double max_ddv = 0.0, max_dth = 0.0;
  std::int64_t used = 0;
  for (std::int64_t k = 1; k + 2 < t.epochs(); ++k) {
    if (near_kink(k)) continue;
    ++used;
    const Vector3d& w = t.w_ib_b[ix(k)];
    const Vector3d w_dot = (t.w_ib_b[ix(k + 1)] - t.w_ib_b[ix(k)]) / dt;
    const double coning = dt * dt * dt / 12.0 * w.cross(w_dot).norm();
    const double f = t.f_ib_b[ix(k)].norm();
    const double f_dot = (t.f_ib_b[ix(k + 1)] - t.f_ib_b[ix(k)]).norm() / dt;
    const double rotation =
        std::pow(w.norm() * dt, 2) * f * dt + dt * dt * dt / 12.0 * (w_dot.norm() * f + w.norm() * f_dot);
    const double ddv = (t.dv_ib_b[ix(k)] - integral(t.f_ib_b, k)).norm();
    const double dth = (t.dtheta_ib_b[ix(k)] - integral(t.w_ib_b, k)).norm();
    max_ddv = std::max(max_ddv, ddv);
    max_dth = std::max(max_dth, dth);
    // 1e-7 m/s: 1/2 dt^2 (|grad g| v + 2 w_ie |a|) = 6e-8 m/s at 118 m/s and 5.7 m/s^2.
    worst_dv = std::max(worst_dv, ddv / (2.0 * rotation + 1e-7));
    worst_dth = std::max(worst_dth, dth / (2.0 * coning + 1e-9));
  }
  std::cout << "    max |dv - integral(f)| = " << max_ddv << " m/s, max |dtheta - integral(w)| = " << max_dth
            << " rad; largest ratio to the model bound " << worst_dv << ", " << worst_dth << "\n";
  EXPECT_LT(worst_dv, 1.0);
  EXPECT_LT(worst_dth, 1.0);
  EXPECT_GT(used, t.intervals() - 60);
}

TEST(TrajectorySegments, ShortListContinuesAtConstantVelocityAndLongListIsTruncated) {
  TrajectorySpec spec;
  spec.start = {.latitude = 10 * deg, .longitude = 20 * deg, .height = 0.0, .heading = 0.0};
  spec.segments = {S(seg::SpeedChange{.rate = 1.0, .to_speed = 5.0}), S(seg::Turn{.rate = 10 * deg, .angle = 45 * deg})};
  const double T = natural_duration(spec);  // 6 s + 5.5 s
  EXPECT_NEAR(T, 11.5, 1e-12);
  const Truth t = generate_truth(spec, 100.0, 30.0);
  const std::int64_t kT = std::llround(T * 100);
  for (std::int64_t k = kT; k < t.epochs(); k += 300) {
    EXPECT_LT((t.v_eb_n(k) - t.v_eb_n(kT)).norm(), 1e-9) << k;
    EXPECT_NEAR(wrap_pi(t.euler(k).z() - 45 * deg), 0.0, 1e-12);
  }
  const Truth shorter = generate_truth(spec, 100.0, 3.0);  // truncated inside the acceleration
  EXPECT_EQ(shorter.epochs(), 301);
  EXPECT_EQ(shorter.r_eb_e.back(), t.r_eb_e[300]);
}

TEST(TrajectorySegments, RepeatRunsItsSegmentsCountTimes) {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 30 * deg, .speed = 15.0};
  seg::Repeat r;
  r.count = 3;
  r.segments = {S(seg::Cruise{.duration = 40.0}), S(seg::Turn{.rate = 9 * deg, .to_heading = 210 * deg}),
                S(seg::Cruise{.duration = 40.0}), S(seg::Turn{.rate = -9 * deg, .to_heading = 30 * deg})};
  spec.segments = {S(r)};
  const SegmentPlan plan = plan_segments(spec, 1e9);
  EXPECT_EQ(plan.pieces.size(), 12u);
  EXPECT_NEAR(plan.t_end, 3 * (80.0 + 2 * 21.0), 1e-9);
  EXPECT_NEAR(plan.end.heading, 30 * deg, 1e-12);
  // The horizon stops the expansion.
  EXPECT_EQ(plan_segments(spec, 100.0).pieces.size(), 3u);
}

TEST(TrajectorySegments, ErrorsNameTheSegment) {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 30 * deg};
  // A turn at zero rate never reaches its heading.
  spec.segments = {S(seg::Static{.duration = 1.0}), S(seg::Turn{.rate = 0.0, .to_heading = 90 * deg})};
  EXPECT_NE(error_of(spec).find("segments[1]: turn: the yaw rate is zero"), std::string::npos) << error_of(spec);
  // A static segment while moving.
  spec.segments = {S(seg::SpeedChange{.to_speed = 5.0, .duration = 5.0}), S(seg::Static{.duration = 1.0})};
  EXPECT_NE(error_of(spec).find("segments[1]: static: the body is moving at 5 m/s"), std::string::npos) << error_of(spec);
  // Decelerating below zero.
  spec.segments = {S(seg::SpeedChange{.to_speed = 5.0, .duration = 5.0}),
                   S(seg::SpeedChange{.decelerate = true, .rate = 1.0, .duration = 10.0})};
  EXPECT_NE(error_of(spec).find("segments[1]: decelerating at 1 m/s^2 for 10 s from 5 m/s takes the speed below zero"),
            std::string::npos)
      << error_of(spec);
  // Accelerate to a lower speed; climb to a lower height; a climb at rest.
  spec.start.speed = 10.0;
  spec.segments = {S(seg::SpeedChange{.rate = 1.0, .to_speed = 5.0})};
  EXPECT_NE(error_of(spec).find("segments[0]: accelerate to 5 m/s from 10 m/s can never be met"), std::string::npos);
  spec.segments = {S(seg::VerticalChange{.rate = 1.0, .to_height = 100.0})};
  EXPECT_NE(error_of(spec).find("segments[0]: climb to 100 m from 300 m can never be met"), std::string::npos);
  spec.segments = {S(seg::VerticalChange{.rate = 20.0, .by = 100.0})};
  EXPECT_NE(error_of(spec).find("is not below the speed"), std::string::npos);
  spec.start.speed = 0.0;
  spec.segments = {S(seg::Turn{.bank = 20 * deg, .angle = 90 * deg})};
  EXPECT_NE(error_of(spec).find("segments[0]: turn: a banked (coordinated) turn needs a speed above zero"),
            std::string::npos);
  // Inside a repeat: the path and the repetition.
  spec.start.speed = 10.0;
  seg::Repeat r;
  r.count = 3;
  r.segments = {S(seg::Cruise{.duration = 1.0}), S(seg::SpeedChange{.decelerate = true, .rate = 1.0, .duration = 5.0})};
  spec.segments = {S(seg::Cruise{.duration = 1.0}), S(r)};
  const std::string e = error_of(spec);
  EXPECT_NE(e.find("segments[1].repeat.segments[1]: decelerating"), std::string::npos) << e;
  EXPECT_NE(e.find("(repetition 3 of 3)"), std::string::npos) << e;  // 10 -> 6 -> 2 -> below zero
  // A negative start speed.
  spec.start.speed = -1.0;
  spec.segments.clear();
  EXPECT_NE(error_of(spec).find("start.speed: speed below zero"), std::string::npos);
}

// ---------------------------------------------------------------- waypoints

TEST(TrajectoryWaypoints, SmoothPathPassesThroughTheWaypointsAtTheirSpeeds) {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 90 * deg, .speed = 10.0};
  const double dlat = 1.0 / nav::meridian_radius(45 * deg);                          // [rad/m]
  const double dlon = 1.0 / (nav::transverse_radius(45 * deg) * std::cos(45 * deg));  // [rad/m]
  spec.waypoints = {{45 * deg, 7 * deg + 500 * dlon, 300.0, 15.0},
                    {45 * deg + 500 * dlat, 7 * deg + 800 * dlon, 310.0, 20.0},
                    {45 * deg + 1000 * dlat, 7 * deg + 300 * dlon, 300.0, 12.0}};
  const WaypointPath path(spec.start, spec.waypoints);
  const double T = natural_duration(spec);
  EXPECT_DOUBLE_EQ(T, path.end_time());
  const Truth t = generate_truth(spec, 100.0, std::ceil(T) + 10.0);
  for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
    const double ti = path.time_at(i);
    const std::int64_t k = std::llround(ti * 100.0);
    const Waypoint& w = spec.waypoints[i];
    const Vector3d r_w = nav::geodetic_to_ecef({w.latitude, w.longitude, w.height});
    // Within the distance covered in the rounding of t_i to an epoch (< 0.005 s * 20 m/s)
    // plus the trapezoidal integration error (sub-mm).
    EXPECT_LT((t.r_eb_e[ix(k)] - r_w).norm(), 20.0 * std::abs(t.time(k) - ti) + 1e-3) << i;
    EXPECT_NEAR(t.v_eb_n(k).norm(), w.speed, 0.2 * std::abs(t.time(k) - ti) + 1e-9) << i;
  }
  // After the last waypoint: constant velocity.
  const std::int64_t kT = std::llround(std::ceil(T) * 100.0);
  EXPECT_LT((t.v_eb_n(kT) - t.v_eb_n(t.epochs() - 1)).norm(), 1e-9);
  // C1 attitude and C2 velocity: no jumps anywhere.
  double max_df = 0.0;
  for (std::int64_t k = 0; k + 1 < t.epochs(); ++k)
    max_df = std::max(max_df, (t.f_ib_b[ix(k + 1)] - t.f_ib_b[ix(k)]).norm());
  EXPECT_LT(max_df, 0.05);
  // Round trip.
  nav::NavState s = t.state(0);
  for (std::int64_t k = 0; k < t.intervals(); ++k) s = nav::mechanize(s, t.increment(k), t.dt);
  EXPECT_LT((s.r_eb_e - t.r_eb_e.back()).norm(), 1e-6);
}

TEST(TrajectoryWaypoints, ErrorsNameTheWaypoint) {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 0.0, .speed = 10.0};
  spec.waypoints = {{45.01 * deg, 7 * deg, 300.0, 10.0}, {45.01 * deg, 7 * deg, 300.0, 10.0}};
  EXPECT_NE(error_of(spec).find("waypoints[1]: waypoint coincides with the previous point"), std::string::npos)
      << error_of(spec);
  spec.waypoints = {{45.01 * deg, 7 * deg, 300.0, 0.0}};
  EXPECT_NE(error_of(spec).find("waypoints[0]: waypoint speed must be above zero"), std::string::npos);
  spec.waypoints = {{45.01 * deg, 7 * deg, 300.0, 10.0}};
  spec.start.speed = 0.0;
  EXPECT_NE(error_of(spec).find("start.speed"), std::string::npos);
}

// ---------------------------------------------------------------- memory

TEST(TrajectoryTruth, MemoryPerEpochIsDocumentedAndAnHourFitsIn100MB) {
  EXPECT_EQ(Truth::bytes_per_epoch, 176u);
  EXPECT_LT(Truth::bytes_per_epoch * 360001u, 100u * 1000u * 1000u);
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 0.0};
  const Truth t = generate_truth(spec, 100.0, 100.0);
  EXPECT_EQ(t.epochs(), 10001);
  EXPECT_EQ(t.intervals(), 10000);
  EXPECT_LE(t.memory_bytes(), Truth::bytes_per_epoch * 10001u);
  EXPECT_GE(t.memory_bytes(), Truth::bytes_per_epoch * 10000u);
  // Time is k dt, never accumulated.
  EXPECT_EQ(t.time(10000), 10000 * 0.01);
  // Durations that are not a whole number of intervals end at the last whole one.
  EXPECT_EQ(generate_truth(spec, 100.0, 1.234).epochs(), 124);
}
