// The receiver's single-epoch fix: weighted, iterated least squares
// (Gauss-Newton) of the antenna position and clock offset from >= 4
// pseudo-ranges, then of the velocity and clock drift from the pseudo-range
// rates at that position. Groves (2013) 2nd ed. section 9.4.1; the structure
// of Groves' GNSS_LS_position_velocity.m (which is unweighted).
//
// Position and clock offset, x = (r_ea_e, dt_rho) [m]:
//   z_j = rho~_j - rho^_j(x^),   H_j = [d rho_j / d r_ea_e, 1]        (9.143), (9.144)
//   x^ += (H^T W H)^-1 H^T W z,  W = diag(1 / sigma_rho_j^2)          (9.35) weighted
// repeated until |dx| < tolerance (Groves' demo: 1e-4 m), with predictions
// and H from ranging.hpp (Sagnac-corrected range, exact Jacobian). The
// problem is well conditioned from any start inside the Earth, so the centre
// of the Earth, with clock offset 0, is a valid initial guess (Groves'
// GNSS_config.init_est_r_ea_e = [0;0;0]); from there a terrestrial fix takes
// 5-7 iterations.
// Velocity and clock drift, y = (v_ea_e, dt_rho_dot) [m/s]: the range-rate
// model (8.44) is linear in y at fixed position, so one step from the guess is
// the exact weighted least-squares solution (Groves' loop stops after its
// first correction for the same reason):
//   y^ = y_0 + (H_v^T W_v H_v)^-1 H_v^T W_v (rho_dot~ - rho_dot^(y_0)),
//   H_v,j = [-u_j^T, 1],  W_v = diag(1 / sigma_rr_j^2).
// Covariances: P = (H^T W H)^-1 at the solution, the error covariance of
// the estimate when W^-1 is the measurement error covariance (white errors;
// correlated errors such as the satellite biases are not in it).
//
// No heap allocation: the 4 x 4 normal equations are accumulated satellite by
// satellite and solved with LLT. Fewer than 4 usable satellites, a singular
// geometry, or no convergence within max_iterations: converged = false.
#pragma once

#include <Eigen/Core>
#include <array>

#include "nav/gnss/ranging.hpp"
#include "nav/gnss/satellite.hpp"

namespace navmc::nav {

/// The receiver's measurement variances per satellite (entry j belongs to
/// satellite j of the SatelliteSet), for the weights W = diag(1 / variance).
struct RangingVariances {
  std::array<double, kMaxSatellites> pseudorange{};        // sigma_rho_j^2 [m^2], > 0
  std::array<double, kMaxSatellites> pseudo_range_rate{};  // sigma_rr_j^2 [m^2/s^2], > 0
};

/// Initial guess: a previous fix, or the Earth's centre with a zero clock.
struct LeastSquaresGuess {
  Eigen::Vector3d r_ea_e = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d v_ea_e = Eigen::Vector3d::Zero();  // [m/s]
  double clock_offset = 0.0;                         // [m]
  double clock_drift = 0.0;                          // [m/s]
};

struct LeastSquaresOptions {
  int max_iterations = 20;   // Gauss-Newton steps of the position solve
  double tolerance = 1e-4;   // stop when |dx| of (r, clock offset) < tolerance [m] (Groves' demo)
};

/// One epoch's fix.
struct LeastSquaresFix {
  Eigen::Vector3d r_ea_e = Eigen::Vector3d::Zero();  // antenna position, ECEF [m]
  Eigen::Vector3d v_ea_e = Eigen::Vector3d::Zero();  // antenna velocity, ECEF [m/s]
  double clock_offset = 0.0;                         // receiver clock offset as range [m]
  double clock_drift = 0.0;                          // receiver clock drift as range rate [m/s]
  Eigen::Matrix4d P_position_clock = Eigen::Matrix4d::Zero();  // (H^T W H)^-1 of (r, offset) [m^2]
  Eigen::Matrix4d P_velocity_drift = Eigen::Matrix4d::Zero();  // (H^T W H)^-1 of (v, drift) [m^2/s^2]
  int iterations = 0;      // position Gauss-Newton steps taken
  bool converged = false;  // false: no fix (too few satellites, singular geometry, no convergence)
  int satellites = 0;      // satellites used
};

/// How the errors of each satellite's measurements move a fix: the rows of
/// (H^T W H)^-1 H^T W at a position, Groves (9.35) weighted, linearized. A
/// pseudo-range error vector d_rho moves the solution (r_ea_e, clock offset)
/// by position_clock * d_rho; a range-rate error vector d_rate moves (v_ea_e,
/// clock drift) by velocity_drift * d_rate. The velocity is solved at the
/// position fix, whose error dr moves each predicted range rate by
/// d rho_dot_j / d r dr (the line of sight turns): (v_ea_e, drift) moves by
/// velocity_drift_per_position * dr as well. A common error of every
/// satellite (the receiver clock) goes into the clock alone: H's clock column
/// is 1, so position_clock times the all-ones vector is (0, 0, 0, 1).
/// Columns beyond the satellite count are zero. The covariances are those of
/// the fix.
struct LeastSquaresSensitivity {
  Eigen::Matrix<double, 4, kMaxSatellites> position_clock = Eigen::Matrix<double, 4, kMaxSatellites>::Zero();
  Eigen::Matrix<double, 4, kMaxSatellites> velocity_drift = Eigen::Matrix<double, 4, kMaxSatellites>::Zero();
  Eigen::Matrix<double, 4, 3> velocity_drift_per_position = Eigen::Matrix<double, 4, 3>::Zero();  // [1/s]
  Eigen::Matrix4d P_position_clock = Eigen::Matrix4d::Zero();  // (H^T W H)^-1 [m^2]
  Eigen::Matrix4d P_velocity_drift = Eigen::Matrix4d::Zero();  // (H_v^T W_v H_v)^-1 [m^2/s^2]
  bool valid = false;  // false: fewer than 4 satellites or a singular geometry
};

/// The sensitivity of the fix of `satellites` at the antenna position r_ea_e
/// [m] and velocity v_ea_e [m/s] with the weights of `variances`. No heap
/// allocation.
LeastSquaresSensitivity least_squares_sensitivity(const SatelliteSet& satellites, const Eigen::Vector3d& r_ea_e,
                                                  const Eigen::Vector3d& v_ea_e, const RangingVariances& variances);

/// The fix from the first `satellites.count` satellites (count must equal
/// measurements.count; variances > 0). Without convergence the position,
/// velocity and clock are those of the last iterate (or the guess) and the
/// covariances are zero.
LeastSquaresFix least_squares_fix(const SatelliteSet& satellites, const RangingMeasurements& measurements,
                                  const RangingVariances& variances, const LeastSquaresGuess& guess = {},
                                  const LeastSquaresOptions& options = {});

}  // namespace navmc::nav
