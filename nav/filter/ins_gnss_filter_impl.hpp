// Definitions of InsGnssFilter<N>, included only by the per-capacity
// instantiation units that nav/CMakeLists.txt generates (one capacity each,
// so that they compile in parallel); the interface is
// nav/filter/ins_gnss_filter.hpp, whose extern templates name the sizes.
#pragma once

#include "nav/filter/ins_gnss_filter.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/aiding/land_vehicle.hpp"
#include "nav/core/rotation.hpp"
#include "nav/gnss/loosely_coupled.hpp"
#include "nav/gnss/tightly_coupled.hpp"

namespace navmc::nav {

namespace detail {

inline bool finite_state(const NavState& s) {
  return s.r_eb_e.allFinite() && s.v_eb_e.allFinite() && s.C_b_e.allFinite();
}

template <class Mat>
bool symmetric(const Mat& P, double rel_tol) {
  const double scale = P.cwiseAbs().maxCoeff();
  return (P - P.transpose()).cwiseAbs().maxCoeff() <= rel_tol * scale;
}

}  // namespace detail

template <int N>
InsGnssFilter<N>::InsGnssFilter(const FilterConfig& config, const NavState& initial_ins, const Covariance& P0,
                                const ImuErrorEstimate& initial_sensor_estimate)
    : config_(config), layout_(state_layout(config)), ins_(initial_ins), P_(P0), applied_(initial_sensor_estimate),
      clock_offset_(config.clock_offset), clock_drift_(config.clock_drift), C_b_v_(config.C_b_v),
      odometer_scale_factor_(config.odometer_scale_factor) {
  if (layout_.size > N)
    throw std::invalid_argument("FilterConfig: its states, bias model and consider list make " +
                                std::to_string(layout_.size) + " states but the filter's capacity is " +
                                std::to_string(N));
  require_fits(layout_, N, "InsGnssFilter");
  if (config.consider & estimated_terms(config.states))
    throw std::invalid_argument("FilterConfig.consider lists a term that FilterConfig.states estimates");
  if (config.discretization == Discretization::van_loan && N > 33)
    throw std::invalid_argument("FilterConfig: van_loan discretization is available up to 33 states (the filter has " +
                                std::to_string(N) + ")");
  if (config.covariance_interval < 1) throw std::invalid_argument("FilterConfig.covariance_interval must be >= 1");
  if (layout_.clk >= 0 && layout_.considered() > 0)
    throw std::invalid_argument("FilterConfig: tight coupling takes no consider states");
  if (!(config.clock_phase_psd >= 0.0) || !(config.clock_frequency_psd >= 0.0) || !std::isfinite(config.clock_offset) ||
      !std::isfinite(config.clock_drift))
    throw std::invalid_argument("FilterConfig: the clock PSDs must be >= 0 and the clock estimate finite");
  if (!(config.gate_threshold >= 0.0)) throw std::invalid_argument("FilterConfig.gate_threshold must be >= 0");
  if (!config.lever_arm_b.allFinite()) throw std::invalid_argument("FilterConfig.lever_arm_b must be finite");
  if (layout_.veh >= 0 && layout_.clk >= 0)
    throw std::invalid_argument("FilterConfig: land-vehicle states with tight coupling are not offered");
  if (!config.odometer_lever_arm_b.allFinite() || !std::isfinite(config.odometer_scale_factor) ||
      !config.C_b_v.allFinite() || !(config.C_b_v.transpose() * config.C_b_v).isIdentity(1e-9))
    throw std::invalid_argument(
        "FilterConfig: the odometer lever arm and scale factor must be finite and C_b_v a rotation");
  validate(config.imu);
  if (!detail::finite_state(initial_ins)) throw std::invalid_argument("InsGnssFilter: initial INS state is not finite");
  if (!P0.allFinite() || !detail::symmetric(P0, 1e-12))
    throw std::invalid_argument("InsGnssFilter: P0 must be finite and symmetric");
  P_ = P0.template selfadjointView<Eigen::Upper>();
  // The padding states [size, N) (error_state.hpp, capacities): P = I, decoupled.
  const int n = layout_.size;
  if (n < N) {
    P_.rightCols(N - n).setZero();
    P_.bottomRows(N - n).setZero();
    P_.bottomRightCorner(N - n, N - n).setIdentity();
  }
  Covariance L;
  if (!cholesky<N>(P_, L)) throw std::invalid_argument("InsGnssFilter: P0 must be positive definite");
  refresh_sensor_correction();
  block_.reset();
}

template <int N>
void InsGnssFilter<N>::refresh_sensor_correction() {
  A_a_ = sensor_correction_matrix(applied_.M_a);
  A_g_ = sensor_correction_matrix(applied_.M_g);
}

template <int N>
void InsGnssFilter<N>::propagate(const ImuIncrement& measured, double dt) {
  const ImuIncrement c = correct_increment(measured, applied_.accel_bias(), applied_.gyro_bias(), A_a_, A_g_, dt,
                                           layout_.gg >= 0 && layout_.gg < layout_.estimated ? &applied_.G_g : nullptr);
  const Matrix3d C_b_e_old = ins_.C_b_e;
  const bool orthonormalize = ++steps_since_orthonormal_ >= kOrthonormalizeInterval;
  if (orthonormalize) steps_since_orthonormal_ = 0;
  ins_ = mechanize(ins_, c, dt, orthonormalize);
  last_dt_ = dt;
  const double inv_dt = 1.0 / dt;
  w_ib_b_ = c.dtheta_ib_b * inv_dt;
  f_ib_b_ = c.dv_ib_b * inv_dt;
  block_.add(C_b_e_old, ins_.C_b_e, f_ib_b_, w_ib_b_, dt);
  if (block_.steps() >= config_.covariance_interval) flush_covariance();
}

template <int N>
void InsGnssFilter<N>::flush_covariance() {
  if (block_.steps() == 0) return;
  const double T = block_.time();
  const DynamicsAverages avg = block_.mean(ins_.r_eb_e, A_a_, A_g_, applied_.G_g);
  const ErrorDynamicsBlocks<N> F = error_dynamics_blocks<N>(avg, config_.imu, config_.gravity_gradient, layout_);
  StateVector* x = config_.architecture == Architecture::open_loop ? &x_ : nullptr;  // closed loop: x = 0
  if constexpr (N <= 33) {
    if (config_.discretization == Discretization::van_loan) {
      // The exact reference: dense exp of the 2N x 2N Van Loan matrix; the
      // congruence still uses the structure (Phi = exp(F T) keeps it).
      SquareMatrix<N> Fd = SquareMatrix<N>::Zero();
      Fd.template topLeftCorner<9, 9>() = F.Fnn;
      Fd.template topRightCorner<9, N - 9>() = F.Fns;
      Fd.template bottomRightCorner<N - 9, N - 9>().diagonal() = F.fs;
      const Covariance Qc = noise_density<N>(ins_.C_b_e, A_a_, A_g_, config_.imu, layout_);
      const DiscreteModel<N> d = van_loan<N>(Fd, Qc, T);
      const StructuredTransition<N> Phi = structured_transition<N>(d.Phi);
      if (x) structured_transition_apply<N>(*x, Phi);  // seed (17)
      structured_congruence<N>(P_, Phi);                // seed (18)
      P_ += d.Q;
      P_ = P_.template selfadjointView<Eigen::Upper>();
      propagate_clock(T, x);
      applied_ = propagate_applied_estimate(applied_, config_.imu, T);
      block_.reset();
      return;
    }
  }
  // seed (17), (18) with (27)-(29), in block form (error_model.hpp)
  const NoiseDensityBlocks<N> Qc = noise_density_blocks<N>(ins_.C_b_e, A_a_, A_g_, config_.imu, layout_);
  structured_predict<N>(P_, x, F, Qc, T, config_.discretization);
  propagate_clock(T, x);
  applied_ = propagate_applied_estimate(applied_, config_.imu, T);
  block_.reset();
}

// The receiver clock over T (tight coupling). Its two states are decoupled
// from the INS errors: the structured propagation above treats them as
// constants with no noise (fs = 0, zero PSD, error_model.hpp), so here
// Phi_clk = [1 T; 0 1] is applied as the shear E = I + T e_c e_d^T
// (Phi = E Phi_structured), P <- E P E^T, then the exact discrete noise of
// the two-state clock (Groves (14.?)-style, white phase noise S_cphi on the
// offset, frequency random walk S_cf on the drift):
//   Q = [S_cphi T + S_cf T^3 / 3, S_cf T^2 / 2; S_cf T^2 / 2, S_cf T].
// The applied estimate follows the deterministic model, c^ += d^ T.
template <int N>
void InsGnssFilter<N>::propagate_clock(double T, StateVector* x) {
  if (layout_.clk < 0) return;
  const int c = layout_.clk, d = c + 1;
  P_.row(c) += T * P_.row(d);
  P_.col(c) += T * P_.col(d);
  const double Sp = config_.clock_phase_psd, Sf = config_.clock_frequency_psd;
  P_(c, c) += Sp * T + Sf * T * T * T / 3.0;
  P_(c, d) += 0.5 * Sf * T * T;
  P_(d, c) = P_(c, d);
  P_(d, d) += Sf * T;
  if (x) (*x)(c) += T * (*x)(d);
  clock_offset_ += clock_drift_ * T;
}

template <int N>
template <int M>
UpdateResult InsGnssFilter<N>::apply_update(const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, N>& H,
                                            const Eigen::Matrix<double, M, M>& R, bool feedback, double gate) {
  KalmanUpdateResult<N, M> k;
  const double threshold = gate >= 0.0 ? gate : config_.gate_threshold;
  if constexpr (M == 1) {
    k = scalar_joseph_update<N>(x_, P_, z(0), H, R(0, 0), threshold, layout_.estimated);
  } else {
    k = joseph_update<N, M>(x_, P_, z, H, R, threshold, layout_.estimated);
  }
  UpdateResult out;
  out.accepted = k.accepted;
  out.nis = k.nis;
  out.dim = M;
  out.innovation.template head<M>() = k.innovation;
  out.S.template topLeftCorner<M, M>() = k.S;
  K_.template leftCols<M>() = k.K;
  H_.template topRows<M>() = H;
  last_dim_ = M;
  if (!k.accepted) {
    ++rejected_updates_;
    return out;
  }
  if (feedback) feed_back();
  return out;
}

// The land-vehicle aids: R is diagonal, so the M rows are M independent
// scalar measurements, and updating with them one after the other (each
// innovation z_i - H_i x with the x of the rows before it, all linearized
// at this epoch's state) equals the batch update exactly, at O(N^2) per row
// (scalar_joseph_update) instead of the O(N^3) dense Joseph form (README
// "Land-vehicle aiding" has the cost per trial-epoch). Each row has its own
// gate (chi-square with 1 dof); the result is accepted when any row is, with
// the NIS summed over every row, accepted or not (chi-square with M dof for a
// consistent filter; leaving the rejected rows out would truncate it), and
// closed loop feeds back once, after the last row.
template <int N>
template <int M>
UpdateResult InsGnssFilter<N>::update_rows(const LinearMeasurement<M, N>& m) {
  UpdateResult out;
  out.dim = M;
  bool any = false;
  for (int i = 0; i < M; ++i) {
    const UpdateResult r =
        apply_update<1>(Eigen::Matrix<double, 1, 1>(m.z(i)), Eigen::Matrix<double, 1, N>(m.H.row(i)),
                        Eigen::Matrix<double, 1, 1>(m.R(i, i)), false, config_.aiding_gate_threshold);
    if (row_observer_.row) row_observer_.row(row_observer_.context, K_.col(0), H_.row(0), m.R(i, i), r.accepted);
    out.nis += r.nis;
    out.innovation(i) = r.innovation(0);
    out.S(i, i) = r.S(0, 0);
    any = any || r.accepted;
  }
  out.accepted = any;
  if (any) feed_back();
  return out;
}

template <int N>
void InsGnssFilter<N>::feed_back() {
  if (config_.architecture != Architecture::closed_loop) return;
  // seed (22)-(24): feed back and reset
  ins_ = remove_nav_error(ins_, x_.template head<9>());
  applied_ = add_sensor_states<N>(applied_, x_, layout_);
  refresh_sensor_correction();
  if (layout_.clk >= 0) {  // errors "estimated minus true": c = c^ - dc
    clock_offset_ -= x_(layout_.clk);
    clock_drift_ -= x_(layout_.clk + 1);
  }
  if (layout_.veh >= 0) {  // residuals "true minus applied" (land_vehicle.hpp)
    odometer_scale_factor_ += x_(layout_.veh);
    C_b_v_ = exp_so3(Vector3d(0.0, x_(layout_.veh + 1), x_(layout_.veh + 2))) * C_b_v_;
  }
  x_.setZero();
}

template <int N>
Matrix3d InsGnssFilter<N>::mounting_estimate() const {
  if (layout_.veh < 0) return C_b_v_;
  return exp_so3(Vector3d(0.0, x_(layout_.veh + 1), x_(layout_.veh + 2))) * C_b_v_;
}

template <int N>
UpdateResult InsGnssFilter<N>::update_odometer(double speed, double var) {
  if (layout_.veh < 0) throw std::logic_error("InsGnssFilter::update_odometer: no vehicle states");
  flush_covariance();
  const VehicleRows<N> rows(ins_, w_ib_b_, f_ib_b_, A_g_, config_.odometer_lever_arm_b, C_b_v_, layout_);
  const LinearMeasurement<1, N> m = rows.odometer(speed, odometer_scale_factor_, var);
  return update_rows<1>(m);
}

template <int N>
UpdateResult InsGnssFilter<N>::update_nonholonomic(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  if (layout_.veh < 0) throw std::logic_error("InsGnssFilter::update_nonholonomic: no vehicle states");
  flush_covariance();
  const VehicleRows<N> rows(ins_, w_ib_b_, f_ib_b_, A_g_, config_.odometer_lever_arm_b, C_b_v_, layout_);
  if (R(0, 1) != 0.0 || R(1, 0) != 0.0)
    throw std::invalid_argument("InsGnssFilter::update_nonholonomic: R must be diagonal");
  const LinearMeasurement<2, N> m = rows.nonholonomic(z, R);
  return update_rows<2>(m);
}

template <int N>
UpdateResult InsGnssFilter<N>::update_zero_velocity(const Vector3d& z_v, double var) {
  flush_covariance();
  const LinearMeasurement<3, N> m = zero_velocity_measurement<N>(ins_, z_v, var);
  return update_rows<3>(m);
}

template <int N>
UpdateResult InsGnssFilter<N>::update_zero_angular_rate(const Vector3d& z_w, double var) {
  flush_covariance();
  // The corrected rate of one IMU interval carries that interval's white gyro
  // noise: variance S_g / dt per axis (the ARW root-PSD squared over dt).
  const double dt = last_dt_ > 0.0 ? last_dt_ : 1.0;
  const Vector3d arw = config_.imu.gyro_noise.cwiseAbs2() / dt;
  LinearMeasurement<3, N> m =
      zero_angular_rate_measurement<N>(ins_, w_ib_b_, f_ib_b_, A_g_, layout_, z_w, var);
  m.R.diagonal() += arw;
  return update_rows<3>(m);
}

template <int N>
UpdateResult InsGnssFilter<N>::update_position(const Vector3d& r_ea_e, const Matrix3d& R_e) {
  flush_covariance();
  const LinearMeasurement<3, N> m = position_measurement<N>(ins_, config_.lever_arm_b, r_ea_e, R_e);
  return apply_update<3>(m.z, m.H, m.R);
}

template <int N>
UpdateResult InsGnssFilter<N>::update_position_velocity(const Vector3d& r_ea_e, const Vector3d& v_ea_e,
                                                        const Eigen::Matrix<double, 6, 6>& R_e) {
  flush_covariance();
  const LinearMeasurement<6, N> m =
      position_velocity_measurement<N>(ins_, w_ib_b_, f_ib_b_, A_g_, config_.lever_arm_b, r_ea_e, v_ea_e, R_e, layout_);
  return apply_update<6>(m.z, m.H, m.R);
}

template <int N>
typename InsGnssFilter<N>::RangingUpdate InsGnssFilter<N>::update_ranging(const SatelliteSet& sats,
                                                                        const RangingMeasurements& z,
                                                                        const RangingVariances& var) {
  if (layout_.clk < 0) throw std::logic_error("InsGnssFilter::update_ranging: loosely coupled filter (no clock states)");
  flush_covariance();
  RangingUpdate out;
  // The rows of every satellite at this epoch's state (tightly_coupled.hpp).
  const TightlyCoupledRows<N> rows(ins_, w_ib_b_, f_ib_b_, A_g_, config_.lever_arm_b, layout_);
  bool any = false;
  for (int j = 0; j < sats.count; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const LinearMeasurement<1, N> m[2] = {
        rows.pseudorange(sats.sat[u], clock_offset_, clock_drift_, z.pseudorange[u], var.pseudorange[u]),
        rows.range_rate(sats.sat[u], clock_offset_, clock_drift_, z.pseudo_range_rate[u], var.pseudo_range_rate[u])};
    for (const LinearMeasurement<1, N>& mi : m) {
      const UpdateResult r = apply_update<1>(mi.z, mi.H, mi.R, false);
      if (row_observer_.row) row_observer_.row(row_observer_.context, K_.col(0), H_.row(0), mi.R(0, 0), r.accepted);
      ++out.measurements;
      out.nis += r.nis;  // every row's, accepted or not, as update_rows: chi-square with `measurements` dof
      if (r.accepted) {
        ++out.accepted;
        any = true;
      }
    }
  }
  if (any) feed_back();
  return out;
}

template <int N>
NavState InsGnssFilter<N>::solution() const {
  // Closed loop: x = 0 between updates and this returns the INS exactly.
  return remove_nav_error(ins_, x_.template head<9>());
}

template <int N>
bool InsGnssFilter<N>::healthy() const {
  if (!P_.allFinite() || !x_.allFinite() || !detail::finite_state(ins_)) return false;
  if (!detail::symmetric(P_, 1e-9)) return false;
  Covariance L;
  return cholesky<N>(P_, L);  // positive pivots, Eigen::LLT's criterion
}

}  // namespace navmc::nav

// The kernels whose instances the headers declare extern (error_model.hpp,
// kalman.hpp), defined in the filter's unit of capacity N (nav/CMakeLists.txt).
#define NAVMC_FILTER_KERNELS(N)          \
  namespace navmc::nav {                 \
  NAVMC_STRUCTURED_PREDICT_INSTANCE(, N) \
  NAVMC_KALMAN_INSTANCE(, N)             \
  }
