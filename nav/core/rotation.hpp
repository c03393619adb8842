// Rotations: skew matrix, SO(3) exponential/logarithm (Rodrigues), DCM <->
// Hamilton quaternion, NED Euler angles. Groves (2013) section 2.2.
// Convention: C_b_n maps body-resolved vectors to NED: x_n = C_b_n * x_b.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace navmc::nav {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// [a x]: skew-symmetric matrix with skew(a) * b == a.cross(b).
inline Matrix3d skew(const Vector3d& a) {
  Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// Rotation matrix of the rotation vector phi (Rodrigues, Groves 2.23 /
/// docs/EQUATIONS.md attitude update); series form for |phi| < 1e-4 keeps full
/// double precision for tiny angles.
Matrix3d exp_so3(const Vector3d& phi);

/// Rotation vector of a rotation matrix (inverse of exp_so3), accurate for
/// tiny angles and near pi.
Vector3d log_so3(const Matrix3d& C);

/// Coefficients of Rodrigues' formula, a = sin(x)/x, b = (1-cos x)/x^2,
/// c = (1 - a)/x^2 = (x - sin x)/x^3 for x = |phi| (series for small x).
struct RodriguesCoefficients {
  double a, b, c;
};
RodriguesCoefficients rodrigues_coefficients(double angle);

/// NED Euler angles (roll phi, pitch theta, yaw psi) to C_b_n,
/// C_b_n = R_z(psi) R_y(theta) R_x(phi) (Groves 2.22 transposed).
Matrix3d euler_to_dcm(const Vector3d& rpy);
/// C_b_n to (roll, pitch, yaw), yaw in (-pi, pi].
Vector3d dcm_to_euler(const Matrix3d& C_b_n);

/// Hamilton unit quaternion of a DCM and back.
Eigen::Quaterniond dcm_to_quat(const Matrix3d& C);
Matrix3d quat_to_dcm(const Eigen::Quaterniond& q);

/// Re-orthonormalise a nearly orthonormal matrix (closest rotation, SVD-free
/// one-step symmetric correction; Groves 5.5.3).
Matrix3d orthonormalize(const Matrix3d& C);

}  // namespace navmc::nav
