// Navigation-error definition, GNSS measurement Jacobians, and the INS/GNSS
// filter on a stationary IMU built in the test (no sim/ code).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/aiding/land_vehicle.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "nav/gnss/loosely_coupled.hpp"
#include "nav/gnss/tightly_coupled.hpp"
#include "nav/ins/error_model.hpp"
#include "nav/ins/error_state.hpp"
#include "nav/ins/mechanization.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/state_blocks.hpp"

// ---------------------------------------------------------------------------
// Allocation counter (one per executable): tests/support/allocation_counter.hpp.
#include "support/allocation_counter.hpp"

namespace navmc::nav {
namespace {

using units::deg;
template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

NavState state_at(double lat, double lon, double h, const Vector3d& rpy, const Vector3d& v_eb_n) {
  NavState s;
  s.r_eb_e = geodetic_to_ecef({lat, lon, h});
  const Matrix3d C_n_e = C_e_n(lat, lon).transpose();
  s.C_b_e = C_n_e * euler_to_dcm(rpy);
  s.v_eb_e = C_n_e * v_eb_n;
  return s;
}

// ---------------------------------------------------------------------------
// Navigation-error sign and round trip

TEST(NavError, SignConventionAndRoundTrip) {
  const NavState ref = state_at(51.0 * deg, -1.0 * deg, 80.0, Vector3d(3.0, -2.0, 135.0) * deg, Vector3d(20, 5, -1));
  const Vector3d dpsi(2e-3, -1e-3, 4e-3), dv(0.3, -0.2, 0.1), dr(5.0, -7.0, 3.0);
  NavState est;
  est.C_b_e = exp_so3(dpsi) * ref.C_b_e;  // C_est = (I + [dpsi x]) C_true to first order
  est.v_eb_e = ref.v_eb_e + dv;
  est.r_eb_e = ref.r_eb_e + dr;
  const NavError dx = nav_error(est, ref);
  EXPECT_LT((dx.segment<3>(ix::att) - dpsi).norm(), 1e-15);
  EXPECT_LT((dx.segment<3>(ix::vel) - dv).norm(), 1e-13);
  EXPECT_LT((dx.segment<3>(ix::pos) - dr).norm(), 1e-8);  // eps |r| = 1e-9 m
  // First-order form of the attitude definition.
  const Matrix3d first_order = (Matrix3d::Identity() + skew(dpsi)) * ref.C_b_e;
  EXPECT_LT((est.C_b_e - first_order).cwiseAbs().maxCoeff(), dpsi.squaredNorm());
  // remove_nav_error(est, nav_error(est, ref)) == ref up to rounding.
  const NavState back = remove_nav_error(est, dx);
  EXPECT_LT((back.C_b_e - ref.C_b_e).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((back.v_eb_e - ref.v_eb_e).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((back.r_eb_e - ref.r_eb_e).cwiseAbs().maxCoeff(), 2e-9);
  // And the other way: nav_error(est, remove_nav_error(est, dx)) == dx, large angles included.
  for (const double scale : {1e-9, 1e-3, 1.0, 3.0}) {
    NavError d;
    d << Vector3d(0.2, -0.5, 0.8).normalized() * scale, dv, dr;
    const NavError d2 = nav_error(est, remove_nav_error(est, d));
    EXPECT_LT((d2.segment<3>(ix::att) - d.segment<3>(ix::att)).norm(), 1e-14 * std::max(1.0, scale)) << scale;
    EXPECT_LT((d2.tail<6>() - d.tail<6>()).norm(), 2e-9) << scale;
  }
}

TEST(SensorCorrection, InvertsTheSensorModel) {
  // seed (4): measured = b dt + (I + M) true, no noise; correct_increment returns the truth.
  ImuErrorEstimate e;
  e.b_a = Vector3d(9e-3, -1.3e-2, 8e-3);
  e.b_g = Vector3d(-4e-5, 6e-5, -4e-5);
  e.M_a << 5e-2, -1.5e-2, 1e-2, -7.5e-3, -6e-2, 1.25e-2, -1.25e-2, 5e-3, 2e-2;
  e.M_g << 4e-2, -1.4e-2, 1.25e-2, 0.0, -3e-2, -7.5e-3, 0.0, 0.0, -1.75e-2;
  const double dt = 0.01;
  ImuIncrement truth;
  truth.dv_ib_b = Vector3d(0.02, -0.03, -0.098);
  truth.dtheta_ib_b = Vector3d(1e-3, -2e-3, 5e-4);
  ImuIncrement meas;
  meas.dv_ib_b = e.b_a * dt + (Matrix3d::Identity() + e.M_a) * truth.dv_ib_b;
  meas.dtheta_ib_b = e.b_g * dt + (Matrix3d::Identity() + e.M_g) * truth.dtheta_ib_b;
  const ImuIncrement c = correct_increment(meas, e, dt);
  // Rounding only: a few eps of the increments.
  EXPECT_LT((c.dv_ib_b - truth.dv_ib_b).norm(), 8.0 * 2.2e-16 * truth.dv_ib_b.norm());
  EXPECT_LT((c.dtheta_ib_b - truth.dtheta_ib_b).norm(), 8.0 * 2.2e-16 * truth.dtheta_ib_b.norm());
  // First-order form quoted in error_state.hpp: f^ = f~ - b^ - M^ f~ + O(M^2).
  const Vector3d lin = meas.dv_ib_b - e.b_a * dt - e.M_a * meas.dv_ib_b;
  EXPECT_LT((c.dv_ib_b - lin).norm(), 2.0 * e.M_a.squaredNorm() * meas.dv_ib_b.norm());
}

TEST(SensorStates, AddSensorStatesLayout) {
  Vec<33> x;
  for (int i = 0; i < 33; ++i) x(i) = 1.0 + i;
  const ImuErrorEstimate e = add_sensor_states<33>(ImuErrorEstimate{}, x, standard_layout(33));
  EXPECT_EQ(e.b_a, Vector3d(10, 11, 12));
  EXPECT_EQ(e.b_g, Vector3d(13, 14, 15));
  EXPECT_EQ(e.M_a.diagonal(), Vector3d(16, 17, 18));
  EXPECT_EQ(e.M_g.diagonal(), Vector3d(19, 20, 21));
  Matrix3d Ma;  // off-diagonal row-major (0,1),(0,2),(1,0),(1,2),(2,0),(2,1) = 22..27
  Ma << 16, 22, 23, 24, 17, 25, 26, 27, 18;
  EXPECT_EQ(e.M_a, Ma);
  EXPECT_EQ(e.M_g(2, 1), 33.0);
  const ImuErrorEstimate e15 = add_sensor_states<15>(ImuErrorEstimate{}, Vec<15>(x.head<15>()), standard_layout(15));
  EXPECT_EQ(e15.M_a, Matrix3d::Zero());
}

// ---------------------------------------------------------------------------
// Measurement Jacobians against central differences through nav_error /
// remove_nav_error and add_sensor_states (the truth is built from the
// estimate and the error state exactly as the filter's feedback does).

template <int N>
Vec<N> measurement_steps(const StateLayout& L) {
  Vec<N> h;
  // Attitude 1e-3 rad: third-order terms (1e-3)^2 / 6 ~ 2e-7 relative, while
  // position rounding (eps |r| = 1.4e-9 m) stays below 1e-6 of the response
  // |C l| * 2e-3 m.
  h.template segment<3>(ix::att).setConstant(1e-3);
  h.template segment<3>(ix::vel).setConstant(0.1);
  h.template segment<3>(ix::pos).setConstant(10.0);
  h.template segment<3>(ix::ba).setConstant(1e-3);
  h.template segment<3>(ix::bg).setConstant(1e-5);
  for (int i = 15; i < N; ++i) h(i) = 1e-4;
  if (L.gmg >= 0) {
    h.template segment<3>(L.gma).setConstant(1e-3);
    h.template segment<3>(L.gmg).setConstant(1e-5);
  }
  if (L.gg >= 0) h.template segment<9>(L.gg).setConstant(1e-6);
  return h;
}


template <int M, int N>
void expect_H_matches(const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, N>& Hn,
                      const std::string& what, const StateLayout& L = standard_layout(N)) {
  const std::vector<int> cb = test::block_starts(L);
  for (int r0 = 0; r0 < M; r0 += 3)
    for (size_t bj = 0; bj + 1 < cb.size(); ++bj) {
      const int c0 = cb[bj], nc = cb[bj + 1] - cb[bj];
      const Eigen::MatrixXd Ha = H.block(r0, c0, 3, nc), Hb = Hn.block(r0, c0, 3, nc);
      if (Ha.norm() > 0.0) {
        EXPECT_LT((Hb - Ha).norm() / Ha.norm(), 1e-5) << what << " block (" << r0 << "," << c0 << ")\n"
                                                      << Ha << "\nnumerical\n"
                                                      << Hb;
      } else {
        EXPECT_LT(Hb.cwiseAbs().maxCoeff(), 1e-9) << what << " zero block (" << r0 << "," << c0 << ")\n" << Hb;
      }
    }
}

struct HCase {
  std::string name;
  NavState est;
  Vector3d w_meas;  // raw angular rate [rad/s]
  ImuErrorEstimate applied;
};

std::vector<HCase> h_cases() {
  std::vector<HCase> cs;
  {
    HCase c;
    c.name = "stationary";
    c.est = state_at(45.0 * deg, 0.0, 0.0, Vector3d(0.0, 0.0, 30.0) * deg, Vector3d::Zero());
    c.w_meas = c.est.C_b_e.transpose() * omega_ie_e();
    cs.push_back(c);
  }
  {
    HCase c;
    c.name = "turning_250mps_with_estimate";
    c.est = state_at(-20.0 * deg, 150.0 * deg, 9000.0, Vector3d(25.0, 5.0, 80.0) * deg, Vector3d(50, 240, -2));
    c.w_meas = Vector3d(0.3, -0.2, 0.5);
    c.applied.b_g = Vector3d(1e-4, -2e-4, 5e-5);
    c.applied.M_g << 4e-2, -1.4e-2, 1.25e-2, 0.0, -3e-2, -7.5e-3, 0.0, 0.0, -1.75e-2;
    cs.push_back(c);
  }
  return cs;
}

// f_hat: the corrected specific force the G_g columns use (the truth's
// g-dependent gyro error is G_g f; f = f^ here, so the difference is exact).
template <int N>
void check_measurement_jacobians(const StateLayout& L = standard_layout(N)) {
  const Vector3d l_ba_b(1.2, -0.4, -0.9);
  const Vector3d f_hat(0.4, -0.3, -9.7);
  const Eigen::Matrix<double, 6, 6> R6 = Eigen::Matrix<double, 6, 6>::Identity();
  for (const HCase& c : h_cases()) {
    const Matrix3d A_g = sensor_correction_matrix(c.applied.M_g);
    const Vector3d w_hat = A_g * (c.w_meas - c.applied.gyro_bias() - c.applied.G_g * f_hat);
    auto truth_of = [&](const Vec<N>& dx, Vector3d* w_true) {
      const ImuErrorEstimate ts = add_sensor_states<N>(c.applied, dx, L);
      *w_true = sensor_correction_matrix(ts.M_g) * (c.w_meas - ts.gyro_bias() - ts.G_g * f_hat);
      return remove_nav_error(c.est, dx.template head<9>());
    };
    auto z_pos = [&](const Vec<N>& dx) -> Vector3d {
      Vector3d w;
      const NavState t = truth_of(dx, &w);
      return position_measurement<N>(c.est, l_ba_b, antenna_position(t, l_ba_b), Matrix3d::Identity()).z;
    };
    auto z_pv = [&](const Vec<N>& dx) -> Vec6 {
      Vector3d w;
      const NavState t = truth_of(dx, &w);
      return position_velocity_measurement<N>(c.est, w_hat, f_hat, A_g, l_ba_b, antenna_position(t, l_ba_b),
                                              antenna_velocity(t, w, l_ba_b), R6, L)
          .z;
    };
    const Vec<N> zero = Vec<N>::Zero();
    // At the truth = estimate the innovation is zero (rounding of |r| = 6.4e6 m: eps |r| = 1.4e-9 m).
    EXPECT_LT(z_pv(zero).norm(), 1e-8);
    const auto mp = position_measurement<N>(c.est, l_ba_b, Vector3d::Zero(), Matrix3d::Identity());
    const auto mpv =
        position_velocity_measurement<N>(c.est, w_hat, f_hat, A_g, l_ba_b, Vector3d::Zero(), Vector3d::Zero(), R6, L);
    const Eigen::Matrix<double, 3, N> Hp = test::numerical_jacobian<3, N>(z_pos, zero, measurement_steps<N>(L));
    const Eigen::Matrix<double, 6, N> Hpv = test::numerical_jacobian<6, N>(z_pv, zero, measurement_steps<N>(L));
    const std::string what = "N=" + std::to_string(N) + " " + c.name;
    expect_H_matches<3, N>(mp.H, Hp, what + " position", L);
    expect_H_matches<6, N>(mpv.H, Hpv, what + " position+velocity", L);
    EXPECT_EQ(mpv.H.template topRows<3>(), mp.H);
    EXPECT_EQ(mpv.R, R6);
    if (c.name == "stationary") {
      // Groves' attitude block [(C^ (w^ x l) - Omega_ie C^ l) x] misses [(C^ l) x] Omega_ie,
      // which is as large as the block itself for a stationary IMU.
      const Vector3d l_e = c.est.C_b_e * l_ba_b;
      const Matrix3d groves = skew(c.est.C_b_e * w_hat.cross(l_ba_b) - Omega_ie_e() * l_e);
      const Matrix3d Hn = Hpv.template block<3, 3>(3, ix::att);
      EXPECT_GT((groves - Hn).norm() / Hn.norm(), 0.1);
    }
  }
}

TEST(LooselyCoupled, JacobiansMatchCentralDifferences15) { check_measurement_jacobians<15>(); }
TEST(LooselyCoupled, JacobiansMatchCentralDifferences21) { check_measurement_jacobians<21>(); }
TEST(LooselyCoupled, JacobiansMatchCentralDifferences33) { check_measurement_jacobians<33>(); }
TEST(LooselyCoupled, JacobiansMatchCentralDifferencesGSensitivityGaussMarkov48) {
  check_measurement_jacobians<48>(state_layout(StateSet::g_sensitivity, true));
}

// Tightly coupled rows (nav/gnss/tightly_coupled.hpp) against central
// differences of the measured-minus-predicted pseudorange and range rate,
// the truth built from the error state as above, its clock c = c^ - dc.
template <int N>
void check_tight_jacobians(const StateLayout& L) {
  ASSERT_GE(L.clk, 0);
  const Vector3d l_ba_b(1.2, -0.4, -0.9);
  const Vector3d f_hat(0.4, -0.3, -9.7);
  const double c_hat = 1.2e4, d_hat = 95.0;
  for (const HCase& c : h_cases()) {
    const Matrix3d A_g = sensor_correction_matrix(c.applied.M_g);
    const Vector3d w_hat = A_g * (c.w_meas - c.applied.gyro_bias() - c.applied.G_g * f_hat);
    // Two satellites: one high, one low, of the nominal radius.
    for (const Vector3d& dir_e : {Vector3d(0.3, 0.5, 0.8), Vector3d(-0.9, 0.2, 0.1)}) {
      SatelliteState sat;
      sat.r_es_e = c.est.r_eb_e + 2.0e7 * dir_e.normalized();
      sat.v_es_e = Vector3d(1200.0, -2500.0, 1800.0);
      auto truth_meas = [&](const Vec<N>& dx, double* rate) {
        const ImuErrorEstimate ts = add_sensor_states<N>(c.applied, dx, L);
        const Vector3d w = sensor_correction_matrix(ts.M_g) * (c.w_meas - ts.gyro_bias() - ts.G_g * f_hat);
        const NavState t = remove_nav_error(c.est, dx.template head<9>());
        const RangingPrediction p = predict_ranging(sat, antenna_position(t, l_ba_b), antenna_velocity(t, w, l_ba_b),
                                                    c_hat - dx(L.clk), d_hat - dx(L.clk + 1));
        *rate = p.pseudo_range_rate;
        return p.pseudorange;
      };
      auto z_rho = [&](const Vec<N>& dx) -> Eigen::Matrix<double, 1, 1> {
        double rate = 0.0;
        const double rho = truth_meas(dx, &rate);
        return pseudorange_measurement<N>(c.est, w_hat, f_hat, A_g, l_ba_b, c_hat, d_hat, sat, rho, 1.0, L).z;
      };
      auto z_rate = [&](const Vec<N>& dx) -> Eigen::Matrix<double, 1, 1> {
        double rate = 0.0;
        (void)truth_meas(dx, &rate);
        return range_rate_measurement<N>(c.est, w_hat, f_hat, A_g, l_ba_b, c_hat, d_hat, sat, rate, 1.0, L).z;
      };
      const Vec<N> zero = Vec<N>::Zero();
      EXPECT_LT(std::abs(z_rho(zero)(0)), 1e-7);
      EXPECT_LT(std::abs(z_rate(zero)(0)), 1e-9);
      const auto mr = pseudorange_measurement<N>(c.est, w_hat, f_hat, A_g, l_ba_b, c_hat, d_hat, sat, 0.0, 2.0, L);
      const auto mv = range_rate_measurement<N>(c.est, w_hat, f_hat, A_g, l_ba_b, c_hat, d_hat, sat, 0.0, 3.0, L);
      EXPECT_EQ(mr.R(0, 0), 2.0);
      EXPECT_EQ(mv.R(0, 0), 3.0);
      // The clock enters linearly: steps of 1 m and 0.1 m/s keep the rounding
      // of a 2e7 m pseudorange (eps rho = 4e-9 m) below 1e-8 of the response.
      Vec<N> h = measurement_steps<N>(L);
      h(L.clk) = 1.0;
      h(L.clk + 1) = 0.1;
      const Eigen::Matrix<double, 1, N> Hr = test::numerical_jacobian<1, N>(z_rho, zero, h);
      const Eigen::Matrix<double, 1, N> Hv = test::numerical_jacobian<1, N>(z_rate, zero, h);
      // Block by block, relative to the largest entry of the same block of
      // states (a small block judged on its own scale), with an absolute
      // floor of 1e-8 for the rounding of the difference quotient: the range
      // rate rounds to ~eps x 4 km/s = 1e-12 m/s, over 2 h = 2e-4 (the
      // scale-factor steps) that is 5e-9.
      const std::vector<int> cb = test::block_starts(L);
      for (int which = 0; which < 2; ++which) {
        const Eigen::Matrix<double, 1, N>& Ha = which == 0 ? mr.H : mv.H;
        const Eigen::Matrix<double, 1, N>& Hn = which == 0 ? Hr : Hv;
        for (std::size_t bj = 0; bj + 1 < cb.size(); ++bj) {
          const int c0 = cb[bj], nc = cb[bj + 1] - cb[bj];
          const double scale = Ha.segment(c0, nc).cwiseAbs().maxCoeff();
          const double err = (Ha.segment(c0, nc) - Hn.segment(c0, nc)).cwiseAbs().maxCoeff();
          if (scale > 0.0) {
            EXPECT_LT(err, 1e-5 * scale + 1e-8) << c.name << (which == 0 ? " pseudorange" : " range rate") << " block "
                                         << c0 << "\n" << Ha.segment(c0, nc) << "\nnumerical\n" << Hn.segment(c0, nc);
          } else {
            EXPECT_LT(err, 1e-9) << c.name << (which == 0 ? " pseudorange" : " range rate") << " zero block " << c0;
          }
        }
      }
      EXPECT_EQ(mr.H(0, L.clk), -1.0);
      EXPECT_EQ(mr.H(0, L.clk + 1), 0.0);
      EXPECT_EQ(mv.H(0, L.clk + 1), -1.0);
      EXPECT_EQ(mv.H(0, L.clk), 0.0);
    }
  }
}

TEST(TightlyCoupled, JacobiansMatchCentralDifferences17) {
  check_tight_jacobians<21>(state_layout(StateSet::biases, false, kNoTerms, true));
}
TEST(TightlyCoupled, JacobiansMatchCentralDifferencesScaleFactorsGaussMarkov29) {
  check_tight_jacobians<33>(state_layout(StateSet::scale_factors, true, kNoTerms, true));
}
TEST(TightlyCoupled, JacobiansMatchCentralDifferencesGSensitivity44) {
  check_tight_jacobians<48>(state_layout(StateSet::g_sensitivity, false, kNoTerms, true));
}

// Land-vehicle rows (nav/aiding/land_vehicle.hpp) against central
// differences of measured-minus-predicted, the truth built from the error
// state as above: sensors by add_sensor_states, navigation by
// remove_nav_error, odometer scale factor s = s^ + x_s and mounting
// C_b_v = exp([(0, x_my, x_mz) x]) C^_b_v.
template <int N>
void check_vehicle_jacobians(const StateLayout& L) {
  ASSERT_GE(L.veh, 0);
  const Vector3d l_bw_b(-1.3, 0.75, 0.35);
  const Vector3d f_hat(0.4, -0.3, -9.7);
  const double s_hat = 0.012;
  const Matrix3d C_hat = mounting_dcm(Vector3d(0.01, -0.02, 0.03));
  for (const HCase& c : h_cases()) {
    const Matrix3d A_g = sensor_correction_matrix(c.applied.M_g);
    const Vector3d w_hat = A_g * (c.w_meas - c.applied.gyro_bias() - c.applied.G_g * f_hat);
    struct TrueWheel {
      NavState nav;
      Vector3d w_ib_b, u_v;
      double s;
    };
    auto truth_of = [&](const Vec<N>& dx) {
      TrueWheel t;
      const ImuErrorEstimate ts = add_sensor_states<N>(c.applied, dx, L);
      t.w_ib_b = sensor_correction_matrix(ts.M_g) * (c.w_meas - ts.gyro_bias() - ts.G_g * f_hat);
      t.nav = remove_nav_error(c.est, dx.template head<9>());
      const Matrix3d C_true = exp_so3(Vector3d(0.0, dx(L.veh + 1), dx(L.veh + 2))) * C_hat;
      t.u_v = wheel_velocity_v(t.nav, t.w_ib_b, l_bw_b, C_true);
      t.s = s_hat + dx(L.veh);
      return t;
    };
    const VehicleRows<N> rows(c.est, w_hat, f_hat, A_g, l_bw_b, C_hat, L);
    auto z_odo = [&](const Vec<N>& dx) -> Eigen::Matrix<double, 1, 1> {
      const TrueWheel t = truth_of(dx);
      return rows.odometer((1.0 + t.s) * t.u_v.x(), s_hat, 1.0).z;
    };
    auto z_nhc = [&](const Vec<N>& dx) -> Eigen::Vector2d {
      const TrueWheel t = truth_of(dx);
      return rows.nonholonomic(t.u_v.template tail<2>(), Eigen::Matrix2d::Identity()).z;
    };
    auto z_zupt = [&](const Vec<N>& dx) -> Vector3d {
      return zero_velocity_measurement<N>(c.est, truth_of(dx).nav.v_eb_e, 1.0).z;
    };
    auto z_zaru = [&](const Vec<N>& dx) -> Vector3d {
      const TrueWheel t = truth_of(dx);
      return zero_angular_rate_measurement<N>(c.est, w_hat, f_hat, A_g, L, earth_referenced_rate(t.nav, t.w_ib_b),
                                              1.0)
          .z;
    };
    const Vec<N> zero = Vec<N>::Zero();
    // At the estimate the truth's measurements are the predictions: zero innovations.
    EXPECT_LT(std::abs(z_odo(zero)(0)), 1e-12);
    EXPECT_LT(z_nhc(zero).norm(), 1e-12);
    EXPECT_LT(z_zupt(zero).norm(), 1e-12);
    EXPECT_LT(z_zaru(zero).norm(), 1e-15);
    const Vec<N> h = measurement_steps<N>(L);
    const auto m_odo = rows.odometer(0.0, s_hat, 2.0);
    const auto m_nhc = rows.nonholonomic(Eigen::Vector2d::Zero(), 3.0 * Eigen::Matrix2d::Identity());
    const auto m_zupt = zero_velocity_measurement<N>(c.est, Vector3d::Zero(), 4.0);
    const auto m_zaru = zero_angular_rate_measurement<N>(c.est, w_hat, f_hat, A_g, L, Vector3d::Zero(), 5.0);
    EXPECT_EQ(m_odo.R(0, 0), 2.0);
    EXPECT_EQ(m_nhc.R, 3.0 * Eigen::Matrix2d::Identity());
    EXPECT_EQ(m_zupt.R, 4.0 * Matrix3d::Identity());
    EXPECT_EQ(m_zaru.R, 5.0 * Matrix3d::Identity());
    // Rows of 1 and 2 stacked into 3-row blocks for expect_H_matches.
    Eigen::Matrix<double, 3, N> H_wheel, Hn_wheel;
    H_wheel << m_odo.H, m_nhc.H;
    Hn_wheel << test::numerical_jacobian<1, N>(z_odo, zero, h), test::numerical_jacobian<2, N>(z_nhc, zero, h);
    const std::string what = "N=" + std::to_string(N) + " " + c.name;
    expect_H_matches<3, N>(H_wheel, Hn_wheel, what + " odometer+NHC", L);
    expect_H_matches<3, N>(m_zupt.H, test::numerical_jacobian<3, N>(z_zupt, zero, h), what + " ZUPT", L);
    expect_H_matches<3, N>(m_zaru.H, test::numerical_jacobian<3, N>(z_zaru, zero, h), what + " ZARU", L);
    // The odometer sees its scale factor with the predicted forward speed.
    EXPECT_NEAR(m_odo.H(0, L.veh), rows.u_v.x(), 1e-12 * (1.0 + std::abs(rows.u_v.x())));
  }
}

TEST(LandVehicle, JacobiansMatchCentralDifferences18) {
  check_vehicle_jacobians<21>(state_layout(StateSet::biases, false, kNoTerms, false, true));
}
TEST(LandVehicle, JacobiansMatchCentralDifferencesGSensitivity45) {
  check_vehicle_jacobians<48>(state_layout(StateSet::g_sensitivity, false, kNoTerms, false, true));
}
TEST(LandVehicle, JacobiansMatchCentralDifferencesCrossCouplingsGaussMarkov42) {
  check_vehicle_jacobians<48>(state_layout(StateSet::cross_couplings, true, kNoTerms, false, true));
}

// ---------------------------------------------------------------------------
// Stationary IMU built here: body fixed to the Earth at 45 deg, heading 30 deg.
// The increments invert the mechanization exactly: dtheta = C_e_b omega_ie dt
// (so C_{e-}^{e+} C exp(dtheta) = C) and dv solves C_bbar dv = -g dt (so the
// velocity stays zero); f ~ -C_e_b g, w = C_e_b omega_ie.

struct Stationary {
  NavState truth;
  ImuIncrement inc;  // true increments over dt
  double dt;
};

Stationary stationary(double dt) {
  Stationary s;
  s.dt = dt;
  s.truth = state_at(45.0 * deg, 7.0 * deg, 120.0, Vector3d(0.0, 0.0, 30.0) * deg, Vector3d::Zero());
  s.inc.dtheta_ib_b = s.truth.C_b_e.transpose() * omega_ie_e() * dt;
  const Matrix3d C_bbar_e = average_attitude(s.truth.C_b_e, s.inc.dtheta_ib_b, dt);
  s.inc.dv_ib_b = C_bbar_e.partialPivLu().solve(-gravity_ecef(s.truth.r_eb_e) * dt);
  return s;
}

TEST(StationaryImu, IncrementsKeepTheMechanizationAtRest) {
  const Stationary s = stationary(0.01);
  NavState x = s.truth;
  for (int k = 0; k < 10000; ++k) x = mechanize(x, s.inc, s.dt);
  EXPECT_LT((x.r_eb_e - s.truth.r_eb_e).norm(), 1e-6);
  EXPECT_LT(x.v_eb_e.norm(), 1e-8);
  EXPECT_LT(log_so3(x.C_b_e * s.truth.C_b_e.transpose()).norm(), 1e-12);
  // f ~ -C_e_b g to the order of the interval-average attitude correction.
  EXPECT_LT((s.inc.dv_ib_b / s.dt + s.truth.C_b_e.transpose() * gravity_ecef(s.truth.r_eb_e)).norm(), 1e-9);
}

struct FilterSetup {
  FilterConfig config;
  Eigen::Matrix<double, 15, 15> P0;
};

FilterSetup bias_setup(Architecture a) {
  FilterSetup s;
  s.config.architecture = a;
  s.config.states = StateSet::biases;
  s.config.discretization = Discretization::first_order;
  s.config.covariance_interval = 10;
  s.config.lever_arm_b = Vector3d(0.5, 0.2, -1.0);
  s.config.imu.accel_noise.setConstant(1e-4);   // [m/s/sqrt(s)]
  s.config.imu.gyro_noise.setConstant(1e-6);    // [rad/sqrt(s)]
  s.config.imu.accel_bias_psd.setConstant(1e-12);
  s.config.imu.gyro_bias_psd.setConstant(1e-18);
  Vec<15> sd;
  sd << Vector3d::Constant(1e-4), Vector3d::Constant(0.01), Vector3d::Constant(1.0), Vector3d::Constant(1e-2),
      Vector3d::Constant(1e-5);
  s.P0 = sd.cwiseAbs2().asDiagonal();
  return s;
}

struct BiasRunResult {
  Vector3d b_est, b_sigma, b_sigma0;
  Vector3d r_err, r_sigma;
  int rejected;
  bool healthy;
};

// 300 s at 100 Hz with a constant accelerometer bias, 1 Hz exact antenna fixes (sigma 1 cm).
BiasRunResult run_bias_case(Architecture a, const Vector3d& b_true) {
  const Stationary s = stationary(0.01);
  const FilterSetup fs = bias_setup(a);
  InsGnssFilter<15> f(fs.config, s.truth, fs.P0);
  ImuIncrement meas = s.inc;
  meas.dv_ib_b += b_true * s.dt;  // seed (4) with b_a only
  const Vector3d r_ant = antenna_position(s.truth, fs.config.lever_arm_b);
  const Matrix3d R = 1e-4 * Matrix3d::Identity();
  for (int k = 1; k <= 30000; ++k) {
    f.propagate(meas, s.dt);
    if (k % 100 == 0) f.update_position(r_ant, R);
  }
  f.flush_covariance();
  BiasRunResult out;
  out.b_est = f.sensor_estimate().b_a;
  out.b_sigma = f.P().block<3, 3>(ix::ba, ix::ba).diagonal().cwiseSqrt();
  out.b_sigma0 = fs.P0.block<3, 3>(ix::ba, ix::ba).diagonal().cwiseSqrt();
  out.r_err = f.solution().r_eb_e - s.truth.r_eb_e;
  out.r_sigma = f.P().block<3, 3>(ix::pos, ix::pos).diagonal().cwiseSqrt();
  out.rejected = f.rejected_updates();
  out.healthy = f.healthy();
  return out;
}

void expect_bias_converged(const BiasRunResult& r, const Vector3d& b_true, const char* what) {
  std::printf("%s: b_true %s\n  b_est %.6e %.6e %.6e\n  sigma %.3e %.3e %.3e (sigma0 %.1e)\n  |r err| %.3e m\n",
              what, "3e-3 -2e-3 4e-3 m/s^2", r.b_est.x(), r.b_est.y(), r.b_est.z(), r.b_sigma.x(), r.b_sigma.y(),
              r.b_sigma.z(), r.b_sigma0.x(), r.r_err.norm());
  EXPECT_TRUE(r.healthy) << what;
  EXPECT_EQ(r.rejected, 0) << what;
  for (int i = 0; i < 3; ++i) {
    const double e = r.b_est(i) - b_true(i);
    EXPECT_LT(std::abs(e), 3.0 * r.b_sigma(i)) << what << " axis " << i;  // within 3 sigma of the filter's own P
    EXPECT_LT(std::abs(e), 0.2 * std::abs(b_true(i))) << what << " axis " << i;  // and moved towards the truth
    EXPECT_LT(std::abs(r.r_err(i)), 3.0 * r.r_sigma(i)) << what << " position axis " << i;
  }
  // Stationary and level (roll = pitch = 0): body z is vertical, and the
  // vertical bias is observable from position alone; its sigma collapses.
  EXPECT_LT(r.b_sigma.z(), 1e-2 * r.b_sigma0.z()) << what;
  // A horizontal bias is indistinguishable from a tilt (f error g * tilt), so
  // the filter splits it by the priors: with sigma_b0 = 1e-2 m/s^2 and
  // g sigma_tilt0 = g * 1e-4 rad, the bias sigma tends to
  // (sigma_b0^-2 + (g sigma_tilt0)^-2)^-1/2 and the estimate keeps the fraction
  // (g sigma_tilt0)^2 / (sigma_b0^2 + (g sigma_tilt0)^2) of the true bias as error.
  const double g = gravity_ecef(geodetic_to_ecef({45.0 * deg, 7.0 * deg, 120.0})).norm();
  const double gs = g * 1e-4, sb = r.b_sigma0.x();
  const double sigma_h = 1.0 / std::sqrt(1.0 / (sb * sb) + 1.0 / (gs * gs));
  const double fraction = gs * gs / (sb * sb + gs * gs);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(r.b_sigma(i) / sigma_h, 1.0, 0.05) << what << " axis " << i;
    EXPECT_NEAR((b_true(i) - r.b_est(i)) / (fraction * b_true(i)), 1.0, 0.1) << what << " axis " << i;
  }
}

TEST(InsGnssFilter, ClosedLoopEstimatesAccelerometerBiasStationary) {
  const Vector3d b_true(3e-3, -2e-3, 4e-3);
  expect_bias_converged(run_bias_case(Architecture::closed_loop, b_true), b_true, "closed loop");
}

TEST(InsGnssFilter, OpenLoopEstimatesAccelerometerBiasStationary) {
  const Vector3d b_true(3e-3, -2e-3, 4e-3);
  expect_bias_converged(run_bias_case(Architecture::open_loop, b_true), b_true, "open loop");
}

// With F and Qc constant (stationary), Van Loan is exact and the block
// machinery must not matter: exp(F k dt) = exp(F dt)^k, and the block Q
// equals the accumulated per-step Q.
TEST(InsGnssFilter, CovarianceIntervalIsExactForConstantDynamics) {
  const Stationary s = stationary(0.01);
  FilterSetup fs = bias_setup(Architecture::closed_loop);
  fs.config.discretization = Discretization::van_loan;
  fs.config.covariance_interval = 1;
  InsGnssFilter<15> f1(fs.config, s.truth, fs.P0);
  fs.config.covariance_interval = 50;
  InsGnssFilter<15> f50(fs.config, s.truth, fs.P0);
  fs.config.covariance_interval = 1000;  // longer than the run: only flushes by updates / flush_covariance
  InsGnssFilter<15> fall(fs.config, s.truth, fs.P0);
  const Vector3d r_ant = antenna_position(s.truth, fs.config.lever_arm_b);
  for (int k = 1; k <= 2000; ++k) {
    f1.propagate(s.inc, s.dt);
    f50.propagate(s.inc, s.dt);
    fall.propagate(s.inc, s.dt);
    if (k % 300 == 0) {
      f1.update_position(r_ant, Matrix3d::Identity());
      f50.update_position(r_ant, Matrix3d::Identity());
      fall.update_position(r_ant, Matrix3d::Identity());
    }
  }
  f1.flush_covariance();
  f50.flush_covariance();
  fall.flush_covariance();
  const double scale = f1.P().cwiseAbs().maxCoeff();
  EXPECT_LT((f50.P() - f1.P()).cwiseAbs().maxCoeff(), 1e-9 * scale);
  EXPECT_LT((fall.P() - f1.P()).cwiseAbs().maxCoeff(), 1e-9 * scale);
  // Per element, relative to sqrt(P_ii P_jj).
  const Vec<15> sd = f1.P().diagonal().cwiseSqrt();
  const Eigen::Matrix<double, 15, 15> rel =
      ((f50.P() - f1.P()).array() / (sd * sd.transpose()).array()).matrix();
  EXPECT_LT(rel.cwiseAbs().maxCoeff(), 1e-7);
}

TEST(InsGnssFilter, GateRejectsOutlierAndCounts) {
  const Stationary s = stationary(0.01);
  FilterSetup fs = bias_setup(Architecture::closed_loop);
  fs.config.gate_threshold = 16.27;  // chi-square 3 dof, 0.999 quantile (caller's choice)
  InsGnssFilter<15> f(fs.config, s.truth, fs.P0);
  for (int k = 0; k < 100; ++k) f.propagate(s.inc, s.dt);
  const Vector3d r_ant = antenna_position(s.truth, fs.config.lever_arm_b);
  const Eigen::Matrix<double, 15, 15> P_before = [&] {
    f.flush_covariance();
    return f.P();
  }();
  const UpdateResult bad = f.update_position(r_ant + Vector3d(100.0, 0.0, 0.0), Matrix3d::Identity());
  EXPECT_FALSE(bad.accepted);
  EXPECT_EQ(bad.dim, 3);
  EXPECT_GT(bad.nis, 16.27);
  EXPECT_EQ(f.rejected_updates(), 1);
  EXPECT_EQ(f.P(), P_before);
  const UpdateResult good = f.update_position(r_ant, Matrix3d::Identity());
  EXPECT_TRUE(good.accepted);
  EXPECT_LT(good.nis, 1e-6);
  EXPECT_EQ(f.rejected_updates(), 1);
  // NIS = v^T S^-1 v of the reported innovation and S.
  const Vector3d v = bad.innovation.head<3>();
  const Matrix3d S = bad.S.topLeftCorner<3, 3>();
  EXPECT_NEAR(bad.nis, v.dot(S.inverse() * v), 1e-9 * bad.nis);
}

TEST(InsGnssFilter, PositionVelocityUpdateClosedLoopStationary) {
  const Stationary s = stationary(0.01);
  FilterSetup fs = bias_setup(Architecture::closed_loop);
  InsGnssFilter<15> f(fs.config, s.truth, fs.P0);
  const Vector3d b_true(3e-3, -2e-3, 4e-3);
  ImuIncrement meas = s.inc;
  meas.dv_ib_b += b_true * s.dt;
  const Vector3d r_ant = antenna_position(s.truth, fs.config.lever_arm_b);
  const Vector3d v_ant = antenna_velocity(s.truth, s.inc.dtheta_ib_b / s.dt, fs.config.lever_arm_b);
  Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Identity();
  R.topLeftCorner<3, 3>() *= 1e-4;
  R.bottomRightCorner<3, 3>() *= 1e-6;
  for (int k = 1; k <= 12000; ++k) {
    f.propagate(meas, s.dt);
    if (k % 100 == 0) {
      const UpdateResult u = f.update_position_velocity(r_ant, v_ant, R);
      ASSERT_TRUE(u.accepted);
      ASSERT_EQ(u.dim, 6);
    }
  }
  EXPECT_TRUE(f.healthy());
  const Vector3d e = f.sensor_estimate().b_a - b_true;
  const Vector3d sd = f.P().block<3, 3>(ix::ba, ix::ba).diagonal().cwiseSqrt();
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(e(i)), 3.0 * sd(i)) << i;
  EXPECT_LT(std::abs(e.z()), 0.01 * b_true.z());
  // Closed loop: x is reset, the INS is the solution, the estimate was fed back.
  EXPECT_EQ(f.x().norm(), 0.0);
  EXPECT_EQ(f.applied_sensor_estimate().b_a, f.sensor_estimate().b_a);
}

TEST(InsGnssFilter, ConstructorValidates) {
  const Stationary s = stationary(0.01);
  FilterSetup fs = bias_setup(Architecture::closed_loop);
  fs.config.states = StateSet::scale_factors;
  EXPECT_THROW((InsGnssFilter<15>(fs.config, s.truth, fs.P0)), std::invalid_argument);
  fs.config.states = StateSet::biases;
  fs.config.covariance_interval = 0;
  EXPECT_THROW((InsGnssFilter<15>(fs.config, s.truth, fs.P0)), std::invalid_argument);
  fs.config.covariance_interval = 1;
  Eigen::Matrix<double, 15, 15> P = fs.P0;
  P(0, 0) = -1.0;
  EXPECT_THROW((InsGnssFilter<15>(fs.config, s.truth, P)), std::invalid_argument);
  fs.config.imu.gyro_bias_tau = -5.0;
  EXPECT_THROW((InsGnssFilter<15>(fs.config, s.truth, fs.P0)), std::invalid_argument);
  fs.config.imu.gyro_bias_tau = 100.0;
  // The layout decides N: Gauss-Markov states make 21, a consider list more.
  fs.config.bias_model = BiasModel::gauss_markov;
  EXPECT_THROW((InsGnssFilter<15>(fs.config, s.truth, fs.P0)), std::invalid_argument);
  fs.config.bias_model = BiasModel::random_walk;
  fs.config.consider = kScaleFactorTerms;
  EXPECT_THROW((InsGnssFilter<15>(fs.config, s.truth, fs.P0)), std::invalid_argument);
  // A considered term cannot also be estimated.
  fs.config.states = StateSet::scale_factors;
  const Eigen::Matrix<double, 21, 21> P21 = 1e-4 * Eigen::Matrix<double, 21, 21>::Identity();
  EXPECT_THROW((InsGnssFilter<21>(fs.config, s.truth, P21)), std::invalid_argument);
  fs.config.consider = kNoTerms;
  EXPECT_NO_THROW((InsGnssFilter<21>(fs.config, s.truth, P21)));
}

// Gauss-Markov bias states: the applied Gauss-Markov part decays with the
// model, exp(-T / tau); the turn-on part beside it does not.
TEST(InsGnssFilter, GaussMarkovAppliedEstimateDecays) {
  const Stationary s = stationary(0.01);
  FilterSetup fs = bias_setup(Architecture::closed_loop);
  fs.config.bias_model = BiasModel::gauss_markov;
  fs.config.imu.accel_bias_tau = 50.0;
  fs.config.imu.accel_bias_gm_sigma.setConstant(1e-2);
  ImuErrorEstimate e0;
  e0.b_a = Vector3d(1e-2, -2e-2, 3e-2);
  e0.b_a_gm = Vector3d(-3e-3, 2e-3, 1e-3);
  Eigen::Matrix<double, 21, 21> P0 = Eigen::Matrix<double, 21, 21>::Identity() * 1e-6;
  P0.topLeftCorner<15, 15>() = fs.P0;
  InsGnssFilter<21> f(fs.config, s.truth, P0, e0);
  for (int k = 0; k < 1000; ++k) f.propagate(s.inc, s.dt);  // 10 s
  EXPECT_LT((f.applied_sensor_estimate().b_a_gm - e0.b_a_gm * std::exp(-10.0 / 50.0)).norm(), 1e-15);
  EXPECT_EQ(f.applied_sensor_estimate().b_a, e0.b_a);
  EXPECT_EQ(f.applied_sensor_estimate().b_g, e0.b_g);
}

// ---------------------------------------------------------------------------
// The step loop and the updates allocate nothing.

template <int N>
long allocations_in_loop(Discretization d, Architecture a, int interval) {
#if defined(NAVMC_COUNT_ALLOCATIONS)
  const Stationary s = stationary(0.01);
  FilterConfig cfg;
  cfg.architecture = a;
  cfg.states = standard_layout(N).sa < 0 ? StateSet::biases
                                         : (standard_layout(N).ma < 0 ? StateSet::scale_factors : StateSet::cross_couplings);
  cfg.discretization = d;
  cfg.covariance_interval = interval;
  cfg.lever_arm_b = Vector3d(0.5, 0.2, -1.0);
  cfg.imu.accel_noise.setConstant(1e-4);
  cfg.imu.gyro_noise.setConstant(1e-6);
  cfg.gate_threshold = 1e6;
  const Eigen::Matrix<double, N, N> P0 = 1e-4 * Eigen::Matrix<double, N, N>::Identity();
  InsGnssFilter<N> f(cfg, s.truth, P0);
  const Vector3d r_ant = antenna_position(s.truth, cfg.lever_arm_b);
  const Vector3d v_ant = antenna_velocity(s.truth, s.inc.dtheta_ib_b / s.dt, cfg.lever_arm_b);
  const Eigen::Matrix<double, 6, 6> R6 = Eigen::Matrix<double, 6, 6>::Identity();
  double sink = 0.0;
  g_allocations.store(0);
  g_counting.store(true);
  for (int k = 1; k <= 500; ++k) {
    f.propagate(s.inc, s.dt);
    if (k % 100 == 0) sink += f.update_position(r_ant, Matrix3d::Identity()).nis;
    if (k % 100 == 50) sink += f.update_position_velocity(r_ant, v_ant, R6).nis;
  }
  f.flush_covariance();
  sink += f.solution().r_eb_e.x() + f.sensor_estimate().b_a.x() + (f.healthy() ? 1.0 : 0.0);
  g_counting.store(false);
  EXPECT_TRUE(std::isfinite(sink));
  return g_allocations.load();
#else
  (void)d;
  (void)a;
  (void)interval;
  return -1;
#endif
}

TEST(InsGnssFilter, NoHeapAllocationInPropagateAndUpdate) {
#if !defined(NAVMC_COUNT_ALLOCATIONS)
  GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
#else
  ASSERT_EQ(allocations_of_one_malloc(), 1);  // the counter counts
  EXPECT_EQ((allocations_in_loop<15>(Discretization::first_order, Architecture::closed_loop, 10)), 0);
  EXPECT_EQ((allocations_in_loop<15>(Discretization::first_order, Architecture::open_loop, 1)), 0);
  EXPECT_EQ((allocations_in_loop<21>(Discretization::trapezoidal, Architecture::closed_loop, 5)), 0);
  EXPECT_EQ((allocations_in_loop<33>(Discretization::van_loan, Architecture::closed_loop, 20)), 0);
#endif
}

// The row observer (for covariance analysis): every scalar row of an aid
// update, in order, with the gain the filter applied. Each gain must equal
// K_i = P_{i-1} h_i^T / (h_i P_{i-1} h_i^T + r_i), the sequential Joseph form
// written out densely here from the filter's prior P, and the rows' Joseph
// updates P_i = (I - K_i h_i) P_{i-1} (I - K_i h_i)^T + r_i K_i K_i^T must
// reproduce the filter's posterior. Observer off: no calls.
struct RowLog {
  std::vector<Eigen::VectorXd> K;
  std::vector<Eigen::RowVectorXd> h;
  std::vector<double> r;
  int rejected = 0;
};

template <int N>
void log_row(void* context, const Eigen::Matrix<double, N, 1>& K, const Eigen::Matrix<double, 1, N>& h, double r,
             bool accepted) {
  RowLog& log = *static_cast<RowLog*>(context);
  log.K.emplace_back(K);
  log.h.emplace_back(h);
  log.r.push_back(r);
  if (!accepted) ++log.rejected;
}

TEST(InsGnssFilter, RowObserverSeesEachAidRowWithTheGainItApplied) {
  constexpr int N = 21;  // biases + 3 vehicle states: 18 in capacity 21
  const Stationary s = stationary(0.01);
  FilterSetup fs = bias_setup(Architecture::closed_loop);
  fs.config.vehicle_states = true;
  fs.config.odometer_lever_arm_b = Vector3d(-1.2, 0.6, 0.4);
  Eigen::Matrix<double, N, N> P0 = Eigen::Matrix<double, N, N>::Identity();
  P0.topLeftCorner<15, 15>() = fs.P0;
  P0.block<3, 3>(15, 15) = Vector3d(1e-5, 1e-4, 1e-4).asDiagonal();  // scale factor, mounting pitch, yaw
  InsGnssFilter<N> f(fs.config, s.truth, P0);
  for (int k = 0; k < 50; ++k) f.propagate(s.inc, s.dt);
  const auto count_rows = [&](RowLog& log, auto&& update) {
    f.flush_covariance();
    const Eigen::MatrixXd prior = f.P();
    update();
    Eigen::MatrixXd P = prior;
    for (std::size_t i = 0; i < log.K.size(); ++i) {
      const Eigen::VectorXd a = P * log.h[i].transpose();
      const double S = log.h[i].dot(a) + log.r[i];
      const Eigen::VectorXd K = a / S;
      EXPECT_LT((log.K[i] - K).norm(), 1e-12 * K.norm()) << "row " << i;
      const Eigen::MatrixXd IKh = Eigen::MatrixXd::Identity(N, N) - K * log.h[i];
      P = IKh * P * IKh.transpose() + log.r[i] * K * K.transpose();
    }
    const Eigen::MatrixXd posterior = f.P();
    EXPECT_LT((P - posterior).cwiseAbs().maxCoeff(), 1e-12 * prior.cwiseAbs().maxCoeff());
    EXPECT_EQ(log.rejected, 0);
    return static_cast<int>(log.K.size());
  };
  RowLog odo, nhc, zupt;
  f.set_row_observer({&log_row<N>, &odo});
  EXPECT_EQ(count_rows(odo, [&] { f.update_odometer(0.01, 1e-4); }), 1);
  f.set_row_observer({&log_row<N>, &nhc});
  EXPECT_EQ(count_rows(nhc, [&] { f.update_nonholonomic(Eigen::Vector2d(1e-3, -2e-3), Eigen::Vector2d(2.5e-3, 9e-4).asDiagonal()); }), 2);
  f.set_row_observer({&log_row<N>, &zupt});
  EXPECT_EQ(count_rows(zupt, [&] { f.update_zero_velocity(Vector3d(1e-3, -2e-3, 5e-4), 1e-4); }), 3);
  EXPECT_DOUBLE_EQ(nhc.r[0], 2.5e-3);
  EXPECT_DOUBLE_EQ(nhc.r[1], 9e-4);
  f.set_row_observer({});  // off again
  f.update_zero_velocity(Vector3d(1e-3, -2e-3, 5e-4), 1e-4);
  EXPECT_EQ(zupt.K.size(), 3u);
}

// Not an assertion, so not run in CI (DISABLED_; navmc bench is the measurement):
// the cost per IMU epoch for the record. Run it with --gtest_also_run_disabled_tests.
TEST(InsGnssFilter, DISABLED_TimingPerEpochReport) {
  const Stationary s = stationary(0.01);
  for (const int k : {1, 10}) {
    FilterSetup fs = bias_setup(Architecture::closed_loop);
    fs.config.covariance_interval = k;
    InsGnssFilter<15> f(fs.config, s.truth, fs.P0);
    const int steps = 200000;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) f.propagate(s.inc, s.dt);
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / steps;
    std::printf("15 states, first_order, covariance every %d steps: %.0f ns per IMU epoch\n", k, ns);
    RecordProperty("ns_per_epoch_k" + std::to_string(k), std::to_string(ns));
    EXPECT_TRUE(f.healthy());
  }
}

}  // namespace
}  // namespace navmc::nav
