// The fast paths of the hot loop against the reference forms they replace:
// the structured covariance propagation (error_model.hpp) against dense
// discretize() and P <- Phi P Phi^T + Q written out here, and the mechanization's series /
// structured arithmetic against earth_rotation(), exp_so3(), average_attitude().
// Both are the same equations; the tolerances are rounding (a few 1e-16
// relative), so any algebraic slip or a truncated series shows at once.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/filter/kalman.hpp"
#include "nav/ins/error_model.hpp"
#include "nav/ins/error_state.hpp"
#include "nav/ins/mechanization.hpp"

namespace navmc::nav {
namespace {

using units::deg;

// A full, well-conditioned covariance with correlations everywhere:
// P = D (B B^T / n + I / 2) D, B with entries in [-1, 1] from a fixed formula,
// D the typical sigmas of each block. The test's own matrices are dynamic
// (one instantiation of Eigen's products for every capacity).
Eigen::MatrixXd test_covariance(int n) {
  Eigen::MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = std::sin(1.0 + 3.7 * i + 1.3 * j * j);
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) {
    const double s[] = {1e-3, 0.1, 3.0, 1e-3, 1e-5};  // att, vel, pos, accel bias, gyro bias
    d(i) = i < 15 ? s[i / 3] : 1e-4;                  // scale factors, cross-couplings
  }
  const Eigen::MatrixXd M = B * B.transpose() / n + 0.5 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd P = d.asDiagonal() * M * d.asDiagonal();
  return P.selfadjointView<Eigen::Upper>();  // exactly symmetric
}

DynamicsAverages manoeuvring_point() {
  LinearizationPoint p;
  const double lat = 60.0 * deg, lon = -70.0 * deg;
  p.r_eb_e = geodetic_to_ecef({lat, lon, 10000.0});
  p.C_b_e = C_e_n(lat, lon).transpose() * euler_to_dcm(Vector3d(30.0, 10.0, -60.0) * deg);
  p.f_ib_b = Vector3d(2.0, 3.0, -12.0);
  p.w_ib_b = Vector3d(0.3, -0.2, 0.25);
  Matrix3d M_a, M_g;
  M_a << 5e-2, -1.5e-2, 1e-2, -7.5e-3, -6e-2, 1.25e-2, -1.25e-2, 5e-3, 2e-2;
  M_g << 4e-2, -1.4e-2, 1.25e-2, 0.0, -3e-2, -7.5e-3, 0.0, 0.0, -1.75e-2;
  p.A_a = sensor_correction_matrix(M_a);
  p.A_g = sensor_correction_matrix(M_g);
  return averages_at(p);
}

ImuNoiseModel noise() {
  ImuNoiseModel imu;
  imu.accel_noise = Vector3d(1e-3, 2e-3, 3e-3);
  imu.gyro_noise = Vector3d(1e-5, 2e-5, 1.5e-5);
  imu.accel_bias_psd.setConstant(1e-10);
  imu.gyro_bias_psd.setConstant(1e-14);
  imu.accel_bias_tau = 300.0;
  imu.gyro_bias_tau = 600.0;
  imu.accel_bias_gm_sigma.setConstant(5e-4);
  imu.gyro_bias_gm_sigma.setConstant(2e-5);
  imu.accel_scale_psd.setConstant(1e-12);
  imu.gyro_scale_psd.setConstant(2e-12);
  imu.accel_cross_psd.setConstant(3e-13);
  imu.gyro_cross_psd.setConstant(4e-13);
  return imu;
}

// P <- Phi P Phi^T + Q, symmetrized from the upper triangle as
// predict_covariance() does.
Eigen::MatrixXd dense_predict(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Q) {
  const Eigen::MatrixXd R = Phi * P * Phi.transpose() + Q;
  return R.selfadjointView<Eigen::Upper>();
}

// max |A_ij - B_ij| / sqrt(B_ii B_jj)
double relative_difference(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::VectorXd sd = B.diagonal().cwiseSqrt();
  return ((A - B).array() / (sd * sd.transpose()).array()).abs().maxCoeff();
}

// The dense reference of one covariance block: discretize() of the dense F
// and Qc, with the diagonal sensor block taken exactly (Phi_ss = exp(fs T),
// discrete variance sensor_noise), as the structured path defines it; for
// trapezoidal, Q = Phi Qh Phi^T + Qh with Qh = (Qc_nav T / 2, half of each
// exact sensor variance in the proportion h ps^2 + h = qd).
template <int N>
DiscreteModel<N> dense_reference(const SquareMatrix<N>& F, const SquareMatrix<N>& Qc, double T, Discretization method) {
  constexpr int S = N - 9;
  DiscreteModel<N> d = discretize<N>(F, Qc, T, method);
  const Eigen::Matrix<double, S, 1> fs = F.template bottomRightCorner<S, S>().diagonal();
  const Eigen::Matrix<double, S, 1> q = Qc.template bottomRightCorner<S, S>().diagonal();
  Eigen::Matrix<double, S, 1> ps, qd;
  for (int i = 0; i < S; ++i) {
    ps(i) = std::exp(fs(i) * T);
    qd(i) = fs(i) == 0.0 ? q(i) * T : q(i) * (1.0 - std::exp(2.0 * fs(i) * T)) / (-2.0 * fs(i));
  }
  d.Phi.template bottomRightCorner<S, S>().diagonal() = ps;
  if (method == Discretization::first_order) {
    d.Q.template bottomRightCorner<S, S>().diagonal() = qd;
  } else {
    Eigen::MatrixXd Qh = Qc * (0.5 * T);
    Qh.bottomRightCorner(S, S).diagonal() = qd.cwiseQuotient((ps.cwiseAbs2().array() + 1.0).matrix());
    const Eigen::MatrixXd Phi = d.Phi;
    d.Q = Phi * Qh * Phi.transpose() + Qh;
  }
  return d;
}

template <int N>
void check_structured_predict(const StateLayout& L, const std::string& name) {
  const DynamicsAverages avg = manoeuvring_point();
  const ImuNoiseModel imu = noise();
  const ErrorDynamicsBlocks<N> Fb = error_dynamics_blocks<N>(avg, imu, GravityGradient::full, L);
  const SquareMatrix<N> F = error_dynamics<N>(avg, imu, GravityGradient::full, L);
  const NoiseDensityBlocks<N> Qb = noise_density_blocks<N>(avg.C_b_e, avg.A_a, avg.A_g, imu, L);
  const SquareMatrix<N> Qc = noise_density<N>(avg.C_b_e, avg.A_a, avg.A_g, imu, L);
  for (const Discretization method : {Discretization::first_order, Discretization::trapezoidal}) {
    for (const double T : {0.01, 0.1, 1.0}) {
      const std::string what = name + " T=" + std::to_string(T) +
                               (method == Discretization::first_order ? " first_order" : " trapezoidal");
      // Reference: dense Phi and Q, dense predict.
      const DiscreteModel<N> d = dense_reference<N>(F, Qc, T, method);
      const Eigen::MatrixXd P0 = test_covariance(N), Phi_d = d.Phi;
      const Eigen::VectorXd x_ref = Phi_d * (P0.col(2) / P0(2, 2));
      const Eigen::MatrixXd P_ref = dense_predict(P0, Phi_d, d.Q);
      // Structured.
      EXPECT_LT((dense<N>(structured_transition<N>(Fb, T, method)) - d.Phi).cwiseAbs().maxCoeff(), 1e-15) << what;
      SquareMatrix<N> P = test_covariance(N);
      Eigen::Matrix<double, N, 1> x = P.col(2) / P(2, 2);
      structured_predict<N>(P, &x, Fb, Qb, T, method);
      EXPECT_LT(relative_difference(P, P_ref), 1e-13) << what;
      EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0) << what;
      EXPECT_LT((x - x_ref).norm(), 1e-14 * x_ref.norm()) << what;
    }
  }
  // Van Loan: exp(F T) keeps the structure exactly (zeros stay zeros), so
  // the structured congruence loses nothing.
  const DiscreteModel<N> vl = discretize<N>(F, Qc, 1.0, Discretization::van_loan);
  EXPECT_EQ(dense<N>(structured_transition<N>(vl.Phi)), vl.Phi);
  const Eigen::MatrixXd P_ref = dense_predict(test_covariance(N), vl.Phi, vl.Q);
  SquareMatrix<N> P = test_covariance(N);
  structured_congruence<N>(P, structured_transition<N>(vl.Phi));
  P += vl.Q;
  EXPECT_LT(relative_difference(P, P_ref), 1e-13);
  // The sensor diagonal of the structured transition is Van Loan's (exact).
  const StructuredTransition<N> Phi = structured_transition<N>(Fb, 1.0, Discretization::first_order);
  for (int i = 0; i < N - 9; ++i) EXPECT_NEAR(Phi.ss(i), vl.Phi(9 + i, 9 + i), 1e-13) << name << " sensor state " << i;  // Van Loan rounding: ~1e-14
}

TEST(StructuredPropagation, MatchesDensePredict15) { check_structured_predict<15>(standard_layout(15), "N=15"); }
TEST(StructuredPropagation, MatchesDensePredict21) { check_structured_predict<21>(standard_layout(21), "N=21"); }
TEST(StructuredPropagation, MatchesDensePredict33) { check_structured_predict<33>(standard_layout(33), "N=33"); }
TEST(StructuredPropagation, MatchesDensePredictGaussMarkov21) {
  check_structured_predict<21>(state_layout(StateSet::biases, true), "N=21 biases+gauss_markov");
}
TEST(StructuredPropagation, MatchesDensePredictGaussMarkov39) {
  check_structured_predict<48>(state_layout(StateSet::cross_couplings, true), "39 states in capacity 48: cross_couplings+gauss_markov");
}

// The reference mechanization, written with the public reference forms.
NavState reference_mechanize(const NavState& old, const ImuIncrement& inc, double dt) {
  NavState s;
  const Matrix3d C_new = earth_rotation(dt) * old.C_b_e * exp_so3(inc.dtheta_ib_b);
  s.C_b_e = 1.5 * C_new - 0.5 * (C_new * C_new.transpose()) * C_new;
  const Vector3d dv_ib_e = average_attitude(old.C_b_e, inc.dtheta_ib_b, dt) * inc.dv_ib_b;
  s.v_eb_e = old.v_eb_e + dv_ib_e + (gravity_ecef(old.r_eb_e) - 2.0 * omega_ie_e().cross(old.v_eb_e)) * dt;
  s.r_eb_e = old.r_eb_e + 0.5 * dt * (old.v_eb_e + s.v_eb_e);
  return s;
}

// Angles on both sides of the series threshold (0.05 rad) and far beyond;
// steps from 1 kHz to 1 s (the Earth-rotation series) and backward.
TEST(MechanizationFastPath, MatchesReferenceFormsToRounding) {
  NavState s;
  s.r_eb_e = geodetic_to_ecef({-33.0 * deg, 151.0 * deg, 50.0});
  s.v_eb_e = Vector3d(120.0, -80.0, 5.0);
  s.C_b_e = C_e_n(-33.0 * deg, 151.0 * deg).transpose() * euler_to_dcm(Vector3d(0.3, -0.2, 2.0));
  const Vector3d axis = Vector3d(0.3, -0.8, 0.52).normalized();
  for (const double angle : {0.0, 1e-9, 1e-5, 1e-4, 0.01, 0.0499, 0.0501, 0.3, 2.0}) {
    for (const double dt : {0.001, 0.01, 1.0, -0.01}) {
      ImuIncrement inc;
      inc.dtheta_ib_b = angle * axis;
      inc.dv_ib_b = Vector3d(0.4, -0.3, -9.8) * dt;
      const NavState a = mechanize(s, inc, dt), b = reference_mechanize(s, inc, dt);
      EXPECT_LT((a.C_b_e - b.C_b_e).cwiseAbs().maxCoeff(), 1e-15) << angle << " " << dt;
      EXPECT_LT((a.v_eb_e - b.v_eb_e).norm(), 4e-15 * (s.v_eb_e.norm() + 10.0)) << angle << " " << dt;
      EXPECT_LT((a.r_eb_e - b.r_eb_e).norm(), 2e-15 * s.r_eb_e.norm()) << angle << " " << dt;
    }
  }
}

}  // namespace
}  // namespace navmc::nav
