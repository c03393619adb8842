#include "nav/core/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace navmc::nav {

RodriguesCoefficients rodrigues_coefficients(double x) {
  const double x2 = x * x;
  if (x < 1e-4) {
    // Taylor series; truncation below 1e-20 relative for x < 1e-4.
    return {1.0 - x2 / 6.0 + x2 * x2 / 120.0, 0.5 - x2 / 24.0 + x2 * x2 / 720.0,
            1.0 / 6.0 - x2 / 120.0 + x2 * x2 / 5040.0};
  }
  const double s = std::sin(x);
  const double a = s / x;
  return {a, (1.0 - std::cos(x)) / x2, (x - s) / (x2 * x)};
}

Matrix3d exp_so3(const Vector3d& phi) {
  const RodriguesCoefficients k = rodrigues_coefficients(phi.norm());
  const Matrix3d S = skew(phi);
  return Matrix3d::Identity() + k.a * S + k.b * (S * S);
}

Vector3d log_so3(const Matrix3d& C) {
  const Vector3d w(C(2, 1) - C(1, 2), C(0, 2) - C(2, 0), C(1, 0) - C(0, 1));  // 2 sin(x) u
  const double s2 = w.norm();                                                // 2 sin x
  const double c2 = C.trace() - 1.0;                                         // 2 cos x
  const double x = std::atan2(s2, c2);
  if (x < 1e-4) {
    // x / sin x = 1 + x^2/6 + 7x^4/360
    return 0.5 * (1.0 + x * x / 6.0 + 7.0 * x * x * x * x / 360.0) * w;
  }
  if (x < 3.1) return (x / s2) * w;
  // Near pi: axis from the symmetric part, C + C^T = 2 cos x I + 2 (1 - cos x) u u^T.
  const Matrix3d B = 0.5 * (C + C.transpose()) - std::cos(x) * Matrix3d::Identity();
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Vector3d u = B.col(k) / std::sqrt(B(k, k) * (1.0 - std::cos(x)));
  u.normalize();
  if (u.dot(w) < 0.0) u = -u;
  return x * u;
}

Matrix3d euler_to_dcm(const Vector3d& rpy) {
  const double sp = std::sin(rpy.x()), cp = std::cos(rpy.x());
  const double st = std::sin(rpy.y()), ct = std::cos(rpy.y());
  const double ss = std::sin(rpy.z()), cs = std::cos(rpy.z());
  Matrix3d C;  // C_b_n, Groves (2.22) transposed
  C << ct * cs, -cp * ss + sp * st * cs, sp * ss + cp * st * cs,  //
      ct * ss, cp * cs + sp * st * ss, -sp * cs + cp * st * ss,   //
      -st, sp * ct, cp * ct;
  return C;
}

Vector3d dcm_to_euler(const Matrix3d& C) {
  // Groves (2.17)
  const double pitch = -std::asin(std::clamp(C(2, 0), -1.0, 1.0));
  return {std::atan2(C(2, 1), C(2, 2)), pitch, std::atan2(C(1, 0), C(0, 0))};
}

Eigen::Quaterniond dcm_to_quat(const Matrix3d& C) {
  Eigen::Quaterniond q(C);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q.normalized();
}

Matrix3d quat_to_dcm(const Eigen::Quaterniond& q) { return q.normalized().toRotationMatrix(); }

Matrix3d orthonormalize(const Matrix3d& C) {
  // C <- C - 1/2 (C C^T - I) C, Groves (5.79); two passes.
  Matrix3d R = C;
  for (int i = 0; i < 2; ++i) R = R - 0.5 * (R * R.transpose() - Matrix3d::Identity()) * R;
  return R;
}

}  // namespace navmc::nav
