// GNSS ranging errors of one receiver: per-satellite pseudo-range and
// pseudo-range-rate measurements from the truth, for the tightly coupled
// filter and the least-squares fix (nav/gnss/least_squares.hpp).
//
// Model (Groves 2013, 2nd ed., sections 9.3 and 9.4; Groves' MATLAB demos
// Initialize_GNSS_biases.m and Generate_GNSS_measurements.m, generalized):
//   rho~_j     = rho_j + e_sis,j + sigma_iono m_I(el_j) n_I,j + sigma_tropo m_T(el_j) n_T,j
//                + mp_j(t) + sigma_code w_j + b_clk(t)
//   rho_dot~_j = rho_dot_j + sigma_rr v_j + d_clk(t)
// rho_j, rho_dot_j: the Sagnac-corrected range and range rate of
//   nav/gnss/ranging.hpp at the true antenna position and velocity.
// e_sis,j = sigma_sis n_S,j; n_S, n_I, n_T ~ N(0, 1) drawn once per satellite
//   pass (when a satellite id appears that was not in the previous call) and
//   kept while it stays in consecutive calls. Groves draws them once per run
//   with the initial elevations; here the zenith delays are kept and mapped
//   with the elevation of each epoch, so the bias follows the satellite.
// Elevation mapping (obliquity) factors, Groves (9.79) and (9.80) as used in
//   Initialize_GNSS_biases.m:
//   m_I(el) = 1 / sqrt(1 - 0.899 cos^2 el),  m_T(el) = 1 / sqrt(1 - 0.998 cos^2 el)
//   (thin-shell obliquity at heights of about 350 km and 6.4 km:
//   0.899 ~ (R / (R + h_I))^2). Both are finite down to el = 0 (3.2 and 22.4);
//   elevations are used as given (Groves clamps them to the mask angle).
// mp_j: code multipath, an optional first-order Gauss-Markov process per
//   satellite (sigma, correlation time T; sigma = 0: off), started from its
//   stationary law N(0, sigma^2) when the satellite appears and propagated
//   with the exact recursion over the actual gap dt since its last epoch:
//   mp(t2) = e^(-dt/T) mp(t1) + sigma sqrt(1 - e^(-2 dt/T)) n. Pseudo-range only.
// w_j, v_j ~ N(0, 1): white code and range-rate tracking noise, every epoch.
// The range rate has no bias terms: d/dt of the mapped constant delays (their
//   change with elevation, below 1 mm/s) is neglected, as in Groves' demos.
// Receiver clock, two states as range: offset b_clk [m], drift d_clk [m/s]:
//   db/dt = d + w_phi,  dd/dt = w_f,  PSDs S_cphi [m^2/s], S_cf [m^2/s^3]
//   (the clock states of Groves' tightly coupled filter, TC_KF_Epoch.m, with
//   clock_phase_PSD and clock_freq_PSD). Exact discretization over dt:
//   [b; d] <- [[1, dt], [0, 1]] [b; d] + q,
//   Q = E[q q^T] = [[S_cphi dt + S_cf dt^3 / 3, S_cf dt^2 / 2], [S_cf dt^2 / 2, S_cf dt]],
//   drawn as q_d = sqrt(S_cf dt) n_f, q_b = (dt / 2) q_d + sqrt(S_cphi dt + S_cf dt^3 / 12) n_phi
//   (the factorization has no subtraction). At t = 0: b ~ N(offset, offset_sigma^2),
//   d ~ N(drift, drift_sigma^2); Groves' demos: b = 10 km, d = 100 m/s, no noise.
//
// Random draws: the receiver takes sub-streams ranging_sub::* of the one
// stream it is given (ids from 16, disjoint from gnss_sub, so the loosely
// coupled GnssReceiver and this model may share stream::gnss_noise). Each
// term has its own sub-stream, so switching one term off (sigma = 0: no
// draws) never shifts the draws of another. Order, fixed:
//   construction: clock_initial: n_offset, n_drift (always both).
//   measure(t):   clock_noise: n_f, n_phi when t > t_last and S_cf + S_cphi > 0;
//                 then for j = 0 .. count-1 in the order of the SatelliteSet:
//                   new pass: sis n_S, iono n_I, tropo n_T (each when its sigma > 0),
//                             multipath initial state (when on);
//                   continuing: multipath step (when on);
//                   code w_j (when sigma_code > 0), range_rate v_j (when sigma_rr > 0).
// A trial's measurements are thus fixed by (seed, trial, stream), the times
// and the sequence of satellite sets.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "nav/gnss/least_squares.hpp"
#include "nav/gnss/ranging.hpp"
#include "nav/gnss/satellite.hpp"
#include "sim/random/rng.hpp"

namespace navmc::sim {

/// Sub-streams of the stream given to RangingReceiver (one per error term).
/// Never renumber; append.
namespace ranging_sub {
inline constexpr std::uint32_t sis = 16;            // signal-in-space bias per pass
inline constexpr std::uint32_t iono = 17;           // zenith ionosphere error per pass
inline constexpr std::uint32_t tropo = 18;          // zenith troposphere error per pass
inline constexpr std::uint32_t code = 19;           // white code tracking noise
inline constexpr std::uint32_t range_rate = 20;     // white range-rate tracking noise
inline constexpr std::uint32_t multipath = 21;      // Gauss-Markov multipath
inline constexpr std::uint32_t clock_initial = 22;  // initial clock offset and drift
inline constexpr std::uint32_t clock_noise = 23;    // clock phase and frequency noise
}  // namespace ranging_sub

/// Satellite ids accepted by RangingReceiver: 0 <= id < kMaxSatelliteId.
inline constexpr int kMaxSatelliteId = 2 * nav::kMaxSatellites;

/// Code multipath as a first-order Gauss-Markov process per satellite.
struct MultipathSpec {
  double sigma = 0.0;             // stationary 1-sigma [m]; 0 = off
  double correlation_time = 0.0;  // [s]; > 0 when sigma > 0
};

/// Receiver clock as range (see the header comment).
struct ReceiverClockSpec {
  double offset = 10000.0;     // mean offset at t = 0 [m] (Groves' demos: rx_clock_offset = 10000)
  double offset_sigma = 0.0;   // 1-sigma of the offset at t = 0 [m]
  double drift = 100.0;        // mean drift at t = 0 [m/s] (Groves' demos: rx_clock_drift = 100)
  double drift_sigma = 0.0;    // 1-sigma of the drift at t = 0 [m/s]
  double phase_psd = 0.0;      // S_cphi [m^2/s] (Groves' demos: none in the truth; his TC filter assumes 1)
  double frequency_psd = 0.0;  // S_cf [m^2/s^3] (Groves' demos: none in the truth; his TC filter assumes 1)
};

/// The ranging errors of a scenario (plain struct, SI). Defaults: Groves'
/// MATLAB demos (GNSS_Demo_1.m, INS_GNSS_Demo_12.m, GNSS_config).
struct RangingErrorSpec {
  double sis_sigma = 1.0;                // signal-in-space error [m] (SIS_err_SD)
  double zenith_iono_sigma = 2.0;        // zenith ionosphere residual [m] (zenith_iono_err_SD)
  double zenith_tropo_sigma = 0.2;       // zenith troposphere residual [m] (zenith_trop_err_SD)
  double code_noise_sigma = 1.0;         // code tracking noise [m] (code_track_err_SD)
  double range_rate_noise_sigma = 0.02;  // range-rate tracking noise [m/s] (rate_track_err_SD)
  MultipathSpec multipath;
  ReceiverClockSpec clock;
};

/// Checks a RangingErrorSpec (finite, non-negative sigmas and PSDs; a
/// correlation time > 0 when multipath is on); throws std::invalid_argument.
void check_ranging_error_spec(const RangingErrorSpec& spec);

/// Ionosphere obliquity factor m_I(el), Groves (9.79); 1 at zenith. el [rad].
double iono_mapping(double elevation);
/// Troposphere obliquity factor m_T(el), Groves (9.80); 1 at zenith. el [rad].
double tropo_mapping(double elevation);

/// The pseudo-range error variance the receiver believes for a satellite at
/// elevation el [rad]: sis^2 + (zenith_iono m_I)^2 + (zenith_tropo m_T)^2 +
/// code^2 + multipath sigma^2 [m^2] (the constant terms counted as if white).
double pseudorange_variance(const RangingErrorSpec& spec, double elevation);
/// The pseudo-range-rate error variance the receiver believes [m^2/s^2].
double pseudo_range_rate_variance(const RangingErrorSpec& spec);

/// Both variances of the first `count` satellites of an epoch, elevations[j]
/// [rad] belonging to satellite j (the weights of a least-squares fix and the
/// R of tight coupling's rows). No heap allocation.
void ranging_variances(const RangingErrorSpec& spec, int count,
                       const std::array<double, nav::kMaxSatellites>& elevations, nav::RangingVariances& out);

/// Covariance Q of the clock's (offset, drift) noise accumulated over dt [s].
Eigen::Matrix2d clock_process_noise(const ReceiverClockSpec& clock, double dt);

/// One trial's ranging receiver. Move-only (it owns random streams).
class RangingReceiver {
 public:
  /// Takes the sub-streams ranging_sub::* of `noise` (no reference is kept)
  /// and draws the clock at t = 0. Throws std::invalid_argument on a bad spec.
  RangingReceiver(const RangingErrorSpec& spec, const Rng& noise);
  RangingReceiver(RangingReceiver&&) noexcept = default;
  RangingReceiver& operator=(RangingReceiver&&) noexcept = default;
  RangingReceiver(const RangingReceiver&) = delete;
  RangingReceiver& operator=(const RangingReceiver&) = delete;

  /// The measurements at time t [s] (t >= 0, non-decreasing between calls)
  /// of the satellites `sats` seen from the true antenna position r_ea_e [m]
  /// and velocity v_ea_e [m/s] (ECEF); elevations[j] [rad] belongs to
  /// sats.sat[j]. Fills out.count = sats.count entries. No heap allocation.
  /// Throws std::out_of_range for an id outside [0, kMaxSatelliteId),
  /// std::invalid_argument for a repeated id, std::logic_error when t goes back.
  void measure(double t, const Eigen::Vector3d& r_ea_e, const Eigen::Vector3d& v_ea_e, const nav::SatelliteSet& sats,
               const std::array<double, nav::kMaxSatellites>& elevations, nav::RangingMeasurements& out);

  /// The receiver clock at the last call (or t = 0): offset [m], drift [m/s].
  double clock_offset() const { return clock_offset_; }
  double clock_drift() const { return clock_drift_; }

 private:
  struct SatelliteErrors {
    std::int64_t last_call = -2;  // index of the last measure call that saw this id (-2: never)
    double t_last = 0.0;          // [s]
    double sis = 0.0;             // [m]
    double n_iono = 0.0;          // zenith ionosphere draw N(0, 1)
    double n_tropo = 0.0;         // zenith troposphere draw N(0, 1)
    double multipath = 0.0;       // [m]
  };
  void propagate_clock(double dt);

  RangingErrorSpec spec_;
  Rng rng_sis_, rng_iono_, rng_tropo_, rng_code_, rng_rate_, rng_mp_, rng_clock_;
  double clock_offset_ = 0.0, clock_drift_ = 0.0;
  double t_last_ = 0.0;
  std::int64_t calls_ = 0;
  std::array<SatelliteErrors, kMaxSatelliteId> sat_{};
};

}  // namespace navmc::sim
