// Loosely coupled GNSS measurement models: position and velocity of the
// antenna with a lever arm (Groves 14.3.1; docs/EQUATIONS.md "Kalman filter").
//
// Innovations (measured minus predicted from the INS):
//   z_r = r_GNSS - r^_INS - C^_b_e l_ba_b
//   z_v = v_GNSS - v^_INS - C^_b_e (w^_ib_b x l_ba_b) + Omega_ie C^_b_e l_ba_b
// Measurement matrices, to first order in the error state of error_state.hpp
// (errors "estimated minus true", residual sensor states):
//   H_r = [ [(C^ l) x]                                , 0  , -I , 0 ... ]
//   H_v = [ [(C^ (w^ x l)) x] - Omega_ie [(C^ l) x]   , -I , 0  , gyro: C^ [l x] A_g F_xg(w^, f^) ]
// Derivation of H_v: v_GNSS = v + C (w x l) - Omega_ie C l at the truth, with
// C = exp(-dpsi) C^ and w = w^ - A_g F_xg x_g. The attitude block is the
// exact Jacobian; Groves writes [(C^ (w^ x l) - Omega_ie C^ l) x], which
// differs by [(C^ l) x] Omega_ie (size |l| w_ie, negligible, but the
// numerical test sees it). The gyro term is +C^ [l x] A_g F_xg: a positive
// residual gyro bias means the true rate is below w^, so the true lever-arm
// velocity C (w x l) is smaller by C (x_bg x l) = -C [l x] x_bg, and
// z = truth - predicted gains -C (x_bg x l) = +C [l x] x_bg.
// With an estimated G_g the corrected rate also depends on the accelerometer
// states (w^ uses f^, see error_model.hpp); that term of H_v,
// -C^ [l x] A_g G^_g A_a F_xa, is left out: |l| |G^_g| |df| is below 1e-8 m/s
// for a 1 m lever arm, a tactical G_g and a 1 mg accelerometer error.
// R is passed in, resolved in ECEF.
#pragma once

#include <Eigen/Core>

#include "nav/ins/error_state.hpp"

namespace navmc::nav {

/// r_ea_e = r_eb_e + C_b_e l_ba_b: antenna position of an INS state.
Vector3d antenna_position(const NavState& s, const Vector3d& l_ba_b);
/// v_ea_e = v_eb_e + C_b_e (w_ib_b x l_ba_b) - Omega_ie C_b_e l_ba_b: antenna velocity.
Vector3d antenna_velocity(const NavState& s, const Vector3d& w_ib_b, const Vector3d& l_ba_b);

/// A linearized measurement: innovation z (measured - predicted), H, R.
template <int M, int N>
struct LinearMeasurement {
  Eigen::Matrix<double, M, 1> z;
  Eigen::Matrix<double, M, N> H;
  Eigen::Matrix<double, M, M> R;
};

/// GNSS position fix r_ea_e [m] with covariance R_e [m^2] (ECEF).
template <int N>
LinearMeasurement<3, N> position_measurement(const NavState& ins, const Vector3d& l_ba_b, const Vector3d& r_ea_e,
                                             const Matrix3d& R_e);

/// GNSS position and velocity [m, m/s] with 6 x 6 covariance R_e (ECEF).
/// w_ib_b and f_ib_b are the corrected angular rate w^ and specific force f^,
/// A_g = (I + M^_g)^-1 of the applied gyro estimate (identity when none); the
/// gyro-state columns of H follow the layout L (for_each_gyro_column).
template <int N>
LinearMeasurement<6, N> position_velocity_measurement(const NavState& ins, const Vector3d& w_ib_b,
                                                      const Vector3d& f_ib_b, const Matrix3d& A_g,
                                                      const Vector3d& l_ba_b, const Vector3d& r_ea_e,
                                                      const Vector3d& v_ea_e, const Eigen::Matrix<double, 6, 6>& R_e,
                                                      const StateLayout& L);

#define NAVMC_LOOSELY_COUPLED_EXTERN(N)                                                                         \
  extern template LinearMeasurement<3, N> position_measurement<N>(const NavState&, const Vector3d&,           \
                                                                  const Vector3d&, const Matrix3d&);          \
  extern template LinearMeasurement<6, N> position_velocity_measurement<N>(                                   \
      const NavState&, const Vector3d&, const Vector3d&, const Matrix3d&, const Vector3d&, const Vector3d&,   \
      const Vector3d&, const Eigen::Matrix<double, 6, 6>&, const StateLayout&);
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_LOOSELY_COUPLED_EXTERN)
#undef NAVMC_LOOSELY_COUPLED_EXTERN

}  // namespace navmc::nav
