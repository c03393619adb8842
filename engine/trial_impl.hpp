// One trial of a filter of state capacity N (Trial<N>; nav/ins/error_state.hpp,
// capacities), included only by the per-capacity instantiation units that
// engine/CMakeLists.txt generates (one run_trial_n<N> each, so that they
// compile in parallel) and by nothing else: engine/trial.hpp is the
// interface. The trial's measurements come from its TrialSensors
// (trial_sensors.hpp), its schedule of events from the one step loop
// (step_loop.hpp); this file says what the trial does at each event.
#pragma once

#include "engine/trial.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/metrics/chi_square.hpp"
#include "engine/error_groups.hpp"
#include "engine/gnss_update.hpp"
#include "engine/step_loop.hpp"
#include "engine/trial_sensors.hpp"
#include "nav/core/earth.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "nav/filter/kalman.hpp"
#include "nav/ins/error_state.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/gnss/satellite_receiver.hpp"
#include "sim/imu/imu_model.hpp"
#include "sim/random/rng.hpp"
#include "sim/vehicle/vehicle_model.hpp"
#include "nav/aiding/land_vehicle.hpp"
#include "nav/aiding/stationarity.hpp"

namespace navmc::engine::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// P (n x n, column-major) positive semi-definite within rounding: its smallest
// eigenvalue above -1e-9 of its largest (engine/trial.cpp: one eigensolver,
// of a matrix of the largest capacity, for every capacity; only reached when
// the Cholesky factorization fails, so off the step loop's fast path).
bool psd_within_rounding(const double* P, int n);

// Numerical health of a trial's filter (issue 8): state and covariance finite,
// P symmetric, and P positive semi-definite within rounding (its smallest
// eigenvalue above -1e-9 of its largest). Strict positive-definiteness (LLT)
// would flag a noise-free free-inertial run, whose P is exactly PSD but has a
// condition number beyond 1e16 once the vertical channel has grown.
// L (optional): receives the Cholesky factor of P when the fast path proves
// P positive definite (*have_L = true), for the NEES of the same epoch.
template <int N>
bool filter_healthy(const nav::InsGnssFilter<N>& f, Eigen::Matrix<double, N, N>* L = nullptr,
                    bool* have_L = nullptr) {
  if (have_L) *have_L = false;
  const auto& P = f.P();
  if (!P.allFinite() || !f.x().allFinite() || !f.ins().r_eb_e.allFinite() || !f.ins().v_eb_e.allFinite() ||
      !f.ins().C_b_e.allFinite())
    return false;
  const double scale = P.cwiseAbs().maxCoeff();
  if (!((P - P.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) return false;
  // Fast path (nearly every call): a successful Cholesky factorization proves
  // P positive definite up to its backward error, ~N eps |P| = 1e-14 |P|, far
  // inside the -1e-9 tolerance below; only a failed one needs the eigenvalues.
  Eigen::Matrix<double, N, N> L_local;
  if (nav::cholesky<N>(P, L ? *L : L_local)) {
    if (have_L) *have_L = true;
    return true;
  }
  return psd_within_rounding(P.data(), N);
}

// A statistics epoch the ensemble can absorb: every error and its square (the
// accumulator's mean square) finite, every variance finite, no infinite NEES
// (a NaN NEES, from a P that LLT cannot factor, is skipped by the accumulator).
// A trial whose errors grow beyond 1e154 has diverged even while P looks healthy.
inline bool epoch_finite(const analysis::TrialRecord& rec, int k) {
  for (std::size_t g = 0; g < rec.error.size(); ++g)
    if (!rec.error[g].row(k).cwiseAbs2().allFinite() || !rec.variance[g].row(k).allFinite()) return false;
  for (const auto& n : rec.nees)
    if (std::isinf(n(k))) return false;
  return true;
}

// One trial of an N-state filter, in the order of its steps.
template <int N>
class Trial {
 public:
  using Filter = nav::InsGnssFilter<N>;
  using StateVector = Eigen::Matrix<double, N, 1>;
  using Covariance = Eigen::Matrix<double, N, N>;

  Trial(const TrialContext& ctx, std::int64_t trial, analysis::TrialRecord& rec)
      : s_(ctx.scenario), truth_(ctx.truth), beliefs_(ctx.beliefs), sky_(ctx.sky), schedule_(ctx.schedule),
        left_out_(ctx.full_nees_left_out), rec_(rec), sensors_(s_, truth_, trial), detector_(s_.filter.aiding.detector),
        detect_imu_(s_.filter.aiding.stationary_updates() &&
                    s_.filter.aiding.detection == StationaryDetection::imu),
        truth_stationary_(ctx.stationary), filter_(make_filter()) {
    rec_.reset();
    rec_.trial = static_cast<int>(trial);
    int slot = 0;  // the run's groups, in table order (make_layout)
    for (const ErrorGroupInfo& g : kErrorGroups)
      slot_[static_cast<std::size_t>(g.group)] = recorded(g.group, filter_.layout()) ? slot++ : -1;
  }

  void run(const std::atomic<bool>* stop);

  // The events of the step loop (step_loop.hpp); false: the trial diverged.
  bool gnss_epoch(std::int64_t k, double t, int j, bool statistics_epoch);
  bool aid_epoch(std::int64_t k, int epoch, const AidsDue& due, bool statistics_epoch);
  bool statistics_epoch(std::int64_t k, int epoch) { return record_epoch(k, epoch); }
  bool imu_interval(std::int64_t k);

 private:
  Filter make_filter() {
    const nav::Geodetic g0 = nav::ecef_to_geodetic(truth_.state(0).r_eb_e);
    const Matrix3d C_e_n0 = nav::C_e_n(g0.latitude, g0.longitude);
    return Filter(beliefs_.config, sensors_.initial_ins(),
                  initial_covariance<N>(beliefs_.prior, C_e_n0, nav::state_layout(beliefs_.config)),
                  nav::ImuErrorEstimate{});
  }
  // A GNSS fix at step k (GNSS epoch j = k / steps_per_gnss - 1), fused with
  // the noise the filter believes (resolved in ECEF at the filter's own
  // position), or the receiver's own covariance (least_squares). Returns the
  // NIS, or nullopt when the receiver has no fix (fewer than 4 satellites).
  std::optional<double> gnss_update(std::int64_t k, double t, int j);
  // The statistics of step k into epoch `epoch` of the record; false when the
  // filter or the epoch's numbers are not healthy (diverged).
  bool record_epoch(std::int64_t k, int epoch);
  // One error group at an epoch: a navigation error resolved in NED with C_n_e...
  void put_ned(ErrorGroup g, int epoch, const Matrix3d& C_n_e, const Vector3d& err_e, int block);
  // ... or a sensor error in body axes, with the variance of its diagonal
  // block (of the sum of two blocks when block2 >= 0: bias + Gauss-Markov bias)...
  void put_body(ErrorGroup g, int epoch, const Vector3d& err, int block, int block2 = -1);
  // ... or the n elements of a matrix term, states from `block` on.
  void put_elements(ErrorGroup g, int epoch, const StateVector& eps, int block, int n);

  const Scenario& s_;
  // The land-vehicle aids due at step k (after the GNSS update, before the
  // statistics); `detected`: the IMU stationarity detector closed a
  // stationary window with the last increment.
  void aid_updates(std::int64_t k, int epoch, const AidsDue& due);
  // An aid's update: counted when accepted; its NIS (and dimension) summed
  // whether accepted or gated out, as the GNSS NIS is (TrialRecord::event_nis).
  void count(Aid a, int epoch, const nav::UpdateResult& r) {
    if (r.accepted) ++rec_.events(std::min<Eigen::Index>(epoch, rec_.events.rows() - 1), static_cast<int>(a));
    if (std::isfinite(r.nis) && r.dim > 0) {
      rec_.event_nis(static_cast<int>(a)) += r.nis;
      rec_.event_nis_dof(static_cast<int>(a)) += r.dim;
    }
  }

  const sim::Truth& truth_;
  const FilterBeliefs& beliefs_;
  const GnssSky& sky_;
  const Schedule& schedule_;
  const std::vector<int>& left_out_;  // states the full NEES leaves out (TrialContext::full_nees_left_out)
  analysis::TrialRecord& rec_;
  TrialSensors sensors_;
  nav::StationarityDetector detector_;
  bool detect_imu_;
  sim::StationaryCursor truth_stationary_;  // detection: scenario, over ctx.stationary
  double last_odometer_speed_ = 0.0;  // the last odometer output [m/s] (IMU stationarity detection)
  nav::SatelliteSet visible_;                                // this epoch's satellites (no heap per epoch)
  std::array<double, nav::kMaxSatellites> elevations_{};     // and their elevations [rad]
  nav::RangingVariances ranging_var_{};                      // the variances the filter believes (tight coupling)
  Filter filter_;
  std::array<int, kErrorGroupCount> slot_{};  // index of each group in rec_ (-1: not recorded)
};

template <int N>
void Trial<N>::run(const std::atomic<bool>* stop) {
  const LoopResult r = run_schedule(schedule_, *this, stop);
  if (r.end == LoopEnd::stopped) {
    rec_.mark_diverged(kTrialAborted);
    return;
  }
  if (r.end == LoopEnd::diverged) rec_.mark_diverged(r.epochs);
  rec_.rejected_updates = filter_.rejected_updates();
  rec_.saturated_samples = sensors_.imu_sensor().saturated_samples();
}

template <int N>
bool Trial<N>::gnss_epoch(std::int64_t k, double t, int j, bool statistics_epoch) {
  const std::optional<double> fused = gnss_update(k, t, j);
  const double nis = fused ? *fused : 0.0;
  if (rec_.nis_count < rec_.nis.size()) rec_.add_nis(t, fused ? nis : std::numeric_limits<double>::quiet_NaN());
  // (a statistics epoch at this step checks the same P, and shares its factor with the NEES)
  return std::isfinite(nis) && (statistics_epoch || filter_healthy(filter_));
}

template <int N>
bool Trial<N>::aid_epoch(std::int64_t k, int epoch, const AidsDue& due, bool statistics_epoch) {
  aid_updates(k, epoch, due);
  return statistics_epoch || filter_healthy(filter_);
}

template <int N>
bool Trial<N>::imu_interval(std::int64_t k) {
  const double dt = schedule_.dt;
  const nav::ImuIncrement measured = sensors_.imu(k);
  bool detected = false;  // the increment closed a stationary window
  if (detect_imu_ && detector_.add(measured, dt)) detected = detector_.stationary();
  filter_.propagate(measured, dt);
  return detected;
}

template <int N>
std::optional<double> Trial<N>::gnss_update(std::int64_t k, double t, int j) {
  if (filter_.layout().clk >= 0) {
    // Tight coupling: the pseudorange, then the range rate, of every visible
    // satellite, one scalar update each (own gate), with the variances the
    // filter believes (filter.model.gnss). The epoch's NIS is the sum of the
    // sequential scalar NIS (independent innovations: chi-square with m dof,
    // m = 2 x satellites), recorded as the chi-square(2) value of the same
    // tail probability, -2 ln Q_m(NIS), so that every epoch has kTightNisDof.
    sky_.visible(j, visible_, elevations_);
    if (visible_.count == 0) return std::nullopt;
    const nav::RangingMeasurements& z = sensors_.ranges(k, t, visible_, elevations_);
    sim::ranging_variances(s_.filter.model_gnss.ranging, visible_.count, elevations_, ranging_var_);
    const double nis = filter_.update_ranging(visible_, z, ranging_var_).nis;
    const double q = analysis::chi2_sf(nis, 2.0 * visible_.count);
    return -2.0 * std::log(std::max(q, 1e-300));  // chi-square(2): Q_2(x) = exp(-x / 2)
  }
  if (s_.gnss.uses_satellites()) {
    sky_.visible(j, visible_, elevations_);
    sim::GnssFix fix;
    if (!sensors_.satellite_fix(k, t, visible_, elevations_, fix)) return std::nullopt;
    return fuse_receiver_fix<N>(filter_, beliefs_, fix).nis;
  }
  const sim::GnssFix fix = sensors_.fix(k, t);
  return fuse_gnss_fix<N>(filter_, beliefs_, fix.r_ea_e, fix.v_ea_e).nis;
}

// The aids of step k. What each passes the filter (sim/vehicle/vehicle_model.hpp):
// the odometer and the NHC, the truth's wheel velocity in the trial's true
// vehicle frame (its own mounting) with the odometer's errors or the slip
// noise; ZUPT and ZARU, white noise around zero (an assertion: a false
// stationary detection shows in the filter, it is not hidden by the truth).
template <int N>
void Trial<N>::aid_updates(std::int64_t k, int epoch, const AidsDue& due) {
  const AidingSpec& aid = s_.filter.aiding;
  const AidingVariances& R = beliefs_.aiding;
  const bool odometer_epoch = due.odometer && aid.odometer;
  const bool nhc_epoch = due.aiding && aid.nonholonomic;
  Vector3d u_v = Vector3d::Zero();
  if (odometer_epoch || nhc_epoch) u_v = sensors_.wheel_velocity_v(k);
  if (odometer_epoch) {
    const double z = sensors_.odometer(u_v.x());
    last_odometer_speed_ = z;
    count(Aid::odometer, epoch, filter_.update_odometer(z, R.odometer));
  }
  if (nhc_epoch) count(Aid::nonholonomic, epoch, filter_.update_nonholonomic(sensors_.nonholonomic(u_v), R.nonholonomic.asDiagonal()));
  // IMU detection: a car cruising at constant velocity without vibration
  // passes the IMU test too, so with the odometer aid the window also needs
  // the last odometer speed within 3 sigma (the filter's belief) of zero.
  const bool wheels_still = !aid.odometer || std::abs(last_odometer_speed_) <= 3.0 * std::sqrt(R.odometer);
  const bool stationary = aid.detection == StationaryDetection::imu
                              ? due.detected && wheels_still
                              : due.aiding && truth_stationary_.at(truth_.time(k));
  if (!stationary) return;
  if (aid.zero_velocity) count(Aid::zero_velocity, epoch, filter_.update_zero_velocity(sensors_.zero_velocity(), R.zero_velocity));
  if (aid.zero_angular_rate)
    count(Aid::zero_angular_rate, epoch, filter_.update_zero_angular_rate(sensors_.zero_angular_rate(), R.zero_angular_rate));
}

template <int N>
void Trial<N>::put_ned(ErrorGroup g, int epoch, const Matrix3d& C_n_e, const Vector3d& err_e, int block) {
  const int i = slot_[static_cast<std::size_t>(g)];
  rec_.error[i].row(epoch) = (C_n_e * err_e).transpose();
  rec_.variance[i].row(epoch) =
      (C_n_e * filter_.P().template block<3, 3>(block, block) * C_n_e.transpose()).diagonal().transpose();
}

template <int N>
void Trial<N>::put_body(ErrorGroup g, int epoch, const Vector3d& err, int block, int block2) {
  const int i = slot_[static_cast<std::size_t>(g)];
  const Covariance& P = filter_.P();
  rec_.error[i].row(epoch) = err.transpose();
  Vector3d var = P.template block<3, 3>(block, block).diagonal();
  if (block2 >= 0)  // var(x1 + x2) = P11 + P22 + 2 P12
    var += P.template block<3, 3>(block2, block2).diagonal() + 2.0 * P.template block<3, 3>(block, block2).diagonal();
  rec_.variance[i].row(epoch) = var.transpose();
}

template <int N>
void Trial<N>::put_elements(ErrorGroup g, int epoch, const StateVector& eps, int block, int n) {
  const int i = slot_[static_cast<std::size_t>(g)];
  for (int j = 0; j < n; ++j) {
    rec_.error[i](epoch, j) = eps(block + j);
    rec_.variance[i](epoch, j) = filter_.P()(block + j, block + j);
  }
}

template <int N>
bool Trial<N>::record_epoch(std::int64_t k, int epoch) {
  filter_.flush_covariance();
  Covariance L_P;  // P = L_P L_P^T, shared by the health check and the NEES
  bool have_L = false;
  if (!filter_healthy(filter_, &L_P, &have_L)) return false;
  const nav::NavState T = truth_.state(k);
  const nav::Geodetic gt = nav::ecef_to_geodetic(T.r_eb_e);
  const Matrix3d C_n_e = nav::C_e_n(gt.latitude, gt.longitude);  // ECEF -> NED at the true position
  const nav::NavError e = nav::nav_error(filter_.solution(), T);
  const Covariance& P = filter_.P();
  put_ned(ErrorGroup::position_ned, epoch, C_n_e, e.segment<3>(nav::ix::pos), nav::ix::pos);
  put_ned(ErrorGroup::velocity_ned, epoch, C_n_e, e.segment<3>(nav::ix::vel), nav::ix::vel);
  put_ned(ErrorGroup::attitude_ned, epoch, C_n_e, e.segment<3>(nav::ix::att), nav::ix::att);

  // Sensor-error estimation errors: total estimate minus the true value
  // (considered states: their estimate is the applied one, zero).
  const nav::StateLayout& L = filter_.layout();
  const nav::ImuErrorEstimate est = filter_.sensor_estimate();
  const sim::ImuSensor& imu = sensors_.imu_sensor();
  const sim::ImuErrors& te = imu.errors();
  StateVector eps = StateVector::Zero();  // x^ - x_true, filter state convention
  eps.template segment<9>(0) = -e;
  if (L.gma >= 0) {  // the bias state carries all but the Gauss-Markov part
    eps.template segment<3>(nav::ix::ba) = est.b_a - (imu.accel_bias() - imu.accel_gm_bias());
    eps.template segment<3>(nav::ix::bg) = est.b_g - (imu.gyro_bias() - imu.gyro_gm_bias());
    eps.template segment<3>(L.gma) = est.b_a_gm - imu.accel_gm_bias();
    eps.template segment<3>(L.gmg) = est.b_g_gm - imu.gyro_gm_bias();
  } else {
    eps.template segment<3>(nav::ix::ba) = est.b_a - imu.accel_bias();
    eps.template segment<3>(nav::ix::bg) = est.b_g - imu.gyro_bias();
  }
  // The bias groups are the total bias: bias state + Gauss-Markov state.
  put_body(ErrorGroup::accel_bias, epoch, est.accel_bias() - imu.accel_bias(), nav::ix::ba, L.gma);
  put_body(ErrorGroup::gyro_bias, epoch, est.gyro_bias() - imu.gyro_bias(), nav::ix::bg, L.gmg);
  if (L.sa >= 0) {
    eps.template segment<3>(L.sa) = est.M_a.diagonal() - te.M_a.diagonal();
    eps.template segment<3>(L.sg) = est.M_g.diagonal() - te.M_g.diagonal();
    put_body(ErrorGroup::accel_scale_factor, epoch, eps.template segment<3>(L.sa), L.sa);
    put_body(ErrorGroup::gyro_scale_factor, epoch, eps.template segment<3>(L.sg), L.sg);
  }
  if (L.ma >= 0) {
    for (int j = 0; j < 6; ++j) {
      const int r = nav::offdiag_row[j], c = nav::offdiag_col[j];
      eps(L.ma + j) = est.M_a(r, c) - te.M_a(r, c);
      eps(L.mg + j) = est.M_g(r, c) - te.M_g(r, c);
    }
    put_elements(ErrorGroup::accel_cross_coupling, epoch, eps, L.ma, 6);
    put_elements(ErrorGroup::gyro_cross_coupling, epoch, eps, L.mg, 6);
  }
  if (L.gg >= 0) {
    for (int j = 0; j < 9; ++j) eps(L.gg + j) = est.G_g(j / 3, j % 3) - te.G_g(j / 3, j % 3);
    put_elements(ErrorGroup::gyro_g_sensitivity, epoch, eps, L.gg, 9);
  }
  if (L.veh >= 0) {  // land vehicle: estimate minus truth, the mounting as -log(C_true C^T) (land_vehicle.hpp)
    eps(L.veh) = filter_.odometer_scale_factor() - sensors_.vehicle().odometer_scale_factor;
    const Vector3d m = -nav::log_so3(sensors_.vehicle().C_b_v * filter_.mounting_estimate().transpose());
    eps(L.veh + 1) = m.y();
    eps(L.veh + 2) = m.z();
    put_elements(ErrorGroup::odometer_scale_factor, epoch, eps, L.veh, 1);
    put_elements(ErrorGroup::mounting, epoch, eps, L.veh + 1, 2);
  }
  // NEES (frame-invariant; computed in ECEF): position, velocity, attitude, full.
  auto nees3 = [&](int block) {
    const Vector3d v = eps.template segment<3>(block);
    return v.dot(P.template block<3, 3>(block, block).llt().solve(v));
  };
  rec_.nees[static_cast<int>(NeesBlock::position)](epoch) = nees3(nav::ix::pos);
  rec_.nees[static_cast<int>(NeesBlock::velocity)](epoch) = nees3(nav::ix::vel);
  rec_.nees[static_cast<int>(NeesBlock::attitude)](epoch) = nees3(nav::ix::att);
  // eps^T P^-1 eps = |L^-1 eps|^2
  if (!left_out_.empty()) {
    // Left out: the receiver clock, whose true value between GNSS epochs the
    // trial does not have, and the degenerate states (engine::degenerate_states).
    // The NEES of the marginal of the other states, e^T P_oo^-1 e, here as
    // the quadratic form of P with those rows and columns replaced by the
    // identity and e zero there (the same number: that matrix is P_oo (+) I
    // after a permutation), so that the padding beyond the layout needs no case.
    Covariance P_m = P;
    StateVector e_m = eps;
    for (const int c : left_out_) {
      P_m.row(c).setZero();
      P_m.col(c).setZero();
      P_m(c, c) = 1.0;
      e_m(c) = 0.0;
    }
    rec_.nees[static_cast<int>(NeesBlock::full)](epoch) = e_m.dot(P_m.llt().solve(e_m));
  } else {
    rec_.nees[static_cast<int>(NeesBlock::full)](epoch) =
        have_L ? L_P.template triangularView<Eigen::Lower>().solve(eps).squaredNorm() : eps.dot(P.llt().solve(eps));
  }
  return epoch_finite(rec_, epoch);
}

/// One trial with a filter of capacity N (explicitly instantiated per capacity).
template <int N>
void run_trial_n(const TrialContext& ctx, std::int64_t trial, analysis::TrialRecord& rec,
                 const std::atomic<bool>* stop) {
  Trial<N>(ctx, trial, rec).run(stop);
}

}  // namespace navmc::engine::detail
