#include "nav/gnss/geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "nav/core/earth.hpp"

namespace navmc::nav {

namespace {
using Matrix4d = Eigen::Matrix4d;
using Vector4d = Eigen::Vector4d;

// One row of H_G^n (Groves 9.89 with the NED line of sight), as a column.
Vector4d h_row(const Vector3d& u_as_n) { return {-u_as_n.x(), -u_as_n.y(), -u_as_n.z(), 1.0}; }

Dop nan_dop() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan, nan, nan, nan};
}

// Groves (9.90)-(9.91) from G = H^T H (n >= 4 rows accumulated).
Dop dop_of_normal_matrix(const Matrix4d& G) {
  const Eigen::SelfAdjointEigenSolver<Matrix4d> eig(G);
  if (eig.info() != Eigen::Success) return nan_dop();
  const Vector4d& lambda = eig.eigenvalues();  // ascending
  if (!(lambda(0) > 0.0) || lambda(3) > kDopMaxCondition * lambda(0)) return nan_dop();
  // Q = V diag(1/lambda) V^T; only its diagonal is needed.
  const Matrix4d& V = eig.eigenvectors();
  const Vector4d q = V.cwiseAbs2() * lambda.cwiseInverse();
  Dop d;
  d.hdop = std::sqrt(q(0) + q(1));
  d.vdop = std::sqrt(q(2));
  d.pdop = std::sqrt(q(0) + q(1) + q(2));
  d.tdop = std::sqrt(q(3));
  d.gdop = std::sqrt(q.sum());
  return d;
}
}  // namespace

Vector3d line_of_sight(const Vector3d& r_ea_e, const Vector3d& r_es_e) {
  const Vector3d dr = r_es_e - r_ea_e;
  const double range = dr.norm();
  if (!(range > 0.0)) throw std::invalid_argument("line_of_sight: satellite and antenna positions coincide");
  return dr / range;  // Groves (8.41)
}

ElevationAzimuth elevation_azimuth_ned(const Vector3d& u_as_n) {
  ElevationAzimuth ea;
  ea.elevation = -std::asin(std::clamp(u_as_n.z(), -1.0, 1.0));  // Groves (8.57)
  double az = std::atan2(u_as_n.y(), u_as_n.x());                // Groves (8.57)
  if (az < 0.0) az += 2.0 * std::numbers::pi;
  ea.azimuth = az < 2.0 * std::numbers::pi ? az : 0.0;  // -0 + 2 pi rounds to 2 pi
  return ea;
}

ElevationAzimuth elevation_azimuth(const Vector3d& r_ea_e, const Vector3d& r_es_e) {
  const Geodetic g = ecef_to_geodetic(r_ea_e);
  const Vector3d u_as_n = C_e_n(g.latitude, g.longitude) * line_of_sight(r_ea_e, r_es_e);  // Groves (8.39)
  return elevation_azimuth_ned(u_as_n);
}

Dop dop_ned(std::span<const Vector3d> u_as_n) {
  if (u_as_n.size() < 4) return nan_dop();
  Matrix4d G = Matrix4d::Zero();
  for (const Vector3d& u : u_as_n) {
    const Vector4d h = h_row(u);
    G.noalias() += h * h.transpose();  // H^T H = sum_j h_j h_j^T
  }
  return dop_of_normal_matrix(G);
}

Dop dop(const Vector3d& r_ea_e, const SatelliteSet& sats) {
  if (sats.count < 0 || sats.count > kMaxSatellites)
    throw std::invalid_argument("dop: satellite count " + std::to_string(sats.count) + " outside 0.." +
                                std::to_string(kMaxSatellites));
  if (sats.count < 4) return nan_dop();
  const Geodetic g = ecef_to_geodetic(r_ea_e);
  const Matrix3d C = C_e_n(g.latitude, g.longitude);
  Matrix4d G = Matrix4d::Zero();
  for (int j = 0; j < sats.count; ++j) {
    const Vector3d u_as_n = C * line_of_sight(r_ea_e, sats.sat[j].r_es_e);  // Groves (8.39)
    const Vector4d h = h_row(u_as_n);
    G.noalias() += h * h.transpose();
  }
  return dop_of_normal_matrix(G);
}

}  // namespace navmc::nav
