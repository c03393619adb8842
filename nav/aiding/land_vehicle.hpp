// Land-vehicle measurement models (issue 20): odometer speed, the
// non-holonomic constraint (NHC), zero-velocity and zero-angular-rate updates
// (ZUPT, ZARU). Groves 2nd ed. 16.2 (odometers: 16.2.1; NHC: 16.2.? "motion
// constraints", eq. 16.39-16.41 in spirit), 15.3 (ZUPT / ZARU); the error
// state and its sign conventions are those of nav/ins/error_state.hpp.
//
// Frames. The vehicle frame v: x forward, y right, z down. The IMU body b is
// rotated from it by the mounting angles (roll, pitch, yaw of b in v):
// C_b_v = euler_to_dcm(mounting). The wheel point w (its contact point, where
// the constraints hold) is at the lever arm l_bw_b from the IMU. Its velocity
// relative to the Earth, in vehicle axes:
//   u_v = C_b_v (C_e_b v_eb_e + w_eb_b x l_bw_b),   w_eb_b = w_ib_b - C_e_b w_ie_e.
// The odometer measures (1 + s) u_x, s its scale-factor error; the NHC says
// u_y = u_z = 0 (a real program passes z = 0; a simulation passes the truth's
// u_y, u_z plus its slip noise, which is what "0" is to a car that slips).
//
// The 3 vehicle states (StateLayout::veh): the odometer scale-factor residual
// x_s = s - s^ ("true minus applied", like the sensor states), and the
// mounting residual: a rotation vector in vehicle axes with
// C_b_v = exp([x_m x]) C^_b_v, of which the pitch (y) and yaw (z) components
// are states: the roll about the forward axis moves neither u_y nor u_z to
// first order when u is along x, so it is unobservable and not estimated.
// Closed-loop feedback: s^ += x_s, C^_b_v <- exp([(0, x_my, x_mz) x]) C^_b_v.
//
// Jacobian of the wheel velocity (truth minus predicted, first order; with
// C_e_b = C^_e_b (I + [psi x]) for the attitude error psi = dpsi_eb_e, v =
// v^ - dv, w_ib_b = w^ - dw, dw = A_g F_xg x_g the gyro-state columns of
// for_each_gyro_column):
//   u_b - u^_b = (-C^_e_b [v^ x] - [l x] C^_e_b [w_ie x]) psi - C^_e_b dv + [l x] dw
//   u_v - u^_v = C^_b_v (u_b - u^_b) - [u^_v x] x_m
// so that, with J = d(u_v - u^_v)/dx (3 x N),
//   odometer: z - (1 + s^) u^_x = (1 + s^) J_x x + u^_x x_s,
//   NHC:      z - (u^_y, u^_z) = J_yz x.
// ZUPT (at rest the IMU's own velocity is zero; v^ = v + dv):
//   z_v - v^_eb_e = -dv                                    (H_vel = -I)
// ZARU (at rest w_eb_b = 0; w^_eb_b = w^_ib_b - C^_e_b w_ie_e):
//   z_w - w^_eb_b = C^_e_b [w_ie x] psi - dw               (one IMU interval's
//   corrected rate, so R adds the gyro white noise of that interval, S_g / dt).
// Header-only, instantiated with the filter per state capacity.
#pragma once

#include <Eigen/Core>

#include "nav/core/constants.hpp"
#include "nav/core/rotation.hpp"
#include "nav/gnss/loosely_coupled.hpp"
#include "nav/ins/error_model.hpp"
#include "nav/ins/error_state.hpp"

namespace navmc::nav {

/// C_b_v of mounting angles (roll, pitch, yaw of the IMU body in the vehicle frame) [rad].
inline Matrix3d mounting_dcm(const Vector3d& roll_pitch_yaw) { return euler_to_dcm(roll_pitch_yaw); }

/// The Earth-referenced angular rate in body axes, w_eb_b = w_ib_b - C_e_b w_ie_e [rad/s].
inline Vector3d earth_referenced_rate(const NavState& s, const Vector3d& w_ib_b) {
  return w_ib_b - s.C_b_e.transpose() * Vector3d(0.0, 0.0, wgs84::omega_ie);
}

/// u_v: the velocity of the wheel point at l_bw_b [m] in vehicle axes [m/s].
inline Vector3d wheel_velocity_v(const NavState& s, const Vector3d& w_ib_b, const Vector3d& l_bw_b,
                                 const Matrix3d& C_b_v) {
  return C_b_v * (s.C_b_e.transpose() * s.v_eb_e + earth_referenced_rate(s, w_ib_b).cross(l_bw_b));
}

/// The wheel velocity predicted by the INS and its Jacobian J (3 x N, see the
/// header comment), computed once per epoch; odometer() and nonholonomic()
/// then give the measurements. w_ib_b, f_ib_b: the corrected rate and specific
/// force; A_g = (I + M^_g)^-1; C_b_v: the mounting estimate; L.veh >= 0.
template <int N>
struct VehicleRows {
  VehicleRows(const NavState& ins, const Vector3d& w_ib_b, const Vector3d& f_ib_b, const Matrix3d& A_g,
              const Vector3d& l_bw_b, const Matrix3d& C_b_v, const StateLayout& L)
      : veh(L.veh) {
    require_fits(L, N, "VehicleRows");
    if (L.veh < 0) throw std::invalid_argument("VehicleRows: the layout has no land-vehicle states");
    const Matrix3d C_e_b = ins.C_b_e.transpose();
    const Vector3d w_ie_e(0.0, 0.0, wgs84::omega_ie);
    u_v = wheel_velocity_v(ins, w_ib_b, l_bw_b, C_b_v);
    J.setZero();
    const Matrix3d L_x = skew(l_bw_b);
    J.template middleCols<3>(ix::att) = C_b_v * (-C_e_b * skew(ins.v_eb_e) - L_x * C_e_b * skew(w_ie_e));
    J.template middleCols<3>(ix::vel) = -C_b_v * C_e_b;
    const Matrix3d CL = C_b_v * L_x;
    for_each_gyro_column(L, A_g, w_ib_b, f_ib_b, [&](int col, const Vector3d& dw) { J.col(col) += CL * dw; });
    const Matrix3d U_x = skew(u_v);
    J.col(L.veh + 1) = -U_x.col(1);
    J.col(L.veh + 2) = -U_x.col(2);
  }
  /// Odometer speed [m/s] with variance var [m^2/s^2]; s^ the applied scale-factor estimate.
  LinearMeasurement<1, N> odometer(double speed, double scale_factor, double var) const {
    LinearMeasurement<1, N> m;
    m.z(0) = speed - (1.0 + scale_factor) * u_v.x();
    m.H = (1.0 + scale_factor) * J.row(0);
    m.H(0, veh) += u_v.x();
    m.R(0, 0) = var;
    return m;
  }
  /// The constraint u_y = z(0), u_z = z(1) [m/s] (z = 0 for a real vehicle) with covariance R.
  LinearMeasurement<2, N> nonholonomic(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) const {
    LinearMeasurement<2, N> m;
    m.z = z - u_v.template tail<2>();
    m.H = J.template bottomRows<2>();
    m.R = R;
    return m;
  }
  Vector3d u_v;                  // predicted wheel velocity, vehicle axes [m/s]
  Eigen::Matrix<double, 3, N> J; // d(u_v - u^_v)/dx
  int veh;
};

/// ZUPT: the IMU velocity is z_v (zero at rest; a simulation adds its noise)
/// [m/s, ECEF], each axis with variance var [m^2/s^2].
template <int N>
LinearMeasurement<3, N> zero_velocity_measurement(const NavState& ins, const Vector3d& z_v, double var) {
  LinearMeasurement<3, N> m;
  m.z = z_v - ins.v_eb_e;
  m.H.setZero();
  m.H.template middleCols<3>(ix::vel) = -Matrix3d::Identity();
  m.R = var * Matrix3d::Identity();
  return m;
}

/// ZARU: the Earth-referenced body rate is z_w (zero at rest) [rad/s], each
/// axis with variance var [rad^2/s^2] (the caller adds the gyro white noise
/// of the interval w_ib_b is the corrected rate of).
template <int N>
LinearMeasurement<3, N> zero_angular_rate_measurement(const NavState& ins, const Vector3d& w_ib_b,
                                                      const Vector3d& f_ib_b, const Matrix3d& A_g,
                                                      const StateLayout& L, const Vector3d& z_w, double var) {
  require_fits(L, N, "zero_angular_rate_measurement");
  LinearMeasurement<3, N> m;
  const Matrix3d C_e_b = ins.C_b_e.transpose();
  m.z = z_w - earth_referenced_rate(ins, w_ib_b);
  m.H.setZero();
  m.H.template middleCols<3>(ix::att) = C_e_b * skew(Vector3d(0.0, 0.0, wgs84::omega_ie));
  for_each_gyro_column(L, A_g, w_ib_b, f_ib_b, [&](int col, const Vector3d& dw) { m.H.col(col) -= dw; });
  m.R = var * Matrix3d::Identity();
  return m;
}

}  // namespace navmc::nav
