// Satellite geometry seen from an antenna: line of sight, elevation and
// azimuth, and the dilution of precision (DOP) of a set of satellites.
// Groves (2013, 2nd ed.) equation numbers; frames: a = antenna,
// s = satellite, e = ECEF, n = local NED at the antenna's geodetic position.
//
// Line of sight (Groves 8.41), resolved in NED with (8.39):
//   u_as_e = (r_es_e - r_ea_e) / |r_es_e - r_ea_e|,   u_as_n = C_e_n u_as_e
// Elevation and azimuth (Groves 8.57):
//   theta = -asin(u_as_n,D),   psi = atan2(u_as_n,E, u_as_n,N)
// here psi is returned in [0, 2 pi) (0 = north, pi/2 = east).
//
// DOP (Groves 9.89-9.91): with the measurement matrix rows, one per satellite,
//   H_G^n row j = [-u_N, -u_E, -u_D, 1]
// and Q = (H^T H)^-1 (position N, E, D, then receiver clock):
//   GDOP = sqrt(tr Q),  PDOP = sqrt(Q_NN + Q_EE + Q_DD),
//   HDOP = sqrt(Q_NN + Q_EE),  VDOP = sqrt(Q_DD),  TDOP = sqrt(Q_tt).
// H^T H is accumulated directly as a sum of 4x4 outer products, so any count
// 4..kMaxSatellites is handled without heap allocation. Fewer than 4
// satellites, or a geometry whose H^T H is singular (condition number above
// kDopMaxCondition, e.g. every satellite at one elevation), give all-NaN DOPs.
#pragma once

#include <Eigen/Core>
#include <span>

#include "nav/gnss/satellite.hpp"

namespace navmc::nav {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// H^T H with a larger ratio of largest to smallest eigenvalue is singular for dop().
inline constexpr double kDopMaxCondition = 1e12;

/// Groves (8.41): unit vector from the antenna to the satellite, ECEF.
/// Throws std::invalid_argument when the two positions coincide.
Vector3d line_of_sight(const Vector3d& r_ea_e, const Vector3d& r_es_e);

/// Elevation and azimuth of a satellite [rad].
struct ElevationAzimuth {
  double elevation = 0.0;  // [rad], -pi/2..pi/2, positive above the local horizontal
  double azimuth = 0.0;    // [rad], 0..2 pi, clockwise from north
};

/// Groves (8.57) of a line-of-sight unit vector resolved in NED.
ElevationAzimuth elevation_azimuth_ned(const Vector3d& u_as_n);
/// Elevation and azimuth of the satellite at r_es_e seen from the antenna at
/// r_ea_e (NED at the antenna's geodetic latitude and longitude).
ElevationAzimuth elevation_azimuth(const Vector3d& r_ea_e, const Vector3d& r_es_e);

/// Dilutions of precision [-]; all NaN when undefined (see header comment).
struct Dop {
  double gdop = 0.0;
  double pdop = 0.0;
  double hdop = 0.0;
  double vdop = 0.0;
  double tdop = 0.0;
};

/// Groves (9.89)-(9.91) from line-of-sight unit vectors resolved in NED.
Dop dop_ned(std::span<const Vector3d> u_as_n);
/// DOP of the first sats.count satellites seen from the antenna at r_ea_e.
Dop dop(const Vector3d& r_ea_e, const SatelliteSet& sats);

}  // namespace navmc::nav
