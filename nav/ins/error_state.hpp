// The error state of the INS/GNSS filter: layout, sign conventions, and the
// one pair of functions that define the navigation-error sign for everyone
// (the filter's feedback AND the Monte-Carlo analysis).
//
// Conventions (EQUATIONS.md "Error-state model", seed (16), Groves 14.2.3):
//
// * Layout of dx (ECEF, SI):
//     att  0..2   dpsi_eb_e   attitude error [rad]
//     vel  3..5   dv_eb_e     velocity error [m/s]
//     pos  6..8   dr_eb_e     position error [m]
//     ba   9..11  residual accelerometer bias [m/s^2]
//     bg  12..14  residual gyro bias [rad/s]
//   21 states add
//     sa  15..17  residual accelerometer scale factors, diag(M_a) [-]
//     sg  18..20  residual gyro scale factors, diag(M_g) [-]
//   33 states add
//     ma  21..26  residual accelerometer cross-couplings, off-diag(M_a) [-]
//     mg  27..32  residual gyro cross-couplings, off-diag(M_g) [-]
//   Cross-coupling order = off-diagonal elements of M row-major:
//   (0,1), (0,2), (1,0), (1,2), (2,0), (2,1)  (see offdiag_row / offdiag_col).
//
// * Navigation errors are "estimated minus true" (lecture slide "Pos, Vel,
//   Force and Angular Rate Errors"):
//     C_b_e_est = exp_so3(dpsi) * C_b_e_true   (= (I + [dpsi x]) C_true to first order)
//     v_est = v_true + dv,  r_est = r_true + dr.
//   nav_error() computes dx from (estimate, reference); remove_nav_error()
//   takes an error out of an estimate. remove_nav_error(est, nav_error(est, ref))
//   reproduces ref up to rounding.
//
// * Sensor-error states are RESIDUAL sensor errors: "true sensor error minus
//   the estimate already applied" (seed (12), (13)):
//     x_ba = b_a - b^_a,  x_sa = diag(M_a - M^_a),  x_ma = offdiag(M_a - M^_a)
//   (same for the gyro), where the sensors follow seed (4), Groves (4.18):
//     f~ = b_a + (I + M_a) f + w_a,   w~ = b_g + (I + M_g) w + w_g.
//   The applied estimate is removed by inverting that model exactly
//   (correct_increment):  f^ = (I + M^_a)^-1 (f~ - b^_a)
//   (= f~ - b^_a - M^_a f~ to first order), and so the error of the corrected
//   specific force is, to first order in the residual,
//     df = f^ - f = (I + M^_a)^-1 (x_ba + dM_a f^) = A_a F_xa(f^) x_a,
//   "estimated minus true" like the navigation errors. That makes the velocity
//   error grow with +C^_b_e A_a F_xa dx_a (seed (16), F24) and the attitude
//   error with +C^_b_e A_g F_xg dx_g (F15). A = (I + M^)^-1 = I when no scale
//   factor / cross-coupling estimate has been applied.
//   Closed-loop feedback adds the residual to the applied estimate:
//   b^_a += x_ba, M^_a += (x_sa on the diagonal, x_ma off it).
#pragma once

#include <Eigen/Core>

#include "nav/ins/mechanization.hpp"

namespace navmc::nav {

/// Index of each block of the error state (see the header comment).
namespace ix {
constexpr int att = 0, vel = 3, pos = 6, ba = 9, bg = 12, sa = 15, sg = 18, ma = 21, mg = 27;
}  // namespace ix

/// Which sensor errors are estimated.
enum class StateSet {
  biases,           // 15 states
  scale_factors,    // 21 states: + scale factors
  cross_couplings,  // 33 states: + scale factors + cross-couplings
};

/// Number of error states of a state set.
constexpr int state_count(StateSet s) {
  return s == StateSet::biases ? 15 : (s == StateSet::scale_factors ? 21 : 33);
}

/// The state set that has N states (N = 15, 21, 33).
template <int N>
constexpr StateSet state_set_of() {
  static_assert(N == 15 || N == 21 || N == 33, "the error state has 15, 21 or 33 elements");
  return N == 15 ? StateSet::biases : (N == 21 ? StateSet::scale_factors : StateSet::cross_couplings);
}

/// Sensor-error states per sensor triad (accelerometer or gyro) for N states: 3, 6 or 12.
constexpr int sensor_states_per_triad(int N) { return (N - 9) / 2; }

/// Row and column of the k-th cross-coupling element of M (row-major off-diagonal).
inline constexpr int offdiag_row[6] = {0, 0, 1, 1, 2, 2};
inline constexpr int offdiag_col[6] = {1, 2, 0, 2, 0, 1};

/// Navigation error: [dpsi_eb_e, dv_eb_e, dr_eb_e] (9 x 1).
using NavError = Eigen::Matrix<double, 9, 1>;

/// dx = estimate - reference: dpsi = log_so3(C_est C_ref^T), dv = v_est - v_ref,
/// dr = r_est - r_ref. The ONE definition of the navigation-error sign.
NavError nav_error(const NavState& estimate, const NavState& reference);

/// The reference state relative to which `estimate` has the error dx:
/// C = exp_so3(-dpsi) C_est, v = v_est - dv, r = r_est - dr. Closed-loop
/// feedback and open-loop output use it; inverse of nav_error.
NavState remove_nav_error(const NavState& estimate, const NavError& dx);

/// Estimate of the IMU errors of seed (4), Groves (4.18): bias [m/s^2, rad/s]
/// and M (diagonal = scale factor, off-diagonal = cross-coupling) [-].
struct ImuErrorEstimate {
  Vector3d b_a = Vector3d::Zero();  // accelerometer bias [m/s^2]
  Vector3d b_g = Vector3d::Zero();  // gyro bias [rad/s]
  Matrix3d M_a = Matrix3d::Zero();  // accelerometer scale factor / cross-coupling [-]
  Matrix3d M_g = Matrix3d::Zero();  // gyro scale factor / cross-coupling [-]
};

/// (I + M)^-1: the matrix that removes a scale-factor / cross-coupling
/// estimate. I + M is within a few percent of the identity (condition number
/// ~1), so the 3x3 cofactor inverse is exact to rounding; the matrix itself is
/// needed (it multiplies F_xa in F), which is why it is formed explicitly.
Matrix3d sensor_correction_matrix(const Matrix3d& M);

/// Corrected increments: dv^ = (I + M^_a)^-1 (dv~ - b^_a dt),
/// dtheta^ = (I + M^_g)^-1 (dtheta~ - b^_g dt): exact inverse of seed (4)
/// without the noise, for rates constant over the interval.
ImuIncrement correct_increment(const ImuIncrement& measured, const ImuErrorEstimate& estimate, double dt);

/// Same with precomputed A_a = (I + M^_a)^-1, A_g = (I + M^_g)^-1 (the filter's hot path).
ImuIncrement correct_increment(const ImuIncrement& measured, const Vector3d& b_a, const Vector3d& b_g,
                               const Matrix3d& A_a, const Matrix3d& A_g, double dt);

/// The applied estimate plus the residual sensor states of x (indices 9..N-1):
/// b += x_b, diag(M) += x_s, offdiag(M) += x_m. This is the closed-loop
/// feedback of the sensor states and the filter's total sensor estimate.
template <int N>
ImuErrorEstimate add_sensor_states(const ImuErrorEstimate& applied, const Eigen::Matrix<double, N, 1>& x) {
  static_assert(N == 15 || N == 21 || N == 33, "the error state has 15, 21 or 33 elements");
  ImuErrorEstimate e = applied;
  e.b_a += x.template segment<3>(ix::ba);
  e.b_g += x.template segment<3>(ix::bg);
  if constexpr (N >= 21) {
    e.M_a.diagonal() += x.template segment<3>(ix::sa);
    e.M_g.diagonal() += x.template segment<3>(ix::sg);
  }
  if constexpr (N >= 33) {
    for (int k = 0; k < 6; ++k) {
      e.M_a(offdiag_row[k], offdiag_col[k]) += x(ix::ma + k);
      e.M_g(offdiag_row[k], offdiag_col[k]) += x(ix::mg + k);
    }
  }
  return e;
}

}  // namespace navmc::nav
