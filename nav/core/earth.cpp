#include "nav/core/earth.hpp"

#include <cmath>

#include "nav/core/constants.hpp"
#include "nav/core/rotation.hpp"

namespace navmc::nav {

Vector3d geodetic_to_ecef(const Geodetic& p) {
  const double sL = std::sin(p.latitude), cL = std::cos(p.latitude);
  const double RE = transverse_radius(p.latitude);
  return {(RE + p.height) * cL * std::cos(p.longitude), (RE + p.height) * cL * std::sin(p.longitude),
          ((1.0 - wgs84::e2) * RE + p.height) * sL};
}

Geodetic ecef_to_geodetic(const Vector3d& r) {
  using namespace wgs84;
  const double a = R0, b = RP;
  const double ep2 = e2 / (1.0 - e2);
  const double p = std::hypot(r.x(), r.y());
  const double z = r.z();
  Geodetic g;
  g.longitude = std::atan2(r.y(), r.x());
  // Bowring: reduced latitude beta, geodetic latitude phi; cubic convergence.
  double beta = std::atan2(a * z, b * p);
  double phi = 0.0;
  for (int it = 0; it < 8; ++it) {
    const double sb = std::sin(beta), cb = std::cos(beta);
    phi = std::atan2(z + ep2 * b * sb * sb * sb, p - e2 * a * cb * cb * cb);
    const double beta_new = std::atan2((1.0 - f) * std::sin(phi), std::cos(phi));
    if (std::abs(beta_new - beta) < 1e-15) {
      beta = beta_new;
      break;
    }
    beta = beta_new;
  }
  const double s = std::sin(phi), c = std::cos(phi);
  g.latitude = phi;
  // Stable everywhere, including the poles (p -> 0).
  g.height = p * c + z * s - a * std::sqrt(1.0 - e2 * s * s);
  return g;
}

Matrix3d C_e_n(double L, double lambda) {
  const double sL = std::sin(L), cL = std::cos(L), sl = std::sin(lambda), cl = std::cos(lambda);
  Matrix3d C;
  C << -sL * cl, -sL * sl, cL,  //
      -sl, cl, 0.0,             //
      -cL * cl, -cL * sl, -sL;
  return C;
}

double meridian_radius(double L) {
  const double s = std::sin(L);
  const double d = 1.0 - wgs84::e2 * s * s;
  return wgs84::R0 * (1.0 - wgs84::e2) / (d * std::sqrt(d));
}

double transverse_radius(double L) {
  const double s = std::sin(L);
  return wgs84::R0 / std::sqrt(1.0 - wgs84::e2 * s * s);
}

double geocentric_surface_radius(double L) {
  const double s = std::sin(L), c = std::cos(L);
  const double k = 1.0 - wgs84::e2;
  return transverse_radius(L) * std::sqrt(c * c + k * k * s * s);
}

double somigliana_gravity(double L) {
  const double s2 = std::sin(L) * std::sin(L);
  // Groves (2.134)
  return wgs84::gamma_equator * (1.0 + 0.001931853 * s2) / std::sqrt(1.0 - wgs84::e2 * s2);
}

Vector3d gravitation_ecef(const Vector3d& r) {
  using namespace wgs84;
  const double mag_r = r.norm();
  if (mag_r == 0.0) return Vector3d::Zero();
  const double z_scale = 5.0 * (r.z() / mag_r) * (r.z() / mag_r);
  const double k = 1.5 * J2 * (R0 / mag_r) * (R0 / mag_r);
  const Vector3d w((1.0 - z_scale) * r.x(), (1.0 - z_scale) * r.y(), (3.0 - z_scale) * r.z());
  return -mu / (mag_r * mag_r * mag_r) * (r + k * w);  // Groves (2.142)
}

Vector3d gravity_ecef(const Vector3d& r) {
  const double w2 = wgs84::omega_ie * wgs84::omega_ie;
  // - Omega Omega r = w^2 (x, y, 0), Groves (2.133)
  return gravitation_ecef(r) + Vector3d(w2 * r.x(), w2 * r.y(), 0.0);
}

Matrix3d gravity_gradient_ecef(const Vector3d& r) {
  constexpr double h = 1.0;  // [m]
  Matrix3d G;
  for (int j = 0; j < 3; ++j) {
    Vector3d dr = Vector3d::Zero();
    dr(j) = h;
    G.col(j) = (gravity_ecef(r + dr) - gravity_ecef(r - dr)) / (2.0 * h);
  }
  return G;
}

Matrix3d Omega_ie_e() { return skew(omega_ie_e()); }

}  // namespace navmc::nav
