// ECEF strapdown inertial mechanization, precise form (Groves 5.2-5.3,
// docs/EQUATIONS.md "ECEF strapdown mechanization").
#pragma once

#include <Eigen/Core>

namespace navmc::nav {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Navigation state of body b relative to the Earth, resolved in ECEF.
struct NavState {
  Vector3d r_eb_e = Vector3d::Zero();      // position [m]
  Vector3d v_eb_e = Vector3d::Zero();      // velocity [m/s]
  Matrix3d C_b_e = Matrix3d::Identity();   // body-to-ECEF attitude
};

/// Inertial increments over one IMU interval, body axes:
/// dtheta_ib_b = integral of w_ib_b dt [rad]; dv_ib_b = integral of f_ib_b dt [m/s]
/// (the specific-force increment; with constant rates over the interval
/// these are w*dt and f*dt, which is how the mechanization interprets them).
struct ImuIncrement {
  Vector3d dtheta_ib_b = Vector3d::Zero();  // [rad]
  Vector3d dv_ib_b = Vector3d::Zero();      // [m/s]
};

/// Earth rotation over dt: C_{e-}^{e+} (docs/EQUATIONS.md attitude update).
Matrix3d earth_rotation(double dt);

/// C_bbar_e, the interval-average body-to-ECEF attitude that resolves the
/// specific-force increment (docs/EQUATIONS.md, Groves 5.84 in ECEF).
Matrix3d average_attitude(const Matrix3d& C_b_e_old, const Vector3d& dtheta_ib_b, double dt);

/// One mechanization step over dt [s] (> 0; negative dt integrates backward):
/// attitude (precise), specific force (interval average), velocity (gravity at
/// the old position, Coriolis), position (trapezoidal). orthonormalize: apply
/// the first-order orthonormality correction of the DCM (Groves 5.79) after the
/// attitude update; a caller may skip it on most steps (it only removes the
/// rounding error of the products, ~1e-16 per step) to save its two 3 x 3 products.
NavState mechanize(const NavState& old, const ImuIncrement& inc, double dt, bool orthonormalize = true);

}  // namespace navmc::nav
