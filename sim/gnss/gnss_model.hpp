// GNSS receiver for loosely coupled aiding: position and velocity fixes of
// the antenna at a set rate, with white noise per NED axis, an optional
// correlated position error (first-order Gauss-Markov per NED axis, for
// multipath and atmosphere), outage windows, and a switch to turn GNSS off.
//
// Antenna (Groves 14.3.1 lever arm, l = l_ba^b from the IMU to the antenna):
//   r_ea^e = r_eb^e + C_b^e l
//   v_ea^e = v_eb^e + C_b^e (w_eb^b x l),   w_eb^b = w_ib^b - C_e^b w_ie^e
//   (the same as the lecture's C (w_ib x l) - W_ie C l).
// Errors are drawn in NED at the true antenna position and rotated to ECEF:
//   r~ = r_ea^e + C_n^e (w_r + e_c),   v~ = v_ea^e + C_n^e w_v,
// w_r ~ N(0, diag(position_noise^2)), w_v ~ N(0, diag(velocity_noise^2)),
// e_c(t) the Gauss-Markov state, propagated between fixes with the exact
// recursion over the actual gap (outages included): e_c(t2) = e^(-dt/T) e_c(t1)
// + sigma sqrt(1 - e^(-2 dt/T)) n, dt = t2 - t1; e_c(0) ~ N(0, sigma^2).
//
// Epochs: fixes fall at multiples of the GNSS interval counted in IMU steps.
// The IMU rate must be an integer multiple of the GNSS rate (within 1e-9
// relative; gnss_steps_per_fix() throws otherwise); step 0 (t = 0) is an
// epoch. Outage windows are half-open, [start, start + duration).
//
// Random draws: the receiver takes three sub-streams of the stream it is given
// (gnss_sub::position, velocity, correlated), 3 normals per fix each (N, E, D);
// velocity draws only when fixes carry velocity, correlated draws only when
// its sigma is non-zero, so neither switch shifts the position noise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nav/ins/mechanization.hpp"
#include "sim/gnss/constellation.hpp"
#include "sim/gnss/ranging_errors.hpp"
#include "sim/gnss/visibility.hpp"
#include "sim/random/rng.hpp"

namespace navmc::sim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct GnssOutage {
  double start = 0.0;     // [s] from the start of the run
  double duration = 0.0;  // [s]
};

struct CorrelatedPositionError {
  Vector3d sigma = Vector3d::Zero();  // stationary 1-sigma, NED [m]
  double correlation_time = 0.0;      // [s]; > 0 when any sigma > 0
};

/// What the receiver hands the filter (gnss.solution).
enum class GnssSolution {
  fix,            // an abstract position/velocity fix with the NED noise below (default)
  least_squares,  // the receiver's own least-squares fix from the visible satellites
                  // (sim/gnss/satellite_receiver.hpp), with its covariance (H^T W H)^-1
};

/// The GNSS receiver of a scenario (plain struct, SI).
struct GnssSpec {
  GnssSolution solution = GnssSolution::fix;
  // Satellites (solution least_squares): constellation, visibility and the
  // per-satellite ranging errors (defaults: Groves' demos, ranging_errors.hpp).
  Constellation constellation = nominal_constellation();
  VisibilitySpec visibility;
  RangingErrorSpec ranging;
  double pdop_mask = 25.0;  // no least-squares fix above this PDOP [-] (u-blox's default mask)
  bool uses_satellites() const { return solution == GnssSolution::least_squares; }
  bool enabled = true;                         // false: no fixes at all (free inertial)
  double rate_hz = 1.0;                        // fix rate [Hz]
  Vector3d position_noise = Vector3d::Zero();  // white position noise, 1-sigma N, E, D [m]
  Vector3d velocity_noise = Vector3d::Zero();  // white velocity noise, 1-sigma N, E, D [m/s]
  bool velocity = true;                        // fixes carry velocity
  Vector3d lever_arm_b = Vector3d::Zero();     // IMU to antenna, body axes [m]
  CorrelatedPositionError correlated_position_error;
  std::vector<GnssOutage> outages;             // no fixes inside [start, start + duration)

  /// True when t [s] is inside an outage window (half-open; boundaries are
  /// compared with 1 ns slack so that t = k dt lands on the intended side).
  bool in_outage(double t) const;
};

/// Checks a GnssSpec (positive rate, non-negative sigmas, correlation time
/// where needed, outage durations > 0); throws std::invalid_argument.
void check_gnss_spec(const GnssSpec& spec);

/// IMU steps between fixes: imu_rate / gnss_rate, which must be an integer
/// (within 1e-9 relative) and >= 1; throws std::invalid_argument otherwise.
std::int64_t gnss_steps_per_fix(const GnssSpec& spec, double imu_rate_hz);
/// True when IMU step k (t = k / imu_rate) is a fix epoch: GNSS enabled,
/// k a multiple of steps_per_fix, and t outside every outage.
bool is_fix_epoch(const GnssSpec& spec, std::int64_t imu_step, std::int64_t steps_per_fix, double imu_rate_hz);

/// One fix.
struct GnssFix {
  double time = 0.0;                          // [s]
  Vector3d r_ea_e = Vector3d::Zero();         // antenna position, ECEF [m]
  Vector3d v_ea_e = Vector3d::Zero();         // antenna velocity, ECEF [m/s] (zero when !has_velocity)
  Matrix3d R_position_e = Matrix3d::Zero();   // position error covariance, ECEF [m^2] (white + correlated)
  Matrix3d R_velocity_e = Matrix3d::Zero();   // velocity error covariance, ECEF [m^2/s^2]
  bool has_velocity = true;
};

/// Antenna position and velocity of the truth (exact; see header comment).
Vector3d antenna_position(const nav::NavState& truth, const Vector3d& l_ba_b);
Vector3d antenna_velocity(const nav::NavState& truth, const Vector3d& w_ib_b, const Vector3d& l_ba_b);

/// One trial's receiver. Move-only (it owns random streams).
class GnssReceiver {
 public:
  /// Takes three sub-streams of `noise` (no reference is kept).
  GnssReceiver(const GnssSpec& spec, const Rng& noise);
  GnssReceiver(GnssReceiver&&) noexcept = default;
  GnssReceiver& operator=(GnssReceiver&&) noexcept = default;
  GnssReceiver(const GnssReceiver&) = delete;
  GnssReceiver& operator=(const GnssReceiver&) = delete;

  /// The fix at time t [s] (non-decreasing between calls) of the truth state
  /// (IMU position, velocity, attitude) and true angular rate w_ib_b [rad/s].
  /// Does not check epochs or outages (see is_fix_epoch / GnssSpec::in_outage).
  GnssFix measure(double t, const nav::NavState& truth, const Vector3d& w_ib_b);

  /// The correlated position error (NED) at the last fix (or t = 0) [m].
  const Vector3d& correlated_error_ned() const { return e_c_; }

 private:
  GnssSpec spec_;
  Rng rng_pos_, rng_vel_, rng_corr_;
  bool corr_on_;
  Vector3d e_c_ = Vector3d::Zero();
  double t_last_ = 0.0;
  Vector3d var_pos_, var_vel_;  // NED variances (white + correlated stationary; white)
};

}  // namespace navmc::sim
