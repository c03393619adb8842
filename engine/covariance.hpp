// Linear covariance analysis of a scenario's filter (issue 18): in one
// deterministic run, with no random draws,
//   * the filter's own covariance P, as a trial's filter computes it;
//   * the TRUE covariance of that filter's errors, which may be mismatched:
//     joint propagation of the truth model's error state and of the filter's
//     estimate about the reference trajectory (Maybeck, Stochastic Models,
//     Estimation and Control, vol. 1, ch. 6; Gelb, Applied Optimal Estimation,
//     ch. 7), with the gains of the filter;
//   * the contribution of each error source of the scenario to the true
//     covariance. The system is linear in the sources and the sources are
//     independent, so their covariances add up to the total (tested).
//
// The augmented state y (n = 42 + N for an N-state filter), errors in the
// filter's conventions (nav/ins/error_state.hpp: "estimated minus true" for
// the navigation errors, residual sensor states):
//   y = [ dn (9): error of the INS (closed loop: the corrected INS),
//         s  (39): the truth's sensor errors, in the 48-state layout
//                  (state_layout(g_sensitivity, gauss_markov)): turn-on + bias
//                  random walk, scale factors, cross-couplings, G_g, and the
//                  bias instability as Gauss-Markov states,
//         c  (3): the GNSS correlated position error (NED, Gauss-Markov),
//         v  (3, land-vehicle filters): odometer scale factor, mounting pitch, yaw,
//         k  (2, tight coupling): the truth's receiver clock offset and drift,
//            stored as the filter's initial clock estimate propagated
//            (c^0 + d^0 t) minus the truth, so that the filter's clock error
//            c^ - c is k - (its applied clock in a), as for a sensor state,
//         a  (N - 9): the filter's applied sensor estimate,
//         p  (gnss.solution: least_squares): per satellite of the constellation,
//            one state per ranging term that is on: signal in space, zenith
//            ionosphere, zenith troposphere (constant over a pass) and code
//            multipath (Gauss-Markov), restarted uncorrelated with the rest
//            of y when the satellite starts a pass (absent from the previous
//            epoch), as sim::RangingReceiver draws them ]
// The INS feels the residual s - G a (G puts each filter sensor state on the
// truth state of the same term; a filter without Gauss-Markov states has its
// bias state on the truth's turn-on bias, and the truth's Gauss-Markov part is
// felt unestimated). Per covariance block of T seconds:
//   dn' = Fnn dn + Fns_t (s - G a),  s' = Fss_t s + w_s,  c' = -c / tau_c + w_c,
//   a' = Fss_f a   (the applied Gauss-Markov estimate decays with the filter's
//                   tau, nav::propagate_applied_estimate),
// discretized as the filter discretizes (trapezoidal or first order, the same
// blocks and boundaries). At a GNSS fix with the filter's gain K:
//   z = H_t [dn; s - G a] + C_n_e c + v,   dn -= K_n z,   a += K_s z,
// with H_t the measurement matrix of the 48-state truth layout. A
// least-squares receiver's fix (gnss.solution: least_squares) has no c: its
// error is the epoch's sensitivity G = (H^T W H)^-1 H^T W at the true
// antenna (nav::least_squares_sensitivity) applied to each visible
// satellite's range error d_rho_j = p_sis + m_I(el) p_iono + m_T(el) p_tropo
// + p_mp + code noise, and the velocity, solved at that position, moves by
// G_v D G d_rho as well (D: d rho_dot / d r); the range-rate noise enters
// through G_v. The receiver clock is common to every satellite and goes into
// the fix's clock alone. The filter's R is the receiver's (H^T W H)^-1.
// No fix below 4 satellites or above gnss.pdop_mask.
// Tight coupling (filter.integration: tightly_coupled) takes the filter's
// own scalar rows (InsGnssFilter::RowObserver), each satellite's pseudo-range
// then its range rate, linearized at the INS of the epoch:
//   z_rho = d_rho/d_r H_r [dn; s - G a] - (k_0 - a_clk) + sum of its pass terms + code noise,
//   z_rate = (d_rate/d_v H_v + d_rate/d_r H_r) [dn; s - G a] - (k_1 - a_drift) + range-rate noise,
// each with its gain, as the sequential update with one feedback after the
// last row is to first order. The clocks (k and a_clk) move as the filter's
// do, offset += T drift, and the truth's takes the exact discrete noise of its
// PSDs (sim::clock_process_noise): the source gnss.receiver_clock, with its
// initial offset and drift sigma. An epoch with no satellite is no update. The error of
// each recorded quantity is a fixed combination of y (position: C_n_e dn;
// accelerometer bias: (a_b + a_gm) - (s_b + s_gm); ...).
//
// The reference trajectory is the filter's own INS, mechanized from the exact
// increments and fed the exact fixes, so that a matched filter's true and own
// covariance agree to rounding (tested to 1e-9). Open and closed loop are the
// same linear system about it (an open-loop filter's estimate propagates with
// the same Phi the closed-loop INS error does), so both use this form; they
// differ in a Monte-Carlo run only where an open-loop INS drifts far enough
// for F and H evaluated on it to differ (docs/COVARIANCE.md).
// Every fix is taken: the analysis has no innovation gate.
//
// Fixed parts of the scenario's terms (`value`) give a deterministic error,
// propagated as the mean; the covariance and the budget are about it.
// Quantization enters as its white-noise equivalent q^2 / 12 per sample.
#pragma once

#include <array>
#include <atomic>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/error_groups.hpp"
#include "engine/scenario.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::engine {

/// One recorded quantity (an error group of the filter's layout).
struct CovarianceQuantity {
  ErrorGroup group;
  Eigen::MatrixXd true_sigma;    // K x m: true 1-sigma about the mean, per component
  Eigen::MatrixXd filter_sigma;  // K x m: the filter's own 1-sigma
  Eigen::MatrixXd mean;          // K x m: deterministic error from the terms' fixed values
  std::vector<Eigen::MatrixXd> budget;  // per source (CovarianceResult::sources): K x m variance
};

struct CovarianceResult {
  std::vector<double> time;                  // K output epochs [s]
  std::vector<std::string> sources;          // scenario key paths, in budget order
  std::vector<CovarianceQuantity> quantities;
  std::array<Eigen::VectorXd, 3> expected_nees;  // position, velocity, attitude (K): trace(P_f^-1 E[e e^T])
  int updates = 0;                           // GNSS fixes taken
  int state_size = 0;                        // N of the filter
  bool interrupted = false;                  // stopped by the flag: the result is incomplete
  const CovarianceQuantity* find(ErrorGroup g) const;
};

struct CovarianceOptions {
  bool budget = true;  // false: only the total true covariance (one propagation instead of one per source)
};

/// The scenario's error sources (non-zero terms), named by their key paths:
/// initial_errors.{attitude,velocity,position}, imu.{accel,gyro}.{bias,
/// bias_instability, random_walk, noise, quantization, scale_factor,
/// cross_coupling}, imu.gyro.g_sensitivity, gnss.{position_noise,
/// velocity_noise (when the filter fuses velocity), correlated_position_error}
/// or, for a least-squares receiver, gnss.{signal_in_space, ionosphere,
/// troposphere, multipath, code_noise, range_rate_noise}, and
/// gnss.receiver_clock with tight coupling; vehicle.* with
/// land-vehicle aiding.
std::vector<std::string> error_sources(const Scenario& s);

/// Throws std::invalid_argument when the analysis cannot treat the scenario's
/// filter (van_loan discretization: use trapezoidal; the IMU stationarity
/// detector).
void check_covariance_scenario(const Scenario& s);

/// The covariance analysis of the scenario over its truth (one thread). A set
/// *stop ends it within 256 IMU steps (result.interrupted).
CovarianceResult covariance_analysis(const Scenario& s, const sim::Truth& truth, const CovarianceOptions& o = {},
                                     const std::atomic<bool>* stop = nullptr);

}  // namespace navmc::engine
