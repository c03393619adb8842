// Error-state dynamics F against the mechanization, gravity-gradient models,
// noise densities and the discretizations (seed (16), (27)-(29)).
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "nav/ins/error_model.hpp"
#include "nav/ins/error_state.hpp"
#include "nav/ins/mechanization.hpp"
#include "support/eigenvalues.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/state_blocks.hpp"

namespace navmc::nav {
namespace {

using units::deg;

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

// The residual sensor states of an estimate, in layout L (error_state.hpp).
template <int N>
Vec<N - 9> sensor_states(const ImuErrorEstimate& e, const StateLayout& L) {
  Vec<N - 9> s = Vec<N - 9>::Zero();
  s.template segment<3>(ix::ba - 9) = e.b_a;
  s.template segment<3>(ix::bg - 9) = e.b_g;
  if (L.gma >= 0) {
    s.template segment<3>(L.gma - 9) = e.b_a_gm;
    s.template segment<3>(L.gmg - 9) = e.b_g_gm;
  }
  if (L.sa >= 0) {
    s.template segment<3>(L.sa - 9) = e.M_a.diagonal();
    s.template segment<3>(L.sg - 9) = e.M_g.diagonal();
  }
  if (L.ma >= 0) {
    for (int k = 0; k < 6; ++k) {
      s(L.ma - 9 + k) = e.M_a(offdiag_row[k], offdiag_col[k]);
      s(L.mg - 9 + k) = e.M_g(offdiag_row[k], offdiag_col[k]);
    }
  }
  if (L.gg >= 0)
    for (int k = 0; k < 9; ++k) s(L.gg - 9 + k) = e.G_g(k / 3, k % 3);
  return s;
}

struct Case {
  std::string name;
  NavState est;            // the INS (estimate) F is evaluated at
  Vector3d f_meas, w_meas; // measured (raw) specific force [m/s^2] and rate [rad/s], constant
  ImuErrorEstimate applied;
};

NavState state_at(double lat, double lon, double h, const Vector3d& rpy, const Vector3d& v_eb_n) {
  NavState s;
  s.r_eb_e = geodetic_to_ecef({lat, lon, h});
  const Matrix3d C_n_e = C_e_n(lat, lon).transpose();
  s.C_b_e = C_n_e * euler_to_dcm(rpy);
  s.v_eb_e = C_n_e * v_eb_n;
  return s;
}

std::vector<Case> cases() {
  std::vector<Case> cs;
  {  // identity attitude at the equator, stationary sensor readings, nothing applied
    Case c;
    c.name = "identity";
    c.est.r_eb_e = Vector3d(wgs84::R0, 0.0, 0.0);
    c.est.C_b_e = Matrix3d::Identity();
    c.f_meas = -gravity_ecef(c.est.r_eb_e);
    c.w_meas = omega_ie_e();
    cs.push_back(c);
  }
  {  // near identity (1e-8 rad), 45 deg, at rest
    Case c;
    c.name = "near_identity";
    c.est.r_eb_e = geodetic_to_ecef({45.0 * deg, 10.0 * deg, 100.0});
    c.est.C_b_e = exp_so3(Vector3d(1e-8, -2e-8, 3e-8));
    c.f_meas = -c.est.C_b_e.transpose() * gravity_ecef(c.est.r_eb_e) + Vector3d(0.01, -0.02, 0.03);
    c.w_meas = c.est.C_b_e.transpose() * omega_ie_e() + Vector3d(1e-3, 0.0, -2e-3);
    cs.push_back(c);
  }
  {  // land vehicle, 30 m/s, with a tactical-grade estimate applied
    Case c;
    c.name = "30mps_tactical_estimate";
    c.est = state_at(-30.0 * deg, 120.0 * deg, 3000.0, Vector3d(10.0, -5.0, 200.0) * deg, Vector3d(25.0, -16.0, 0.5));
    c.f_meas = Vector3d(0.5, -0.3, -9.8);
    c.w_meas = Vector3d(0.05, -0.02, 0.1);
    c.applied.b_a = Vector3d(9e-3, -1.3e-2, 8e-3);
    c.applied.b_g = Vector3d(-4e-5, 6e-5, -4e-5);
    c.applied.M_a << 5e-4, -3e-4, 2e-4, -1.5e-4, -6e-4, 2.5e-4, -2.5e-4, 1e-4, 4.5e-4;
    c.applied.M_g << 4e-4, -3e-4, 2.5e-4, 0.0, -3e-4, -1.5e-4, 0.0, 0.0, -3.5e-4;
    c.applied.b_a_gm = Vector3d(2e-4, -1e-4, 3e-4);
    c.applied.b_g_gm = Vector3d(1e-6, -2e-6, 1.5e-6);
    c.applied.G_g << 1e-6, -2e-6, 5e-7, 3e-7, 1.5e-6, -1e-6, -4e-7, 8e-7, 2e-6;  // [rad/s per m/s^2]
    cs.push_back(c);
  }
  {  // aircraft, 250 m/s, manoeuvring, consumer-grade (percent-level) estimate applied
    Case c;
    c.name = "250mps_consumer_estimate";
    c.est = state_at(60.0 * deg, -70.0 * deg, 10000.0, Vector3d(30.0, 10.0, -60.0) * deg,
                     Vector3d(125.0, -216.5, 3.0));
    c.f_meas = Vector3d(2.0, 3.0, -12.0);
    c.w_meas = Vector3d(0.3, -0.2, 0.25);
    c.applied.b_a = Vector3d(0.09, -0.13, 0.08);
    c.applied.b_g = Vector3d(-9e-4, 1.3e-3, -8e-4);
    c.applied.M_a << 5e-2, -1.5e-2, 1e-2, -7.5e-3, -6e-2, 1.25e-2, -1.25e-2, 5e-3, 2e-2;
    c.applied.M_g << 4e-2, -1.4e-2, 1.25e-2, 0.0, -3e-2, -7.5e-3, 0.0, 0.0, -1.75e-2;
    cs.push_back(c);
  }
  return cs;
}

// Error state after one mechanization step of tau (negative: backward) when
// the truth differs from the estimate by dx at the start. The truth is
// obtained through the filter's own inject functions: the navigation state by
// remove_nav_error, the sensor errors by add_sensor_states (residual = truth -
// applied). Estimate and truth see the same raw measurement, each corrected
// with its own sensor errors. Sensor errors (truth and applied estimate) follow
// the model's deterministic dynamics.
template <int N>
Vec<N> error_after(const Case& c, const Vec<N>& dx, double tau, const ImuNoiseModel& imu, const StateLayout& L) {
  const NavState truth0 = remove_nav_error(c.est, dx.template head<9>());
  const ImuErrorEstimate truth_sensor = add_sensor_states<N>(c.applied, dx, L);
  ImuIncrement meas;
  meas.dtheta_ib_b = c.w_meas * tau;
  meas.dv_ib_b = c.f_meas * tau;
  const NavState est1 = mechanize(c.est, correct_increment(meas, c.applied, tau), tau);
  const NavState truth1 = mechanize(truth0, correct_increment(meas, truth_sensor, tau), tau);
  Vec<N> e;
  e.template head<9>() = nav_error(est1, truth1);
  e.template tail<N - 9>() = sensor_states<N>(propagate_applied_estimate(truth_sensor, imu, tau), L) -
                             sensor_states<N>(propagate_applied_estimate(c.applied, imu, tau), L);
  return e;
}

// Perturbation sizes. Central differences in the perturbation cancel the
// second-order terms; the third-order ones are relative (h / L)^2 with L the
// nonlinearity scale (1 rad for attitude, |r| = 6.4e6 m for gravity), so h
// can be large. Rounding: position carries eps |r| = 1.4e-9 m, so a 1 km
// position perturbation keeps the gravity-gradient response (3e-6 s^-2 * 1e3 m
// * 0.1 s = 3e-4 m/s) 1e10 above the velocity rounding (eps * 250 m/s).
template <int N>
Vec<N> perturbation_steps(const StateLayout& L) {
  Vec<N> h;
  h.template segment<3>(ix::att).setConstant(1e-4);  // [rad]
  h.template segment<3>(ix::vel).setConstant(0.1);   // [m/s]
  h.template segment<3>(ix::pos).setConstant(1e3);   // [m]
  h.template segment<3>(ix::ba).setConstant(1e-3);   // [m/s^2]
  h.template segment<3>(ix::bg).setConstant(1e-5);   // [rad/s]
  for (int i = 15; i < N; ++i) h(i) = 1e-4;          // scale factors, cross-couplings [-]
  if (L.gma >= 0) {
    h.template segment<3>(L.gma).setConstant(1e-3);  // [m/s^2]
    h.template segment<3>(L.gmg).setConstant(1e-5);  // [rad/s]
  }
  if (L.gg >= 0) h.template segment<9>(L.gg).setConstant(1e-5);  // [rad/s per m/s^2]
  return h;
}

// F by differences in time of the numerical transition matrix:
// D(tau) = (Phi(tau) - Phi(-tau)) / (2 tau) = F + O(tau^2) (odd terms only),
// then one Richardson step (4 D(tau/2) - D(tau)) / 3 = F + O(tau^4). With
// tau = 0.1 s and body rates up to 0.4 rad/s, (w tau)^4 ~ 2e-6.
template <int N>
SquareMatrix<N> numerical_F(const Case& c, const ImuNoiseModel& imu, const StateLayout& L) {
  const Vec<N> h = perturbation_steps<N>(L);
  auto D = [&](double tau) {
    const auto fp = [&](const Vec<N>& dx) { return error_after<N>(c, dx, tau, imu, L); };
    const auto fm = [&](const Vec<N>& dx) { return error_after<N>(c, dx, -tau, imu, L); };
    const SquareMatrix<N> Jp = test::numerical_jacobian<N, N>(fp, Vec<N>::Zero().eval(), h);
    const SquareMatrix<N> Jm = test::numerical_jacobian<N, N>(fm, Vec<N>::Zero().eval(), h);
    return SquareMatrix<N>((Jp - Jm) / (2.0 * tau));
  };
  const double tau = 0.1;  // [s]
  return (4.0 * D(0.5 * tau) - D(tau)) / 3.0;
}


// Per-block comparison. Non-zero analytic block: relative Frobenius error
// < 1e-4. Zero analytic block: the numerical block scaled to perturbation
// units, |J_ij| h_j / h_i, must stay below 1e-8 s^-1, i.e. 1e-4 of the
// smallest non-zero scaled coupling (Earth rate, 7e-5 s^-1).
template <int N>
void expect_F_matches(const SquareMatrix<N>& F, const SquareMatrix<N>& Fn, const Vec<N>& h, const std::string& what,
                      double* worst_rel, const StateLayout& L) {
  const std::vector<int> b = test::block_starts(L);
  for (size_t bi = 0; bi + 1 < b.size(); ++bi)
    for (size_t bj = 0; bj + 1 < b.size(); ++bj) {
      const int r0 = b[bi], nr = b[bi + 1] - b[bi], c0 = b[bj], nc = b[bj + 1] - b[bj];
      const Eigen::MatrixXd Fa = F.block(r0, c0, nr, nc);
      const Eigen::MatrixXd Fb = Fn.block(r0, c0, nr, nc);
      if (Fa.norm() > 0.0) {
        const double rel = (Fb - Fa).norm() / Fa.norm();
        *worst_rel = std::max(*worst_rel, rel);
        EXPECT_LT(rel, 1e-4) << what << " block (" << r0 << "," << c0 << ")\nanalytic\n"
                             << Fa << "\nnumerical\n"
                             << Fb;
      } else {
        const Eigen::MatrixXd scaled = h.segment(r0, nr).cwiseInverse().asDiagonal() * Fb *
                                       h.segment(c0, nc).asDiagonal();
        EXPECT_LT(scaled.cwiseAbs().maxCoeff(), 1e-8) << what << " zero block (" << r0 << "," << c0 << ")\n"
                                                      << Fb;
      }
    }
}

ImuNoiseModel bias_taus() {
  ImuNoiseModel imu;
  imu.accel_bias_tau = 300.0;
  imu.gyro_bias_tau = 600.0;
  return imu;
}

// F of layout L against the numerical Jacobian of the mechanization, in every
// case; a layout smaller than the capacity N compares its own blocks.
template <int N>
void check_F_all_cases(const StateLayout& L, const std::string& name) {
  ASSERT_LE(L.size, N);
  ASSERT_EQ(L.considered(), 0);  // the numerical truth feeds back every state (add_sensor_states)
  double worst = 0.0;
  const ImuNoiseModel imu = bias_taus();
  for (const Case& c : cases()) {
    ImuIncrement meas;
    meas.dtheta_ib_b = c.w_meas;
    meas.dv_ib_b = c.f_meas;
    const ImuIncrement corrected = correct_increment(meas, c.applied, 1.0);  // rates over 1 s
    const LinearizationPoint p = linearization_point(c.est, corrected, 1.0, sensor_correction_matrix(c.applied.M_a),
                                                     sensor_correction_matrix(c.applied.M_g), c.applied.G_g);
    const SquareMatrix<N> F = error_dynamics<N>(p, imu, GravityGradient::full, L);
    const SquareMatrix<N> Fn = numerical_F<N>(c, imu, L);
    expect_F_matches<N>(F, Fn, perturbation_steps<N>(L), name + " " + c.name, &worst, L);
  }
  ::testing::Test::RecordProperty("worst_relative_block_error_" + name, std::to_string(worst));
  std::printf("%s: worst relative block error of F vs numerical %.3g\n", name.c_str(), worst);
}

TEST(ErrorDynamics, MatchesNumericalJacobianOfMechanization15) { check_F_all_cases<15>(standard_layout(15), "N=15"); }
TEST(ErrorDynamics, MatchesNumericalJacobianOfMechanization21) { check_F_all_cases<21>(standard_layout(21), "N=21"); }
TEST(ErrorDynamics, MatchesNumericalJacobianOfMechanization33) { check_F_all_cases<33>(standard_layout(33), "N=33"); }
TEST(ErrorDynamics, MatchesNumericalJacobianOfMechanizationGSensitivity42) {
  check_F_all_cases<48>(state_layout(StateSet::g_sensitivity), "42 states in capacity 48: g_sensitivity");
}
TEST(ErrorDynamics, MatchesNumericalJacobianOfMechanizationGaussMarkov21) {
  check_F_all_cases<21>(state_layout(StateSet::biases, true), "N=21 biases+gauss_markov");
}
TEST(ErrorDynamics, MatchesNumericalJacobianOfMechanizationGaussMarkov48) {
  check_F_all_cases<48>(state_layout(StateSet::g_sensitivity, true), "N=48 g_sensitivity+gauss_markov");
}

// Consider states enter F as the same terms estimated would: a 15-state
// filter considering every term has the F of the 42-state filter (the
// considered blocks sit in the estimated order), and its layout says which
// states are estimated.
TEST(ErrorDynamics, ConsiderLayoutHasTheFOfTheEstimatedTerms) {
  const StateLayout Lc = state_layout(StateSet::biases, false, kScaleFactorTerms | kCrossCouplingTerms | kGSensitivityTerms);
  const StateLayout Le = state_layout(StateSet::g_sensitivity);
  EXPECT_EQ(Lc.size, 42);
  EXPECT_EQ(Lc.estimated, 15);
  EXPECT_EQ(Lc.considered(), 27);
  EXPECT_EQ(Le.estimated, 42);
  EXPECT_EQ(Lc.sa, Le.sa);
  EXPECT_EQ(Lc.gg, Le.gg);
  const Case c = cases()[2];
  ImuIncrement meas;
  meas.dtheta_ib_b = c.w_meas;
  meas.dv_ib_b = c.f_meas;
  const LinearizationPoint p =
      linearization_point(c.est, correct_increment(meas, c.applied, 1.0), 1.0, sensor_correction_matrix(c.applied.M_a),
                          sensor_correction_matrix(c.applied.M_g));
  EXPECT_EQ(error_dynamics<48>(p, bias_taus(), GravityGradient::full, Lc),
            error_dynamics<48>(p, bias_taus(), GravityGradient::full, Le));
  // With estimated scale factors, considered cross-couplings follow them.
  const StateLayout L2 = state_layout(StateSet::scale_factors, true, kCrossCouplingTerms);
  EXPECT_EQ(L2.size, 39);
  EXPECT_EQ(L2.estimated, 27);
  EXPECT_EQ(L2.gma, 21);
  EXPECT_EQ(L2.ma, 27);
  // A term the state set estimates is not also considered.
  EXPECT_EQ(state_layout(StateSet::cross_couplings, false, kScaleFactorTerms), state_layout(StateSet::cross_couplings));
}

// Every layout a filter can have fits a capacity (kStateCapacities): the
// smallest capacity that holds it is instantiated, and the layout fits it.
void expect_fits_a_capacity(const StateLayout& L) {
  const int c = state_capacity(L.size);
  ASSERT_GT(c, 0) << L.size;
  EXPECT_GE(c, L.size);
  EXPECT_NE(std::find(std::begin(kStateCapacities), std::end(kStateCapacities), c), std::end(kStateCapacities));
  EXPECT_NO_THROW(require_fits(L, c, "test"));
  // ... and no smaller capacity takes it.
  for (const int smaller : kStateCapacities) {
    if (smaller < c) {
      EXPECT_THROW(require_fits(L, smaller, "test"), std::invalid_argument) << L.size;
    }
  }
}

TEST(StateLayout, EveryLayoutFitsACapacity) {
  for (const StateSet st : {StateSet::biases, StateSet::scale_factors, StateSet::cross_couplings, StateSet::g_sensitivity})
    for (const bool gm : {false, true})
      for (unsigned consider = 0; consider < 8; ++consider) expect_fits_a_capacity(state_layout(st, gm, consider));
  // Land vehicle: + 3 states after the estimated blocks, with any consider list (loose coupling).
  for (const StateSet st : {StateSet::biases, StateSet::scale_factors, StateSet::cross_couplings, StateSet::g_sensitivity})
    for (const bool gm : {false, true})
      for (unsigned consider = 0; consider < 8; ++consider) {
        const StateLayout L = state_layout(st, gm, consider, false, true);
        const StateLayout L0 = state_layout(st, gm, consider);
        EXPECT_EQ(L.size, L0.size + 3);
        EXPECT_EQ(L.estimated, L0.estimated + 3);
        EXPECT_EQ(L.veh, L0.estimated);
        expect_fits_a_capacity(L);
      }
  // Tight coupling: + 2 clock states after the estimated blocks, no consider list.
  for (const StateSet st : {StateSet::biases, StateSet::scale_factors, StateSet::cross_couplings, StateSet::g_sensitivity})
    for (const bool gm : {false, true}) {
      const StateLayout L = state_layout(st, gm, kNoTerms, true);
      EXPECT_EQ(L.size, state_layout(st, gm).size + 2);
      EXPECT_EQ(L.clk, L.size - 2);
      EXPECT_EQ(L.estimated, L.size);
      expect_fits_a_capacity(L);
    }
  // The capacities are increasing, and the first is the plain 15-state filter.
  EXPECT_EQ(kStateCapacities[0], 15);
  for (std::size_t i = 1; i < std::size(kStateCapacities); ++i) EXPECT_LT(kStateCapacities[i - 1], kStateCapacities[i]);
  EXPECT_EQ(state_capacity(kMaxStateCapacity + 1), 0);
  EXPECT_EQ(state_capacity(14), 0);
}

// The clock block (tight coupling) over T: P <- Phi P Phi^T + Q with
// Phi = [1 T; 0 1] and the exact two-state clock noise, computed here by a
// dense product, against the filter's propagation with a stationary,
// error-free IMU (the clock block is decoupled from the INS errors).
TEST(StateLayout, ClockStatesPropagateAsATwoStateClock) {
  FilterConfig cfg;
  cfg.integration = Integration::tightly_coupled;
  cfg.clock_phase_psd = 0.01;
  cfg.clock_frequency_psd = 0.04;
  cfg.clock_offset = 100.0;
  cfg.clock_drift = 2.0;
  const StateLayout L = state_layout(cfg);
  ASSERT_EQ(L.size, 17);
  const Vector3d r = geodetic_to_ecef({0.7, 0.1, 0.0});
  NavState s;
  s.r_eb_e = r;
  s.C_b_e = C_e_n(0.7, 0.1).transpose();
  // A 17-state layout in the filter of capacity 21 (states 17..20: padding).
  Eigen::Matrix<double, 21, 21> P0 = Eigen::Matrix<double, 21, 21>::Identity() * 1e-4;
  P0(15, 15) = 25.0;
  P0(16, 16) = 0.5;
  P0(15, 16) = P0(16, 15) = 0.3;
  P0(15, 6) = P0(6, 15) = 1e-5;  // a clock-position correlation carried along
  InsGnssFilter<21> f(cfg, s, P0);
  const double T = 2.0;
  f.flush_covariance();
  ImuIncrement inc;  // any increment: the clock block does not see it
  inc.dv_ib_b = Vector3d(0.0, 0.0, -9.8 * 0.01);
  inc.dtheta_ib_b = Vector3d::Zero();
  for (int k = 0; k < 200; ++k) f.propagate(inc, T / 200.0);
  f.flush_covariance();
  Eigen::Matrix2d Phi;
  Phi << 1.0, T, 0.0, 1.0;
  Eigen::Matrix2d Q;
  Q << 0.01 * T + 0.04 * T * T * T / 3.0, 0.04 * T * T / 2.0, 0.04 * T * T / 2.0, 0.04 * T;
  const Eigen::Matrix2d expect = Phi * P0.block<2, 2>(15, 15) * Phi.transpose() + Q;
  EXPECT_NEAR((f.P().block<2, 2>(15, 15) - expect).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(f.clock_offset(), 100.0 + 2.0 * T, 1e-9);
  EXPECT_DOUBLE_EQ(f.clock_drift(), 2.0);
}

TEST(ErrorDynamics, GaussMarkovAndRandomWalkSensorBlocks) {
  LinearizationPoint p;
  p.r_eb_e = geodetic_to_ecef({0.3, 0.2, 0.0});
  const ImuNoiseModel imu = bias_taus();
  const StateLayout L = state_layout(StateSet::cross_couplings, true);
  const SquareMatrix<48> F = error_dynamics<48>(p, imu, GravityGradient::full, L);  // 39 states, capacity 48
  EXPECT_EQ(Matrix3d(F.block<3, 3>(L.gma, L.gma)), Matrix3d((-1.0 / 300.0) * Matrix3d::Identity()));
  EXPECT_EQ(Matrix3d(F.block<3, 3>(L.gmg, L.gmg)), Matrix3d((-1.0 / 600.0) * Matrix3d::Identity()));
  // The bias states beside them are random constants / random walks.
  EXPECT_NEAR(F.bottomRows<48 - 9>().norm(), std::sqrt(3.0 / (300.0 * 300.0) + 3.0 / (600.0 * 600.0)), 1e-18);
  // The Gauss-Markov states enter the navigation errors exactly as the bias does.
  EXPECT_EQ(Matrix3d(F.block<3, 3>(ix::vel, L.gma)), Matrix3d(F.block<3, 3>(ix::vel, ix::ba)));
  EXPECT_EQ(Matrix3d(F.block<3, 3>(ix::att, L.gmg)), Matrix3d(F.block<3, 3>(ix::att, ix::bg)));
  EXPECT_EQ(error_dynamics<33>(p, imu, GravityGradient::full, standard_layout(33)).bottomRows<33 - 9>().norm(), 0.0);
}

// A Gauss-Markov bias state of the filter, discretized as the filter does
// (structured_predict over blocks of T = 0.2 s, 20 steps at 100 Hz):
//  * its covariance converges to the steady sigma^2 whatever the prior, and
//    the lag-m covariance Phi^m P is sigma^2 exp(-m T / tau) (exact
//    discretization: exp(-T / tau) and sigma^2 (1 - exp(-2 T / tau)));
//  * a long single-state run x <- Phi x + sqrt(Q) n has sample variance
//    sigma^2 and autocorrelation exp(-|dt| / tau) within 4 standard errors
//    (Bartlett: se of a sample autocorrelation of an AR(1) over n_eff =
//    duration / (2 tau) independent stretches ~ sqrt((1 + rho^2) / n_eff)).
TEST(GaussMarkovState, StationaryVarianceAndAutocorrelation) {
  constexpr int N = 21;
  const StateLayout L = state_layout(StateSet::biases, true);
  ImuNoiseModel imu;
  imu.gyro_bias_tau = 100.0;
  imu.gyro_bias_gm_sigma.setConstant(3.5 * deg / 3600.0);
  imu.accel_bias_tau = 100.0;
  imu.accel_bias_gm_sigma.setConstant(5e-5);
  LinearizationPoint p;
  p.r_eb_e = geodetic_to_ecef({0.8, 0.1, 0.0});
  const DynamicsAverages avg = averages_at(p);
  const ErrorDynamicsBlocks<N> F = error_dynamics_blocks<N>(avg, imu, GravityGradient::full, L);
  const NoiseDensityBlocks<N> Qc = noise_density_blocks<N>(p.C_b_e, p.A_a, p.A_g, imu, L);
  const double T = 0.2, sigma = imu.gyro_bias_gm_sigma(0), tau = imu.gyro_bias_tau;
  const int g = L.gmg;
  SquareMatrix<N> P = SquareMatrix<N>::Identity() * 1e-12;
  P(g, g) = 25.0 * sigma * sigma;  // a prior far from the steady state
  for (int k = 0; k < 20000; ++k) structured_predict<N>(P, nullptr, F, Qc, T, Discretization::first_order);  // 40 tau
  EXPECT_NEAR(P(g, g) / (sigma * sigma), 1.0, 1e-12);
  const StructuredTransition<N> Phi = structured_transition<N>(F, T, Discretization::first_order);
  const double phi = Phi.ss(g - 9);
  for (const int m : {1, 250, 500, 1000})  // lags 0.2 s .. 200 s
    EXPECT_NEAR(std::pow(phi, m), std::exp(-m * T / tau), 1e-12 * std::exp(-m * T / tau)) << m;
  // The long run, from the steady state.
  const double q = sensor_noise<N - 9>(Qc.sensor, F.fs, T)(g - 9);
  std::mt19937_64 gen(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 2000000;  // 4e5 s = 4000 tau
  std::vector<double> x(static_cast<std::size_t>(n));
  x[0] = sigma * normal(gen);
  for (int k = 1; k < n; ++k) x[k] = phi * x[k - 1] + std::sqrt(q) * normal(gen);
  double var = 0.0;
  for (const double v : x) var += v * v;
  var /= n;
  const double n_eff = n * T / (2.0 * tau);
  EXPECT_NEAR(var / (sigma * sigma), 1.0, 4.0 * std::sqrt(2.0 / n_eff));
  for (const int m : {250, 500, 1000}) {
    double c = 0.0;
    for (int k = m; k < n; ++k) c += x[k] * x[k - m];
    const double rho = c / (n - m) / var, expected = std::exp(-m * T / tau);
    EXPECT_NEAR(rho, expected, 4.0 * std::sqrt((1.0 + expected * expected) / n_eff)) << "lag " << m * T << " s";
  }
  // The bias state beside it is a random constant here: no process noise, no decay.
  EXPECT_EQ(Phi.ss(ix::bg - 9), 1.0);
  EXPECT_EQ(P(ix::bg, ix::bg), 1e-12);
}

// The block averages the filter accumulates give exactly the F of the point
// when the point does not change over the block.
TEST(ErrorDynamics, AccumulatorOfConstantPointGivesPointF) {
  const Case c = cases()[3];
  ImuIncrement meas;
  meas.dtheta_ib_b = c.w_meas;
  meas.dv_ib_b = c.f_meas;
  const ImuIncrement corr = correct_increment(meas, c.applied, 1.0);
  const Matrix3d A_a = sensor_correction_matrix(c.applied.M_a), A_g = sensor_correction_matrix(c.applied.M_g);
  const LinearizationPoint p = linearization_point(c.est, corr, 1.0, A_a, A_g);
  DynamicsAccumulator<33> acc;
  acc.reset();
  for (int i = 0; i < 7; ++i) acc.add(c.est.C_b_e, c.est.C_b_e, p.f_ib_b, p.w_ib_b, 0.01);
  const ImuNoiseModel imu;
  const SquareMatrix<33> Fa = error_dynamics<33>(acc.mean(c.est.r_eb_e, A_a, A_g), imu, GravityGradient::full, standard_layout(33));
  const SquareMatrix<33> Fp = error_dynamics<33>(p, imu, GravityGradient::full, standard_layout(33));
  EXPECT_LT((Fa - Fp).cwiseAbs().maxCoeff(), 1e-13 * Fp.cwiseAbs().maxCoeff());
  EXPECT_NEAR(acc.time(), 0.07, 1e-15);
  EXPECT_EQ(acc.steps(), 7);
}

// docs/CHECK_VALUES.md: at 45 deg, h = 0, the radial gradient 2 g / r_eS = 3.0801e-6 s^-2 and
// the exact gradient in NED is about diag(-1.5401e-6, -1.5349e-6, +3.0856e-6) s^-2.
TEST(GravityGradient, RadialAndFullModelsMatchCheckValues) {
  const double L = 45.0 * deg;
  const Vector3d r = geodetic_to_ecef({L, 0.0, 0.0});
  const Vector3d u = r.normalized();
  const Matrix3d G_radial = gravity_gradient_model(r, GravityGradient::radial);
  EXPECT_NEAR(u.dot(G_radial * u), 3.0801e-6, 0.00005e-6);
  // Rank one along u: nothing in the horizontal.
  const Vector3d east(-u.y(), u.x(), 0.0);
  EXPECT_NEAR((G_radial * east.normalized()).norm(), 0.0, 1e-20);
  const Matrix3d G_full = gravity_gradient_model(r, GravityGradient::full);
  const Matrix3d Cen = C_e_n(L, 0.0);
  const Matrix3d G_ned = Cen * G_full * Cen.transpose();
  EXPECT_NEAR(G_ned(0, 0), -1.5401e-6, 0.00005e-6);
  EXPECT_NEAR(G_ned(1, 1), -1.5349e-6, 0.00005e-6);
  EXPECT_NEAR(G_ned(2, 2), 3.0856e-6, 0.00005e-6);
  // The gradient is a Hessian of a potential (plus centrifugal): symmetric.
  EXPECT_LT((G_full - G_full.transpose()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NoiseDensity, BlocksAndGaussMarkovDrivingPsd) {
  ImuNoiseModel imu;
  imu.accel_noise = Vector3d(1e-3, 2e-3, 3e-3);
  imu.gyro_noise = Vector3d(1e-5, 1e-5, 1e-5);
  imu.accel_bias_tau = 100.0;
  imu.accel_bias_gm_sigma = Vector3d(1e-3, 2e-3, 3e-3);
  imu.gyro_bias_psd = Vector3d(4e-14, 4e-14, 4e-14);
  imu.accel_scale_psd = Vector3d::Constant(1e-12);
  imu.gyro_cross_psd.setConstant(2e-12);
  const Matrix3d C = euler_to_dcm(Vector3d(0.1, 0.2, 0.3));
  imu.accel_bias_psd = Vector3d::Constant(3e-9);
  const StateLayout L = state_layout(StateSet::cross_couplings, true);
  const SquareMatrix<48> Qc = noise_density<48>(C, Matrix3d::Identity(), Matrix3d::Identity(), imu, L);  // 39 states
  // Isotropic gyro noise: C n^2 I C^T = n^2 I (seed (28)).
  EXPECT_LT((Qc.block<3, 3>(ix::att, ix::att) - 1e-10 * Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-24);
  const Matrix3d Qv = C * Vector3d(1e-6, 4e-6, 9e-6).asDiagonal() * C.transpose();
  EXPECT_LT((Qc.block<3, 3>(ix::vel, ix::vel) - Qv).cwiseAbs().maxCoeff(), 1e-20);
  for (int i = 0; i < 3; ++i) {
    const double sigma = imu.accel_bias_gm_sigma(i);
    EXPECT_DOUBLE_EQ(Qc(L.gma + i, L.gma + i), 2.0 * sigma * sigma / 100.0);  // 2 sigma^2 / tau
    EXPECT_DOUBLE_EQ(Qc(L.gmg + i, L.gmg + i), 0.0);
    EXPECT_DOUBLE_EQ(Qc(ix::ba + i, ix::ba + i), 3e-9);  // the bias state's own random walk
    EXPECT_DOUBLE_EQ(Qc(ix::bg + i, ix::bg + i), 4e-14);
    EXPECT_DOUBLE_EQ(Qc(ix::sa + i, ix::sa + i), 1e-12);
    EXPECT_DOUBLE_EQ(Qc(ix::sg + i, ix::sg + i), 0.0);
  }
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(Qc(ix::mg + k, ix::mg + k), 2e-12);
  EXPECT_EQ((Qc - Qc.transpose()).norm(), 0.0);
}

TEST(NoiseModel, ValidateRejectsBadValues) {
  ImuNoiseModel imu;
  EXPECT_NO_THROW(validate(imu));
  imu.gyro_bias_tau = 0.0;
  EXPECT_THROW(validate(imu), std::invalid_argument);
  imu.gyro_bias_tau = 10.0;
  imu.accel_noise(1) = -1.0;
  EXPECT_THROW(validate(imu), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Discretization

TEST(Expm, MatchesClosedForms) {
  // Rotation generator: exp([phi x]) = Rodrigues.
  const Vector3d phi(0.3, -1.2, 2.0);
  EXPECT_LT((expm<3>(skew(phi)) - exp_so3(phi)).cwiseAbs().maxCoeff(), 1e-14);
  // Nilpotent: exp([[0, t], [0, 0]]) = [[1, t], [0, 1]].
  Eigen::Matrix2d A;
  A << 0.0, 7.5, 0.0, 0.0;
  Eigen::Matrix2d E;
  E << 1.0, 7.5, 0.0, 1.0;
  EXPECT_LT((expm<2>(A) - E).cwiseAbs().maxCoeff(), 1e-15);
  // Diagonal with a large norm (exercises scaling and squaring).
  Eigen::Matrix2d D = Eigen::Vector2d(-20.0, 3.0).asDiagonal();
  const Eigen::Matrix2d ED = expm<2>(D);
  EXPECT_NEAR(ED(0, 0) / std::exp(-20.0), 1.0, 1e-13);
  EXPECT_NEAR(ED(1, 1) / std::exp(3.0), 1.0, 1e-13);
}

// docs/CHECK_VALUES.md, first-order Gauss-Markov, sigma = 1, T = 100 s, dt = 10 s:
// Phi = exp(-0.1) = 0.9048374180, exact Q = 1 - exp(-0.2) = 0.1812692469,
// first-order Q = 0.2 (steady variance 1.1033), trapezoid 0.1818730753 (1.0033).
TEST(Discretization, GaussMarkovCheckValues) {
  const double sigma = 1.0, T = 100.0, dt = 10.0;
  const SquareMatrix<1> F = SquareMatrix<1>::Constant(-1.0 / T);
  const SquareMatrix<1> Qc = SquareMatrix<1>::Constant(2.0 * sigma * sigma / T);
  const DiscreteModel<1> vl = discretize<1>(F, Qc, dt, Discretization::van_loan);
  EXPECT_NEAR(vl.Phi(0, 0), 0.9048374180, 1e-10);
  EXPECT_NEAR(vl.Q(0, 0), 0.1812692469, 1e-10);
  EXPECT_NEAR(vl.Q(0, 0), sigma * sigma * (1.0 - std::exp(-2.0 * dt / T)), 1e-15);
  const DiscreteModel<1> fo = discretize<1>(F, Qc, dt, Discretization::first_order);
  EXPECT_NEAR(fo.Phi(0, 0), 0.9, 1e-15);  // I + F dt
  EXPECT_NEAR(fo.Q(0, 0), 0.2, 1e-15);
  // Seed (29) with the exact Phi reproduces the closed form of docs/CHECK_VALUES.md.
  const SquareMatrix<1> Qtr = trapezoidal_noise<1>(vl.Phi, Qc, dt);
  EXPECT_NEAR(Qtr(0, 0), 0.1818730753, 1e-10);
  // Steady variances Q / (1 - Phi^2) with the exact Phi.
  const double phi2 = vl.Phi(0, 0) * vl.Phi(0, 0);
  EXPECT_NEAR(fo.Q(0, 0) / (1.0 - phi2), 1.1033, 5e-5);
  EXPECT_NEAR(Qtr(0, 0) / (1.0 - phi2), 1.0033, 5e-5);
  EXPECT_NEAR(vl.Q(0, 0) / (1.0 - phi2), 1.0, 1e-12);
  // The trapezoidal method (second-order Phi) is within its truncation, (2/3)(dt/T)^3.
  const DiscreteModel<1> tr = discretize<1>(F, Qc, dt, Discretization::trapezoidal);
  EXPECT_NEAR(tr.Phi(0, 0), 1.0 - 0.1 + 0.005, 1e-15);
  EXPECT_NEAR(tr.Q(0, 0), vl.Q(0, 0), 1.2 * (2.0 / 3.0) * 1e-3);
}

// Local truncation orders: first-order Phi and Q err by O(dt^2), trapezoidal by
// O(dt^3); halving dt divides the error by 4 and 8. Theory for x = dt / T:
// Q_exact = 2x - 2x^2 + (4/3)x^3, Q_first = 2x, Q_trap = 2x - 2x^2 + 2x^3 + O(x^4).
TEST(Discretization, GaussMarkovErrorOrders) {
  const double T = 100.0;
  const SquareMatrix<1> F = SquareMatrix<1>::Constant(-1.0 / T);
  const SquareMatrix<1> Qc = SquareMatrix<1>::Constant(2.0 / T);
  auto err = [&](double dt, Discretization m) {
    const DiscreteModel<1> d = discretize<1>(F, Qc, dt, m);
    const DiscreteModel<1> e = discretize<1>(F, Qc, dt, Discretization::van_loan);
    return std::pair<double, double>(std::abs(d.Phi(0, 0) - e.Phi(0, 0)), std::abs(d.Q(0, 0) - e.Q(0, 0)));
  };
  for (const double dt : {10.0, 1.0}) {
    const auto fo1 = err(dt, Discretization::first_order), fo2 = err(0.5 * dt, Discretization::first_order);
    const auto tr1 = err(dt, Discretization::trapezoidal), tr2 = err(0.5 * dt, Discretization::trapezoidal);
    EXPECT_NEAR(fo1.first / fo2.first, 4.0, 0.25) << dt;
    EXPECT_NEAR(fo1.second / fo2.second, 4.0, 0.25) << dt;
    EXPECT_NEAR(tr1.first / tr2.first, 8.0, 0.5) << dt;
    EXPECT_NEAR(tr1.second / tr2.second, 8.0, 0.5) << dt;
    const double x = dt / T;
    EXPECT_NEAR(fo1.second / (2.0 * x * x), 1.0, 2.0 * x) << dt;            // 2x^2 (1 + O(x))
    EXPECT_NEAR(tr1.second / ((2.0 / 3.0) * x * x * x), 1.0, 2.0 * x) << dt;  // (2/3)x^3 (1 + O(x))
  }
  // Small dt: every method matches sigma^2 (1 - exp(-2 dt / T)) to first order in dt / T.
  const double dt = 0.01, x = dt / T, exact = 1.0 - std::exp(-2.0 * x);
  for (const Discretization m : {Discretization::first_order, Discretization::trapezoidal, Discretization::van_loan}) {
    const DiscreteModel<1> d = discretize<1>(F, Qc, dt, m);
    EXPECT_NEAR(d.Q(0, 0) / exact, 1.0, 1.01 * x);
  }
}

// docs/CHECK_VALUES.md, position-velocity with white acceleration PSD q: exact
// Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]]; seed (29) gives dt^3/2 in place of dt^3/3.
TEST(Discretization, PositionVelocityQ) {
  const double q = 0.01;
  for (const double dt : {1.0, 0.1}) {
    SquareMatrix<2> F;
    F << 0.0, 1.0, 0.0, 0.0;
    SquareMatrix<2> Qc = SquareMatrix<2>::Zero();
    Qc(1, 1) = q;
    SquareMatrix<2> Q_exact, Q_trap, Phi;
    Q_exact << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
    Q_trap << dt * dt * dt / 2.0, dt * dt / 2.0, dt * dt / 2.0, dt;
    Q_exact *= q;
    Q_trap *= q;
    Phi << 1.0, dt, 0.0, 1.0;
    const DiscreteModel<2> vl = discretize<2>(F, Qc, dt, Discretization::van_loan);
    EXPECT_LT((vl.Q - Q_exact).cwiseAbs().maxCoeff(), 1e-15 * q);
    EXPECT_LT((vl.Phi - Phi).cwiseAbs().maxCoeff(), 1e-15);
    const DiscreteModel<2> tr = discretize<2>(F, Qc, dt, Discretization::trapezoidal);
    EXPECT_LT((tr.Q - Q_trap).cwiseAbs().maxCoeff(), 1e-16);
    EXPECT_LT((tr.Phi - Phi).cwiseAbs().maxCoeff(), 1e-15);  // F^2 = 0: exact
    const DiscreteModel<2> fo = discretize<2>(F, Qc, dt, Discretization::first_order);
    EXPECT_LT((fo.Q - Qc * dt).cwiseAbs().maxCoeff(), 1e-18);
  }
}

// Full 15-state model at an IMU interval: Van Loan equals exp(F dt) and the
// other methods approach it at their orders; all Q symmetric PSD.
TEST(Discretization, FifteenStateMethodsAgreeAtImuRate) {
  const Case c = cases()[3];
  ImuIncrement meas;
  meas.dtheta_ib_b = c.w_meas;
  meas.dv_ib_b = c.f_meas;
  const LinearizationPoint p = linearization_point(c.est, meas, 1.0, Matrix3d::Identity(), Matrix3d::Identity());
  ImuNoiseModel imu;
  imu.accel_noise.setConstant(1e-3);
  imu.gyro_noise.setConstant(1e-5);
  imu.accel_bias_psd.setConstant(1e-10);
  imu.gyro_bias_psd.setConstant(1e-14);
  const SquareMatrix<15> F = error_dynamics<15>(p, imu, GravityGradient::full, standard_layout(15));
  const SquareMatrix<15> Qc = noise_density<15>(c.est.C_b_e, Matrix3d::Identity(), Matrix3d::Identity(), imu, standard_layout(15));
  const double dt = 0.01;
  const DiscreteModel<15> vl = discretize<15>(F, Qc, dt, Discretization::van_loan);
  EXPECT_LT((vl.Phi - expm<15>(F * dt)).cwiseAbs().maxCoeff(), 1e-15);
  const DiscreteModel<15> fo = discretize<15>(F, Qc, dt, Discretization::first_order);
  const DiscreteModel<15> tr = discretize<15>(F, Qc, dt, Discretization::trapezoidal);
  const double Fdt = (F * dt).norm();
  EXPECT_LT((fo.Phi - vl.Phi).norm(), 0.6 * Fdt * Fdt);
  EXPECT_LT((tr.Phi - vl.Phi).norm(), 0.2 * Fdt * Fdt * Fdt);
  EXPECT_LT((fo.Q - vl.Q).norm(), 2.0 * Fdt * (Qc * dt).norm());
  EXPECT_LT((tr.Q - vl.Q).norm(), 2.0 * Fdt * Fdt * (Qc * dt).norm());
  for (const SquareMatrix<15>* Q : {&vl.Q, &fo.Q, &tr.Q}) {
    EXPECT_LT((*Q - Q->transpose()).cwiseAbs().maxCoeff(), 1e-14 * Q->cwiseAbs().maxCoeff());
    const Eigen::VectorXd eig = test::symmetric_eigenvalues(*Q);
    EXPECT_GT(eig.minCoeff(), -1e-12 * eig.maxCoeff());
  }
}

}  // namespace
}  // namespace navmc::nav
