// WGS-84 Earth model: geodetic <-> ECEF, local NED frame, radii of curvature,
// Somigliana surface gravity, Groves' J2 gravity model in ECEF.
// Groves (2013) sections 2.4 and 2.4.7; docs/EQUATIONS.md "ECEF strapdown mechanization".
#pragma once

#include <Eigen/Core>

namespace navmc::nav {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Geodetic latitude L [rad], longitude lambda [rad], ellipsoidal height h [m].
struct Geodetic {
  double latitude = 0.0;   // [rad]
  double longitude = 0.0;  // [rad]
  double height = 0.0;     // [m]
};

/// Groves (2.112): r_eb_e of a geodetic position.
Vector3d geodetic_to_ecef(const Geodetic& p);
/// Exact inverse of geodetic_to_ecef: Bowring's iteration run to convergence
/// (machine precision; valid at the poles, equator, below the surface and in orbit).
Geodetic ecef_to_geodetic(const Vector3d& r_eb_e);

/// Groves (2.150): C_e_n, ECEF to local north-east-down at (L, lambda).
Matrix3d C_e_n(double latitude, double longitude);

/// Meridian radius R_N (Groves 2.105) and transverse radius R_E (2.106).
double meridian_radius(double latitude);
double transverse_radius(double latitude);
/// Geocentric radius of the ellipsoid surface at geodetic latitude L (Groves 2.137).
double geocentric_surface_radius(double latitude);
/// Somigliana normal gravity on the ellipsoid (Groves 2.134).
double somigliana_gravity(double latitude);

/// Gravitational acceleration gamma_ib_e of the J2 model (Groves 2.142).
Vector3d gravitation_ecef(const Vector3d& r_eb_e);
/// Gravity g_b_e = gamma - Omega_ie Omega_ie r (Groves 2.133): what a
/// stationary accelerometer senses with the opposite sign.
Vector3d gravity_ecef(const Vector3d& r_eb_e);
/// Exact Jacobian d g_b_e / d r_eb_e of gravity_ecef (J2 + centrifugal),
/// by central differences of the closed form (step 1 m; relative error < 1e-8).
Matrix3d gravity_gradient_ecef(const Vector3d& r_eb_e);

/// Earth-rate vector and its skew matrix in ECEF.
inline Vector3d omega_ie_e();
Matrix3d Omega_ie_e();

}  // namespace navmc::nav

#include "nav/core/constants.hpp"
namespace navmc::nav {
inline Vector3d omega_ie_e() { return {0.0, 0.0, wgs84::omega_ie}; }
}  // namespace navmc::nav
