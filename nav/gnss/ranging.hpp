// Pseudo-range and pseudo-range-rate model of one satellite: the geometric
// range with the Sagnac correction, the range rate, the line of sight, the
// predicted measurements and their Jacobians. Groves (2013) 2nd ed. sections
// 8.5.3 and 9.4.1; the same formulas as Groves' MATLAB functions
// Generate_GNSS_measurements.m and GNSS_LS_position_velocity.m.
//
// Notation: s = satellite, a = antenna, e = ECEF, I = the ECI frame that
// coincides with ECEF at the time of signal arrival. r_es_e, v_es_e are the
// satellite's position and velocity at the time of transmission (the
// constellation gives them; simulator and receiver use the same ones).
//
// Range with the Sagnac correction, Groves (8.34)-(8.36): during the transit
// time tau = rho / c the Earth turns by theta = w_ie tau, so the satellite's
// ECEF position at transmission, resolved in the ECEF axes of arrival, is
// C_e_I(theta) r_es_e with
//   C_e_I = [[cos theta, sin theta, 0], [-sin theta, cos theta, 0], [0, 0, 1]]
// ((8.36) is its first-order form [[1, theta, 0], [-theta, 1, 0], [0, 0, 1]];
// the exact rotation is used here: the first-order matrix stretches r_es_e
// by theta^2 / 2 = 1.3e-11, 0.3 mm at GPS radius). The range solves the
// light-time equation
//   rho = | C_e_I(w_ie rho / c) r_es_e - r_ea_e |                       (8.35)
// by fixed-point iteration from rho_0 = |r_es_e - r_ea_e|. The map's slope is
// k = (w_ie / c) u^T C_e_I'(theta) r_es_e ~ (Sagnac correction) / rho < 3e-6,
// so kSagnacIterations = 3 steps leave 40 m * k^3 < 1e-15 m: the result is
// the fixed point to rounding. To first order the correction is
//   rho - rho_0 = (w_ie / c) (x_es y_ea - y_es x_ea)                   (8.36)
// at most about 40 m for a terrestrial user.
// Line of sight (8.41), antenna to satellite, unit:
//   u_as_e = (C_e_I r_es_e - r_ea_e) / rho
// Range rate (8.44), the projection of the inertial velocities (both resolved
// in the I frame of arrival):
//   rho_dot = u_as_e^T [ C_e_I (v_es_e + Omega_ie r_es_e) - (v_ea_e + Omega_ie r_ea_e) ]
// (as Groves' demos compute it; its Omega_ie terms sum to zero, because
// C_e_I commutes with Omega_ie and u^T Omega_ie u = 0, so it equals
// u^T (C_e_I v_es_e - v_ea_e); it differs from the time derivative of (8.35)
// by the factor 1 - k, below 3e-6 relative).
// Predicted measurements, Groves (9.143) (least squares) and (9.165) (tightly
// coupled filter): pseudo-range = rho + clock offset [m],
// pseudo-range rate = rho_dot + clock drift [m/s] (the receiver clock
// expressed as range, as in Groves' demos).
//
// Jacobians (exact derivatives of the functions above, not approximations):
//   d rho / d r_ea_e     = -u^T / (1 - k)            (9.144 has -u^T: the
//                          factor 1 / (1 - k) differs from 1 by < 3e-6)
//   d rho / d clock      = 1
//   d rho_dot / d v_ea_e = -u^T,   d rho_dot / d drift = 1
//   d rho_dot / d r_ea_e = w^T (I - u u^T) / rho * (C_e_I' r_es_e (w_ie / c) d_rho - I)
//                          + u^T (C_e_I' v_i (w_ie / c) d_rho - Omega_ie)
// with w = C_e_I v_i - (v_ea_e + Omega_ie r_ea_e), v_i = v_es_e + Omega_ie r_es_e,
// d_rho = d rho / d r_ea_e, C_e_I' = d C_e_I / d theta. Its size is
// |w_perp| / rho + w_ie ~ 3e-4 1/s (2e-4 from the line of sight turning, the
// rest Earth rate); Groves neglects it in (9.144) and in his least squares,
// which does not change the fix, because the velocity solve uses the
// converged position. The range rate's own dependence on the transit time
// (d theta / dt, the 1 - rho_dot / c factor of the transmission-time
// derivative) is not modelled: it is the same in the simulator and the
// receiver, which both use this file.
//
// Everything here is pure and allocation-free (fixed-size Eigen).
#pragma once

#include <Eigen/Core>
#include <array>

#include "nav/core/constants.hpp"
#include "nav/gnss/satellite.hpp"

namespace navmc::nav {

/// Speed of light in vacuum [m/s]: exact by the SI definition of the metre;
/// the value of Groves' MATLAB demos (c = 299792458). Not in constants.hpp.
inline constexpr double kSpeedOfLight = 299792458.0;
/// Fixed-point steps of the light-time equation (see the header comment).
inline constexpr int kSagnacIterations = 3;

/// Rotation from ECEF at transmission to ECEF (= I) at arrival, transit time
/// tau [s]: exact form of Groves (8.36), angle w_ie tau about z.
Eigen::Matrix3d C_e_I(double tau);

/// Geometric range and line of sight of one satellite.
struct GeometricRange {
  double range = 0.0;                            // rho, Sagnac-corrected (8.35) [m]
  Eigen::Vector3d u_as_e = Eigen::Vector3d::Zero();  // line of sight (8.41), unit [-]
  double sagnac_slope = 0.0;                     // k = d f / d rho of the light-time map [-]
};

/// Range (8.35) solved for the transit time, with the line of sight.
GeometricRange geometric_range(const Eigen::Vector3d& r_es_e, const Eigen::Vector3d& r_ea_e);

/// Range rate (8.44) [m/s] of the satellite at an antenna position and velocity.
double range_rate(const SatelliteState& sat, const Eigen::Vector3d& r_ea_e, const Eigen::Vector3d& v_ea_e);

/// Predicted pseudo-range and pseudo-range rate of one satellite, with their
/// Jacobians (rows) with respect to the antenna position and velocity (ECEF)
/// and the receiver clock offset [m] and drift [m/s].
struct RangingPrediction {
  double range = 0.0;              // geometric range rho [m]
  double range_rate = 0.0;         // geometric range rate rho_dot [m/s]
  double pseudorange = 0.0;        // rho + clock offset [m]
  double pseudo_range_rate = 0.0;  // rho_dot + clock drift [m/s]
  Eigen::Vector3d u_as_e = Eigen::Vector3d::Zero();          // line of sight, unit [-]
  Eigen::RowVector3d d_rho_d_r = Eigen::RowVector3d::Zero();   // d pseudo-range / d r_ea_e [-]
  Eigen::RowVector3d d_rate_d_r = Eigen::RowVector3d::Zero();  // d pseudo-range rate / d r_ea_e [1/s]
  Eigen::RowVector3d d_rate_d_v = Eigen::RowVector3d::Zero();  // d pseudo-range rate / d v_ea_e [-]
  static constexpr double d_rho_d_clock = 1.0;   // d pseudo-range / d clock offset [-]
  static constexpr double d_rate_d_drift = 1.0;  // d pseudo-range rate / d clock drift [-]
};

/// The prediction of one satellite (see the header comment for the model).
RangingPrediction predict_ranging(const SatelliteState& sat, const Eigen::Vector3d& r_ea_e,
                                  const Eigen::Vector3d& v_ea_e, double clock_offset, double clock_drift);

/// Pseudo-ranges [m] and pseudo-range rates [m/s] of one epoch; entry j
/// belongs to satellite j of the epoch's SatelliteSet (the first `count`
/// entries are valid).
struct RangingMeasurements {
  int count = 0;
  std::array<double, kMaxSatellites> pseudorange{};        // [m]
  std::array<double, kMaxSatellites> pseudo_range_rate{};  // [m/s]
};

}  // namespace navmc::nav
