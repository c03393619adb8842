#include "nav/gnss/ranging.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "nav/core/earth.hpp"

namespace navmc::nav {

namespace {
constexpr double kOmegaOverC = wgs84::omega_ie / kSpeedOfLight;  // Sagnac angle per metre of range [rad/m]

/// d C_e_I / d theta at theta = w_ie tau.
Matrix3d dC_e_I_dtheta(double tau) {
  const double th = wgs84::omega_ie * tau;
  const double c = std::cos(th), s = std::sin(th);
  Matrix3d D;
  D << -s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0;
  return D;
}

/// The light-time solution: range, line of sight, C_e_I and its slope factor.
struct LightTime {
  double range;
  Vector3d u_as_e;
  Matrix3d C_e_I;
  double tau;
};

LightTime solve_light_time(const Vector3d& r_es_e, const Vector3d& r_ea_e) {
  double rho = (r_es_e - r_ea_e).norm();  // rho_0, no Sagnac
  Matrix3d C = Matrix3d::Identity();
  Vector3d dr = r_es_e - r_ea_e;
  for (int i = 0; i < kSagnacIterations; ++i) {  // fixed point of (8.35)
    C = C_e_I(rho / kSpeedOfLight);
    dr.noalias() = C * r_es_e;
    dr -= r_ea_e;
    rho = dr.norm();
  }
  return {rho, dr / rho, C, rho / kSpeedOfLight};
}
}  // namespace

Matrix3d C_e_I(double tau) {
  const double th = wgs84::omega_ie * tau;  // Earth rotation during transit, Groves (8.36)
  const double c = std::cos(th), s = std::sin(th);
  Matrix3d C;
  C << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return C;
}

GeometricRange geometric_range(const Vector3d& r_es_e, const Vector3d& r_ea_e) {
  const LightTime lt = solve_light_time(r_es_e, r_ea_e);
  GeometricRange g;
  g.range = lt.range;
  g.u_as_e = lt.u_as_e;
  g.sagnac_slope = kOmegaOverC * lt.u_as_e.dot(dC_e_I_dtheta(lt.tau) * r_es_e);
  return g;
}

double range_rate(const SatelliteState& sat, const Vector3d& r_ea_e, const Vector3d& v_ea_e) {
  const LightTime lt = solve_light_time(sat.r_es_e, r_ea_e);
  const Vector3d w_ie = omega_ie_e();
  const Vector3d v_i = sat.v_es_e + w_ie.cross(sat.r_es_e);                   // v_es_e + Omega_ie r_es_e
  return lt.u_as_e.dot(lt.C_e_I * v_i - (v_ea_e + w_ie.cross(r_ea_e)));       // Groves (8.44)
}

RangingPrediction predict_ranging(const SatelliteState& sat, const Vector3d& r_ea_e, const Vector3d& v_ea_e,
                                  double clock_offset, double clock_drift) {
  const LightTime lt = solve_light_time(sat.r_es_e, r_ea_e);
  const Vector3d& u = lt.u_as_e;
  const Vector3d w_ie = omega_ie_e();
  const Matrix3d D = dC_e_I_dtheta(lt.tau);
  const Vector3d v_i = sat.v_es_e + w_ie.cross(sat.r_es_e);
  const Vector3d w = lt.C_e_I * v_i - (v_ea_e + w_ie.cross(r_ea_e));  // relative inertial velocity

  RangingPrediction p;
  p.range = lt.range;
  p.range_rate = u.dot(w);  // Groves (8.44)
  p.pseudorange = p.range + clock_offset;            // Groves (9.143)
  p.pseudo_range_rate = p.range_rate + clock_drift;  // Groves (9.143)
  p.u_as_e = u;

  // d rho / d r_ea = -u^T / (1 - k), k the slope of the light-time map
  const Vector3d D_r_s = D * sat.r_es_e;
  const double k = kOmegaOverC * u.dot(D_r_s);
  p.d_rho_d_r = -u.transpose() / (1.0 - k);

  // d rho_dot / d r_ea = w^T du/dr + u^T dw/dr (header comment)
  const Matrix3d dp_dr = kOmegaOverC * D_r_s * p.d_rho_d_r - Matrix3d::Identity();  // d (C r_s - r_a) / d r_a
  const Vector3d w_perp = w - u * u.dot(w);                                           // (I - u u^T) w
  const Vector3d D_v_i = D * v_i;
  p.d_rate_d_r = (w_perp.transpose() * dp_dr) / lt.range + kOmegaOverC * u.dot(D_v_i) * p.d_rho_d_r -
                 u.transpose() * Omega_ie_e();
  p.d_rate_d_v = -u.transpose();
  return p;
}

}  // namespace navmc::nav
