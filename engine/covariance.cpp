#include "engine/covariance.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "engine/beliefs.hpp"
#include "engine/capacity.hpp"
#include "engine/step_loop.hpp"
#include "engine/gnss_update.hpp"
#include "engine/gnss_sky.hpp"
#include "nav/aiding/land_vehicle.hpp"
#include "nav/core/earth.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "nav/gnss/least_squares.hpp"
#include "nav/gnss/loosely_coupled.hpp"
#include "nav/ins/error_model.hpp"
#include "sim/gnss/constellation.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/gnss/ranging_errors.hpp"
#include "sim/vehicle/vehicle_model.hpp"

namespace navmc::engine {

const CovarianceQuantity* CovarianceResult::find(ErrorGroup g) const {
  for (const CovarianceQuantity& q : quantities)
    if (q.group == g) return &q;
  return nullptr;
}

namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

// The truth model's error state: every eq. (4) term, bias instability as
// Gauss-Markov states (the 48-state layout), then the GNSS correlated error.
constexpr nav::StateLayout kTruth = nav::state_layout(nav::StateSet::g_sensitivity, true, nav::kNoTerms);
constexpr int kTruthStates = kTruth.size;  // 48
constexpr int kCorr = kTruthStates;        // 3 correlated-error states (NED)
constexpr int kVeh = kCorr + 3;            // land vehicle: odometer scale factor, mounting pitch and yaw
static_assert(kTruthStates == 48);
// The truth of the land-vehicle rows: kTruth plus the 3 vehicle states (at kTruthStates).
constexpr nav::StateLayout kTruthVehicle =
    nav::state_layout(nav::StateSet::g_sensitivity, true, nav::kNoTerms, false, true);
static_assert(kTruthVehicle.size == kTruthStates + 3 && kTruthVehicle.veh == kTruthStates);

// The land-vehicle states enter y when the filter has them (land-vehicle aiding).
bool has_vehicle(const Scenario& s) { return nav::state_layout(s.filter.options).veh >= 0; }
// The truth's receiver clock (offset, drift) enters y with a tightly coupled filter.
bool is_tight(const Scenario& s) { return s.gnss.enabled && nav::state_layout(s.filter.options).clk >= 0; }
// Index of the truth's receiver clock in y (tight coupling: 2 states).
int clock_index(const Scenario& s) { return kVeh + (has_vehicle(s) ? 3 : 0); }
// Index of the filter's applied sensor estimate (N - 9 states) in y.
int applied_index(const Scenario& s) { return clock_index(s) + (is_tight(s) ? 2 : 0); }

// The per-satellite ranging errors of a receiver's own fix (gnss.solution:
// least_squares), as the truth draws them (sim/gnss/ranging_errors.hpp): for
// every satellite of the constellation one state per term that is on, at
// the end of y. A term's state is restarted, uncorrelated with the rest of
// y, when its satellite starts a pass (absent from the previous epoch).
enum PassTerm { kSis, kIono, kTropo, kMultipath, kPassTerms };
struct PassStates {
  int first = 0;       // index in y of the first satellite's first state
  int terms = 0;       // terms that are on, states per satellite
  int satellites = 0;  // satellites of the constellation
  std::array<int, kPassTerms> offset{{-1, -1, -1, -1}};  // term -> offset in a satellite's block (-1: off)
  std::array<int, sim::kMaxSatelliteId> slot{};          // id -> satellite block (-1: not in the constellation)
  int size() const { return terms * satellites; }
  int index(int id, int term) const { return first + slot[static_cast<std::size_t>(id)] * terms + offset[static_cast<std::size_t>(term)]; }
};

PassStates pass_states(const Scenario& s, int first) {
  PassStates p;
  p.first = first;
  p.slot.fill(-1);
  if (!s.gnss.enabled || !s.gnss.uses_satellites()) return p;
  const sim::RangingErrorSpec& r = s.gnss.ranging;
  const double sigma[kPassTerms] = {r.sis_sigma, r.zenith_iono_sigma, r.zenith_tropo_sigma, r.multipath.sigma};
  for (int t = 0; t < kPassTerms; ++t)
    if (sigma[t] > 0.0) p.offset[static_cast<std::size_t>(t)] = p.terms++;
  nav::SatelliteSet all;
  sim::satellites_at(s.gnss.constellation, 0.0, all);
  for (int i = 0; i < all.count; ++i) p.slot[static_cast<std::size_t>(all.sat[static_cast<std::size_t>(i)].id)] = p.satellites++;
  return p;
}

// The white noise one source puts on each land-vehicle row (per output).
struct AidVariances {
  double odometer = 0.0;         // [m^2/s^2]
  double odometer_moving = 0.0;  // only while the wheel turns (quantization) [m^2/s^2]
  Eigen::Vector2d nonholonomic = Eigen::Vector2d::Zero();  // lateral, vertical [m^2/s^2]
  double zero_velocity = 0.0;      // per axis [m^2/s^2]
  Vector3d zero_angular_rate = Vector3d::Zero();  // per body axis [rad^2/s^2]
  void add(const AidVariances& o) {
    odometer += o.odometer;
    odometer_moving += o.odometer_moving;
    nonholonomic += o.nonholonomic;
    zero_velocity += o.zero_velocity;
    zero_angular_rate += o.zero_angular_rate;
  }
};

// One error source: its part of the initial covariance (as a factor L0 L0^T
// for a random constant, dense for a process) and of the noise.
struct Source {
  std::string name;
  bool low_rank = false;  // a random constant: the contribution is L L^T, L propagated (n x r)
  MatrixXd L0;            // n x r (low_rank)
  MatrixXd Y0;            // n x n (process sources)
  Vector3d gyro_psd = Vector3d::Zero();   // white noise per body axis [rad^2/s]
  Vector3d accel_psd = Vector3d::Zero();  // [m^2/s^3]
  VectorXd sensor_psd;                    // n - 9: driving PSD of the s and c states
  Vector3d pos_var_ned = Vector3d::Zero();  // white GNSS position noise [m^2]
  Vector3d vel_var_ned = Vector3d::Zero();  // white GNSS velocity noise [m^2/s^2]
  AidVariances aid;                         // white noise of the land-vehicle rows
  std::array<double, kPassTerms> pass_var{};  // variance of a pass state at the start of its pass
  double code_var = 0.0;                      // white pseudo-range noise per satellite [m^2]
  double rate_var = 0.0;                      // white range-rate noise per satellite [m^2/s^2]
  sim::ReceiverClockSpec clock{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // tight coupling: the PSDs drive the clock
};

Vector3d sq(const Vector3d& v) { return v.cwiseProduct(v); }

struct Triad {
  const char* prefix;
  const sim::SensorSpec* spec;
  int bias, gm, scale, cross;  // truth-layout indices
  bool gyro;
};

// The sources of the scenario (non-zero terms only), and the deterministic
// initial y of the terms' fixed values (mean0).
std::vector<Source> build_sources(const Scenario& s, int n, const Matrix3d& C_e_n0, bool fuse_velocity,
                                  const PassStates& pass, VectorXd& mean0) {
  const bool tight = is_tight(s);
  fuse_velocity = fuse_velocity || tight;  // tight coupling takes every range rate
  const int S = n - 9;
  const double dt = 1.0 / s.imu.rate_hz;
  std::vector<Source> out;
  auto make = [&](std::string name, bool low_rank, int rank) {
    Source src;
    src.name = std::move(name);
    src.low_rank = low_rank;
    if (low_rank)
      src.L0 = MatrixXd::Zero(n, rank);
    else
      src.Y0 = MatrixXd::Zero(n, n);
    src.sensor_psd = VectorXd::Zero(S);
    return src;
  };
  mean0 = VectorXd::Zero(n);
  const InitialErrorSpec& ie = s.initial_errors;
  const std::pair<const char*, std::pair<const Vector3d*, const Vector3d*>> initial[] = {
      {"initial_errors.attitude", {&ie.attitude_sigma, &ie.attitude_value}},
      {"initial_errors.velocity", {&ie.velocity_sigma, &ie.velocity_value}},
      {"initial_errors.position", {&ie.position_sigma, &ie.position_value}}};
  for (int b = 0; b < 3; ++b) {
    const Vector3d& sigma = *initial[b].second.first;
    mean0.segment<3>(3 * b) = C_e_n0.transpose() * *initial[b].second.second;  // NED -> ECEF
    if (sigma.isZero()) continue;
    Source src = make(initial[b].first, true, 3);
    src.L0.block<3, 3>(3 * b, 0) = C_e_n0.transpose() * sigma.asDiagonal();
    out.push_back(std::move(src));
  }
  const Triad triads[] = {{"imu.accel", &s.imu.accel, nav::ix::ba, kTruth.gma, kTruth.sa, kTruth.ma, false},
                          {"imu.gyro", &s.imu.gyro, nav::ix::bg, kTruth.gmg, kTruth.sg, kTruth.mg, true}};
  for (const Triad& t : triads) {
    const sim::SensorSpec& m = *t.spec;
    const std::string p = t.prefix;
    mean0.segment<3>(t.bias) = m.bias.value;
    mean0.segment<3>(t.scale) = m.scale_factor.value;
    for (int k = 0; k < 6; ++k) mean0(t.cross + k) = m.cross_coupling.value(nav::offdiag_row[k], nav::offdiag_col[k]);
    if (!m.bias.sigma.isZero()) {
      Source src = make(p + ".bias", true, 3);
      src.L0.block<3, 3>(t.bias, 0) = m.bias.sigma.asDiagonal();
      out.push_back(std::move(src));
    }
    if (!m.bias_instability.sigma.isZero() && m.bias_instability.correlation_time > 0.0) {
      Source src = make(p + ".bias_instability", false, 0);
      src.Y0.diagonal().segment<3>(t.gm) = sq(m.bias_instability.sigma);
      src.sensor_psd.segment<3>(t.gm - 9) = nav::gauss_markov_psd(m.bias_instability.sigma, m.bias_instability.correlation_time);
      out.push_back(std::move(src));
    }
    if (!m.random_walk.isZero()) {
      Source src = make(p + ".random_walk", false, 0);
      src.sensor_psd.segment<3>(t.bias - 9) = sq(m.random_walk);
      out.push_back(std::move(src));
    }
    if (!m.noise.isZero()) {
      Source src = make(p + ".noise", false, 0);
      (t.gyro ? src.gyro_psd : src.accel_psd) = sq(m.noise);
      // ZARU compares the rate of one interval, which carries that
      // interval's white noise: S / dt per axis (isotropic part).
      if (t.gyro) src.aid.zero_angular_rate = sq(m.noise) / dt;
      out.push_back(std::move(src));
    }
    if (!m.quantization.isZero()) {
      // White-noise equivalent: q^2 / 12 per sample, a PSD of q^2 / (12 dt).
      Source src = make(p + ".quantization", false, 0);
      (t.gyro ? src.gyro_psd : src.accel_psd) = sq(m.quantization) / (12.0 * dt);
      // The rate of one interval: (e_k - e_k-1) / dt, variance q^2 / (6 dt^2).
      if (t.gyro) src.aid.zero_angular_rate = sq(m.quantization) / (6.0 * dt * dt);
      out.push_back(std::move(src));
    }
    if (!m.scale_factor.sigma.isZero()) {
      Source src = make(p + ".scale_factor", true, 3);
      src.L0.block<3, 3>(t.scale, 0) = m.scale_factor.sigma.asDiagonal();
      out.push_back(std::move(src));
    }
    if (!m.cross_coupling.sigma.isZero()) {
      Source src = make(p + ".cross_coupling", true, 6);
      for (int k = 0; k < 6; ++k)
        src.L0(t.cross + k, k) = m.cross_coupling.sigma(nav::offdiag_row[k], nav::offdiag_col[k]);
      out.push_back(std::move(src));
    }
  }
  const sim::MatrixTerm& G = s.imu.gyro.g_sensitivity;
  for (int k = 0; k < 9; ++k) mean0(kTruth.gg + k) = G.value(k / 3, k % 3);
  if (!G.sigma.isZero()) {
    Source src = make("imu.gyro.g_sensitivity", true, 9);
    for (int k = 0; k < 9; ++k) src.L0(kTruth.gg + k, k) = G.sigma(k / 3, k % 3);
    out.push_back(std::move(src));
  }
  if (has_vehicle(s)) {  // land vehicle (y has its 3 states)
    const sim::VehicleSpec& v = s.vehicle;
    mean0(kVeh) = v.odometer.scale_factor_value;
    mean0.segment<2>(kVeh + 1) = v.mounting_value.tail<2>();  // pitch, yaw (roll: no first-order effect)
    if (v.odometer.scale_factor_sigma != 0.0) {
      Source src = make("vehicle.odometer.scale_factor", true, 1);
      src.L0(kVeh, 0) = v.odometer.scale_factor_sigma;
      out.push_back(std::move(src));
    }
    if (!v.mounting_sigma.tail<2>().isZero()) {
      Source src = make("vehicle.mounting", true, 2);
      src.L0(kVeh + 1, 0) = v.mounting_sigma.y();
      src.L0(kVeh + 2, 1) = v.mounting_sigma.z();
      out.push_back(std::move(src));
    }
    if (v.odometer.noise != 0.0) {
      Source src = make("vehicle.odometer.noise", false, 0);
      src.aid.odometer = v.odometer.noise * v.odometer.noise;
      out.push_back(std::move(src));
    }
    if (v.odometer.quantization != 0.0) {
      // White-noise equivalent of the pulse count while the wheel turns:
      // (r_k-1 - r_k) / T, r uniform on [0, q): q^2 / (6 T^2); at rest the
      // odometer reports exactly 0.
      const double T = 1.0 / v.odometer.rate_hz;
      Source src = make("vehicle.odometer.quantization", false, 0);
      src.aid.odometer_moving = v.odometer.quantization * v.odometer.quantization / (6.0 * T * T);
      out.push_back(std::move(src));
    }
    if (v.lateral_noise != 0.0 || v.vertical_noise != 0.0) {
      Source src = make("vehicle.constraint_noise", false, 0);
      src.aid.nonholonomic = Eigen::Vector2d(v.lateral_noise * v.lateral_noise, v.vertical_noise * v.vertical_noise);
      out.push_back(std::move(src));
    }
    if (v.zero_velocity_noise != 0.0 || v.zero_rate_noise != 0.0) {
      Source src = make("vehicle.stationary_noise", false, 0);
      src.aid.zero_velocity = v.zero_velocity_noise * v.zero_velocity_noise;
      src.aid.zero_angular_rate = Vector3d::Constant(v.zero_rate_noise * v.zero_rate_noise);
      out.push_back(std::move(src));
    }
  }
  if (s.gnss.enabled && s.gnss.uses_satellites()) {
    // The receiver's fix: each pass term a state per satellite, the white
    // code and range-rate noise through the fix's sensitivity. The receiver
    // clock is a common error of every satellite: the fix's clock takes it
    // whole (nav::LeastSquaresSensitivity), so it is no source of the fix.
    // Tight coupling: the same terms enter each pseudo-range and range-rate
    // row, and the receiver clock is a source (its 2 states in y, stored as
    // the filter's initial estimate propagated minus the truth, so that the
    // filter's clock error c^ - c is y_truth - y_applied as for a sensor state).
    const sim::RangingErrorSpec& r = s.gnss.ranging;
    if (tight) {
      const int c = clock_index(s);
      const sim::ReceiverClockSpec& truth = r.clock;
      const sim::ReceiverClockSpec& believed = s.filter.model_gnss.ranging.clock;
      mean0(c) = believed.offset - truth.offset;
      mean0(c + 1) = believed.drift - truth.drift;
      if (truth.offset_sigma > 0.0 || truth.drift_sigma > 0.0 || truth.phase_psd > 0.0 || truth.frequency_psd > 0.0) {
        Source src = make("gnss.receiver_clock", false, 0);
        src.Y0(c, c) = truth.offset_sigma * truth.offset_sigma;
        src.Y0(c + 1, c + 1) = truth.drift_sigma * truth.drift_sigma;
        src.clock.phase_psd = truth.phase_psd;
        src.clock.frequency_psd = truth.frequency_psd;
        out.push_back(std::move(src));
      }
    }
    const std::pair<const char*, double> terms[kPassTerms] = {{"gnss.signal_in_space", r.sis_sigma},
                                                              {"gnss.ionosphere", r.zenith_iono_sigma},
                                                              {"gnss.troposphere", r.zenith_tropo_sigma},
                                                              {"gnss.multipath", r.multipath.sigma}};
    for (int t = 0; t < kPassTerms; ++t) {
      if (pass.offset[static_cast<std::size_t>(t)] < 0) continue;
      const double sigma = terms[t].second;
      Source src = make(terms[t].first, false, 0);
      src.pass_var[static_cast<std::size_t>(t)] = sigma * sigma;
      if (t == kMultipath)  // Gauss-Markov: PSD 2 sigma^2 / T drives each satellite's state
        for (int b = 0; b < pass.satellites; ++b)
          src.sensor_psd(pass.first + b * pass.terms + pass.offset[kMultipath] - 9) =
              2.0 * sigma * sigma / r.multipath.correlation_time;
      out.push_back(std::move(src));
    }
    if (r.code_noise_sigma > 0.0) {
      Source src = make("gnss.code_noise", false, 0);
      src.code_var = r.code_noise_sigma * r.code_noise_sigma;
      out.push_back(std::move(src));
    }
    if (fuse_velocity && r.range_rate_noise_sigma > 0.0) {
      Source src = make("gnss.range_rate_noise", false, 0);
      src.rate_var = r.range_rate_noise_sigma * r.range_rate_noise_sigma;
      out.push_back(std::move(src));
    }
  } else if (s.gnss.enabled) {
    if (!s.gnss.position_noise.isZero()) {
      Source src = make("gnss.position_noise", false, 0);
      src.pos_var_ned = sq(s.gnss.position_noise);
      out.push_back(std::move(src));
    }
    if (fuse_velocity && !s.gnss.velocity_noise.isZero()) {
      Source src = make("gnss.velocity_noise", false, 0);
      src.vel_var_ned = sq(s.gnss.velocity_noise);
      out.push_back(std::move(src));
    }
    const sim::CorrelatedPositionError& c = s.gnss.correlated_position_error;
    if (!c.sigma.isZero() && c.correlation_time > 0.0) {
      Source src = make("gnss.correlated_position_error", false, 0);
      src.Y0.diagonal().segment<3>(kCorr) = sq(c.sigma);
      src.sensor_psd.segment<3>(kCorr - 9) = nav::gauss_markov_psd(c.sigma, c.correlation_time);
      out.push_back(std::move(src));
    }
  }
  return out;
}

// The sum of every source: the total truth model.
Source total_source(const std::vector<Source>& sources, int n) {
  Source t;
  t.name = "total";
  t.Y0 = MatrixXd::Zero(n, n);
  t.sensor_psd = VectorXd::Zero(n - 9);
  for (const Source& s : sources) {
    if (s.low_rank)
      t.Y0.noalias() += s.L0 * s.L0.transpose();
    else
      t.Y0 += s.Y0;
    t.gyro_psd += s.gyro_psd;
    t.accel_psd += s.accel_psd;
    t.sensor_psd += s.sensor_psd;
    t.pos_var_ned += s.pos_var_ned;
    t.vel_var_ned += s.vel_var_ned;
    t.aid.add(s.aid);
    for (int k = 0; k < kPassTerms; ++k) t.pass_var[static_cast<std::size_t>(k)] += s.pass_var[static_cast<std::size_t>(k)];
    t.code_var += s.code_var;
    t.rate_var += s.rate_var;
    t.clock.phase_psd += s.clock.phase_psd;
    t.clock.frequency_psd += s.clock.frequency_psd;
  }
  return t;
}

// One block's transition of y: Phi = [A B; 0 diag(d)] (navigation rows dense).
struct Transition {
  Matrix9d A;
  MatrixXd B;  // 9 x (n - 9)
  VectorXd d;  // n - 9
  std::vector<Eigen::Index> decaying;  // sensor states with d != 1 (the rest keep Yss)
  VectorXd fs;  // n - 9: diagonal of the continuous dynamics
  Eigen::Index nb = 0;  // B's leading columns that may be non-zero (the pass states have no dynamics coupling)
  // Tight coupling: the clock pairs (offset at sensor index c, drift at c + 1)
  // of the truth and of the filter's applied estimate, offset += T drift
  // (Groves 14.2.7), and the truth pair's index, which takes the clock noise.
  std::vector<Eigen::Index> clock_pairs;
  Eigen::Index clock_truth = -1;
  double T = 0.0;
};

// The covariance of each source (and of the total) and the mean, propagated together.
class JointPropagation {
 public:
  // gain_rows: the rows of y a gain reaches (the navigation errors and the
  // filter's applied estimate; the truth's states are not estimated).
  JointPropagation(int n, std::vector<Source> sources, bool budget, const VectorXd& mean0,
                   std::array<std::pair<Eigen::Index, Eigen::Index>, 2> gain_rows)
      : n_(n), sources_(std::move(sources)), mean_(mean0), gain_rows_(gain_rows) {
    total_ = total_source(sources_, n);
    Y_total_ = total_.Y0;
    if (budget)
      for (const Source& s : sources_) {
        if (s.low_rank)
          L_.push_back(s.L0);
        else
          L_.push_back(s.Y0);
      }
    else
      sources_.clear();
    X_.resize(9, 9);
    Z_.resize(9, n - 9);
  }

  // P <- Phi (P + Q/2) Phi^T + Q/2 (trapezoidal) or Phi P Phi^T + Q (first
  // order), the same split of Q as nav::structured_predict.
  void predict(const Transition& Phi, const Matrix3d& C_b_e, double T, nav::Discretization method) {
    const bool trapezoidal = method == nav::Discretization::trapezoidal;
    auto propagate_full = [&](MatrixXd& Y, const Source& src) {
      const VectorXd qd = nav::sensor_noise<Eigen::Dynamic>(src.sensor_psd, Phi.fs, T);
      if (trapezoidal) {
        const VectorXd half = qd.cwiseQuotient((Phi.d.cwiseAbs2().array() + 1.0).matrix());
        add_noise(Y, src, C_b_e, 0.5 * T, half);
        congruence(Y, Phi);
        add_noise(Y, src, C_b_e, 0.5 * T, half);
      } else {
        congruence(Y, Phi);
        add_noise(Y, src, C_b_e, T, qd);
      }
      // The clock after the rest, as the filter (InsGnssFilter::propagate_clock):
      // its transition and its exact discrete noise (sim::clock_process_noise).
      for (const Eigen::Index c : Phi.clock_pairs) {
        Y.row(9 + c) += Phi.T * Y.row(9 + c + 1);
        Y.col(9 + c) += Phi.T * Y.col(9 + c + 1);
      }
      if (Phi.clock_truth >= 0 && (src.clock.phase_psd > 0.0 || src.clock.frequency_psd > 0.0))
        Y.block<2, 2>(9 + Phi.clock_truth, 9 + Phi.clock_truth) += sim::clock_process_noise(src.clock, Phi.T);
    };
    propagate_full(Y_total_, total_);
    for (std::size_t i = 0; i < sources_.size(); ++i) {
      if (sources_[i].low_rank)
        transform(L_[i], Phi);
      else
        propagate_full(L_[i], sources_[i]);
    }
    transform(mean_, Phi);
  }

  // y <- y + GK z, z = Hy y + v (v: each source's white noise, covariance R_of(source)).
  template <class Covariance>
  void update(const MatrixXd& GK, const MatrixXd& Hy, Covariance&& R_of) {
    auto update_full = [&](MatrixXd& Y, const Source& s) {
      const MatrixXd W = Y * Hy.transpose();     // n x m
      MatrixXd M = Hy * W;                        // m x m
      M += R_of(s);
      gain_update(Y, GK, W, M);
    };
    update_full(Y_total_, total_);
    for (std::size_t i = 0; i < sources_.size(); ++i) {
      if (sources_[i].low_rank) {
        const MatrixXd HL = Hy * L_[i];
        L_[i].noalias() += GK * HL;
      } else {
        update_full(L_[i], sources_[i]);
      }
    }
    const VectorXd Hm = Hy * mean_;
    mean_.noalias() += GK * Hm;
  }

  // One scalar row of a sequential update: y <- y + gk z, z = hy y + v, the
  // white v of each source with the variance r_of(source).
  template <class RowVariance>
  void update_row(const VectorXd& gk, const Eigen::RowVectorXd& hy, RowVariance&& r_of) {
    auto update_full = [&](MatrixXd& Y, const Source& s) {
      const VectorXd w = Y * hy.transpose();  // n
      const double m = hy.dot(w) + r_of(s);
      gain_update(Y, gk, w, Eigen::Matrix<double, 1, 1>::Constant(m));
    };
    update_full(Y_total_, total_);
    for (std::size_t i = 0; i < sources_.size(); ++i) {
      if (sources_[i].low_rank) {
        const Eigen::RowVectorXd hl = hy * L_[i];
        L_[i].noalias() += gk * hl;
      } else {
        update_full(L_[i], sources_[i]);
      }
    }
    mean_ += gk * hy.dot(mean_);
  }

  // State i, pass term `term`, starts a new pass: uncorrelated with the rest
  // of y, with each source's variance of that term, zero mean.
  void start_pass(Eigen::Index i, int term) {
    auto restart = [i](MatrixXd& Y, double var) {
      Y.row(i).setZero();
      Y.col(i).setZero();
      Y(i, i) = var;
    };
    restart(Y_total_, total_.pass_var[static_cast<std::size_t>(term)]);
    for (std::size_t k = 0; k < sources_.size(); ++k) {
      if (sources_[k].low_rank)
        L_[k].row(i).setZero();  // (zero already: no random constant reaches a pass state)
      else
        restart(L_[k], sources_[k].pass_var[static_cast<std::size_t>(term)]);
    }
    mean_(i) = 0.0;
  }

  const MatrixXd& total() const { return Y_total_; }
  const VectorXd& mean() const { return mean_; }
  std::size_t source_count() const { return sources_.size(); }
  // Variance of o^T y (o: sparse, (index, coefficient) pairs) under source i.
  template <class Terms>
  double source_variance(std::size_t i, const Terms& o) const {
    if (sources_[i].low_rank) {
      Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(L_[i].cols());
      for (const auto& [j, c] : o) r.noalias() += c * L_[i].row(j);
      return r.squaredNorm();
    }
    return quadratic(L_[i], o);
  }
  template <class Terms>
  static double quadratic(const MatrixXd& Y, const Terms& o) {
    double v = 0.0;
    for (const auto& [i, a] : o)
      for (const auto& [j, b] : o) v += a * b * Y(i, j);
    return v;
  }

 private:
  // Y <- Y + G W^T + W G^T + G M G^T (G: n x m, zero outside gain_rows_;
  // W = Y Hy^T and M = Hy W + R of the Y before the update), touching only
  // the rows and columns the gain reaches.
  template <class Gain, class Cross, class Innovation>
  void gain_update(MatrixXd& Y, const Gain& G, const Cross& W, const Innovation& M) const {
    for (const auto& [r0, len] : gain_rows_) {
      if (len == 0) continue;
      Y.middleRows(r0, len).noalias() += G.middleRows(r0, len) * W.transpose();
    }
    for (const auto& [c0, len] : gain_rows_) {
      if (len == 0) continue;
      Y.middleCols(c0, len).noalias() += W * G.middleRows(c0, len).transpose();
    }
    for (const auto& [r0, lr] : gain_rows_)
      for (const auto& [c0, lc] : gain_rows_) {
        if (lr == 0 || lc == 0) continue;
        Y.block(r0, c0, lr, lc).noalias() += G.middleRows(r0, lr) * M * G.middleRows(c0, lc).transpose();
      }
  }
  static void add_noise(MatrixXd& Y, const Source& s, const Matrix3d& C, double c, const VectorXd& sensor) {
    Y.block<3, 3>(nav::ix::att, nav::ix::att).noalias() += c * (C * s.gyro_psd.asDiagonal() * C.transpose());
    Y.block<3, 3>(nav::ix::vel, nav::ix::vel).noalias() += c * (C * s.accel_psd.asDiagonal() * C.transpose());
    Y.diagonal().tail(sensor.size()) += sensor;
  }
  // Y <- Phi Y Phi^T: X = A Ynn + B Ysn, Z = A Yns + B Yss,
  // Ynn' = X A^T + Z B^T, Yns' = Z D, Yss' = D Yss D.
  void congruence(MatrixXd& Y, const Transition& Phi) {
    const Eigen::Index S = n_ - 9;
    const Eigen::Index b = Phi.nb;
    X_.noalias() = Phi.A * Y.topLeftCorner(9, 9);
    X_.noalias() += Phi.B.leftCols(b) * Y.block(9, 0, b, 9);
    Z_.noalias() = Phi.A * Y.topRightCorner(9, S);
    Z_.noalias() += Phi.B.leftCols(b) * Y.block(9, 9, b, S);
    Matrix9d nn;
    nn.noalias() = X_ * Phi.A.transpose();
    nn.noalias() += Z_ * Phi.B.transpose();
    Y.topLeftCorner(9, 9) = 0.5 * (nn + nn.transpose());
    Y.topRightCorner(9, S) = Z_ * Phi.d.asDiagonal();
    Y.bottomLeftCorner(S, 9) = Y.topRightCorner(9, S).transpose();
    for (const Eigen::Index i : Phi.decaying) Y.row(9 + i).tail(S) *= Phi.d(i);  // Yss' = D Yss D
    for (const Eigen::Index i : Phi.decaying) Y.col(9 + i).tail(S) *= Phi.d(i);
  }
  // L <- Phi L (a factor or a vector).
  template <class M>
  void transform(M& L, const Transition& Phi) {
    const Eigen::Index S = n_ - 9;
    const MatrixXd top = Phi.A * L.topRows(9) + Phi.B.leftCols(Phi.nb) * L.middleRows(9, Phi.nb);
    L.bottomRows(S) = Phi.d.asDiagonal() * L.bottomRows(S);
    L.topRows(9) = top;
    for (const Eigen::Index c : Phi.clock_pairs) L.row(9 + c) += Phi.T * L.row(9 + c + 1);
  }

  int n_;
  std::vector<Source> sources_;
  Source total_;
  MatrixXd Y_total_;
  std::vector<MatrixXd> L_;  // per source: factor (low rank) or covariance
  VectorXd mean_;
  std::array<std::pair<Eigen::Index, Eigen::Index>, 2> gain_rows_;  // (first, count) of each block
  MatrixXd X_, Z_;
};

using Terms = std::vector<std::pair<int, double>>;

// The rows of one quantity's error as combinations of y, and how its filter
// variance is read from P (the trial's put_ned / put_body / put_elements).
struct QuantityMap {
  ErrorGroup group;
  int dim = 3;
  bool ned = false;
  int nav_block = 0;                // ned: the ECEF block of dn
  std::vector<Terms> body_rows;     // !ned: each component's terms (filter-independent of C_n_e)
  std::vector<std::pair<int, int>> filter_index;  // !ned: P indices summed for the variance (second -1: none)
};

}  // namespace

std::vector<std::string> error_sources(const Scenario& s) {
  VectorXd mean0;
  // y: the truth, the applied estimate, then the pass states (CovarianceRun)
  const PassStates pass = pass_states(s, applied_index(s) + nav::state_layout(s.filter.options).size - 9);
  const std::vector<Source> src =
      build_sources(s, pass.first + pass.size(), Matrix3d::Identity(), fuses_velocity(s), pass, mean0);
  std::vector<std::string> names;
  for (const Source& x : src) names.push_back(x.name);
  return names;
}

void check_covariance_scenario(const Scenario& s) {
  if (s.filter.options.discretization == nav::Discretization::van_loan)
    throw std::invalid_argument(
        "filter.discretization: van_loan is not available to the covariance analysis; use trapezoidal");
  if (s.filter.aiding.stationary_updates() && s.filter.aiding.detection == StationaryDetection::imu)
    throw std::invalid_argument(
        "filter.aiding.stationary.detection: imu is not available to the covariance analysis (it has no IMU "
        "noise to detect with); use detection: scenario");
}

namespace {

// The quantities the trial records (error_groups.hpp) for a filter of
// layout Lf, and their rows as combinations of y (the joint state: truth
// errors, correlated GNSS error, the filter's applied sensor estimate).
std::vector<QuantityMap> quantity_maps(const nav::StateLayout& Lf, int applied) {
  std::vector<QuantityMap> maps;
  auto a_index = [applied](int filter_index) { return applied + filter_index - 9; };
  for (const ErrorGroupInfo& g : kErrorGroups) {
    if (!recorded(g.group, Lf)) continue;
    QuantityMap q;
    q.group = g.group;
    q.dim = g.dim;
    auto sensor = [&](int f, int t, int f2 = -1, int t2 = -1) {
      for (int i = 0; i < g.dim; ++i) {
        Terms r{{a_index(f + i), 1.0}, {t + i, -1.0}};
        if (f2 >= 0) r.push_back({a_index(f2 + i), 1.0});
        if (t2 >= 0) r.push_back({t2 + i, -1.0});
        q.body_rows.push_back(r);
        q.filter_index.push_back({f + i, f2 >= 0 ? f2 + i : -1});
      }
    };
    switch (g.group) {
      case ErrorGroup::position_ned: q.ned = true; q.nav_block = nav::ix::pos; break;
      case ErrorGroup::velocity_ned: q.ned = true; q.nav_block = nav::ix::vel; break;
      case ErrorGroup::attitude_ned: q.ned = true; q.nav_block = nav::ix::att; break;
      case ErrorGroup::accel_bias: sensor(nav::ix::ba, nav::ix::ba, Lf.gma, kTruth.gma); break;
      case ErrorGroup::gyro_bias: sensor(nav::ix::bg, nav::ix::bg, Lf.gmg, kTruth.gmg); break;
      case ErrorGroup::accel_scale_factor: sensor(Lf.sa, kTruth.sa); break;
      case ErrorGroup::gyro_scale_factor: sensor(Lf.sg, kTruth.sg); break;
      case ErrorGroup::accel_cross_coupling: sensor(Lf.ma, kTruth.ma); break;
      case ErrorGroup::gyro_cross_coupling: sensor(Lf.mg, kTruth.mg); break;
      case ErrorGroup::gyro_g_sensitivity: sensor(Lf.gg, kTruth.gg); break;
      // estimate minus truth, as the trial records them (small angles: the
      // mounting's -log(C_true C^T) is the difference of pitch and yaw)
      case ErrorGroup::odometer_scale_factor: sensor(Lf.veh, kVeh); break;
      case ErrorGroup::mounting: sensor(Lf.veh + 1, kVeh + 1); break;
    }
    // (without Gauss-Markov filter states, the bias rows still subtract the truth's Gauss-Markov part)
    if ((g.group == ErrorGroup::accel_bias && Lf.gma < 0) || (g.group == ErrorGroup::gyro_bias && Lf.gmg < 0)) {
      const int t2 = g.group == ErrorGroup::accel_bias ? kTruth.gma : kTruth.gmg;
      for (int i = 0; i < 3; ++i) q.body_rows[static_cast<std::size_t>(i)].push_back({t2 + i, -1.0});
    }
    maps.push_back(q);
  }
  return maps;
}

// The covariance analysis as a run of the step loop: the filter on the exact
// increments of the truth (its gains are those of any trial to first
// order), and beside it the joint truth/filter error system propagated with
// the same transitions and updated with the filter's own gains.
template <int N>
class CovarianceRun {
 public:
  CovarianceRun(const Scenario& s, const sim::Truth& truth, const CovarianceOptions& opt, int epochs,
                CovarianceResult& res)
      : s_(s), truth_(truth), res_(res), beliefs_(filter_beliefs(s)), Lf_(nav::state_layout(beliefs_.config)),
        S_f_(Lf_.size - 9), applied_(applied_index(s)), pass_(pass_states(s, applied_ + S_f_)),
        n_(applied_ + S_f_ + pass_.size()), dt_(1.0 / s.imu.rate_hz),
        method_(beliefs_.config.discretization), C_b_v_true_(nav::mounting_dcm(s.vehicle.mounting_value)),
        sky_(make_gnss_sky(s, truth)), filter_(make_filter(truth, beliefs_, Lf_)), joint_(make_joint(opt)) {
    // Filter sensor state j (index 9 + j) -> the truth state of the same term.
    to_truth_.assign(static_cast<std::size_t>(S_f_), -1);
    auto map_block = [&](int f, int t, int len) {
      if (f < 0) return;
      for (int i = 0; i < len; ++i)
        if (f + i - 9 >= 0 && f + i - 9 < S_f_) to_truth_[static_cast<std::size_t>(f + i - 9)] = t + i;
    };
    map_block(nav::ix::ba, nav::ix::ba, 3);
    map_block(nav::ix::bg, nav::ix::bg, 3);
    map_block(Lf_.sa, kTruth.sa, 3);
    map_block(Lf_.sg, kTruth.sg, 3);
    map_block(Lf_.ma, kTruth.ma, 6);
    map_block(Lf_.mg, kTruth.mg, 6);
    map_block(Lf_.gg, kTruth.gg, 9);
    map_block(Lf_.gma, kTruth.gma, 3);
    map_block(Lf_.gmg, kTruth.gmg, 3);
    // The vehicle and clock states map to y's own (beyond the 48-state truth).
    map_block(Lf_.veh, kVeh, 3);
    if (is_tight(s)) map_block(Lf_.clk, clock_index(s), 2);
    // The truth's sensor dynamics (only the Gauss-Markov correlation times enter F).
    if (s.imu.accel.bias_instability.correlation_time > 0.0)
      truth_model_.accel_bias_tau = s.imu.accel.bias_instability.correlation_time;
    if (s.imu.gyro.bias_instability.correlation_time > 0.0)
      truth_model_.gyro_bias_tau = s.imu.gyro.bias_instability.correlation_time;
    tau_c_ = s.gnss.correlated_position_error.correlation_time;
    if (s.filter.aiding.stationary_updates()) stationary_ = sim::stationary_intervals(truth);
    // The filter's sensor dynamics: constant (they depend on its correlation times only).
    fs_f_ = nav::error_dynamics_blocks<N>(nav::DynamicsAverages{}, beliefs_.config.imu,
                                          beliefs_.config.gravity_gradient, Lf_)
                .fs.head(S_f_);
    res.state_size = Lf_.size;
    maps_ = quantity_maps(Lf_, applied_);
    for (const QuantityMap& q : maps_) {
      CovarianceQuantity c;
      c.group = q.group;
      c.true_sigma = c.filter_sigma = c.mean = MatrixXd::Zero(epochs, q.dim);
      c.budget.assign(joint_.source_count(), MatrixXd::Zero(epochs, q.dim));
      res.quantities.push_back(std::move(c));
    }
    for (auto& e : res.expected_nees) e = VectorXd::Zero(epochs);
    acc_.reset();
    Phi_.B = MatrixXd::Zero(9, n_ - 9);
    Phi_.d = VectorXd::Ones(n_ - 9);
    Phi_.fs = VectorXd::Zero(n_ - 9);
    Phi_.nb = pass_.first - 9;
    if (is_tight(s)) {  // the truth's clock and the filter's applied clock estimate
      Phi_.clock_truth = clock_index(s) - 9;
      Phi_.clock_pairs = {Phi_.clock_truth, applied_ + Lf_.clk - 18};
    }
    // The multipath states decay with the truth's correlation time; the other pass terms are constant.
    if (pass_.offset[kMultipath] >= 0)
      for (int b = 0; b < pass_.satellites; ++b)
        Phi_.fs(pass_.first + b * pass_.terms + pass_.offset[kMultipath] - 9) =
            -1.0 / s.gnss.ranging.multipath.correlation_time;
    last_call_.fill(-2);
    Fns_ = MatrixXd::Zero(9, n_ - 9);
  }

  bool gnss_epoch(std::int64_t k, double, int j, bool) {
    if (Lf_.clk >= 0)
      ranging_update(k, j);
    else if (s_.gnss.uses_satellites())
      satellite_update(k, j);
    else
      update(k);
    return true;
  }
  bool aid_epoch(std::int64_t k, int, const AidsDue& due, bool) {
    aid_updates(k, due);
    return true;
  }
  bool statistics_epoch(std::int64_t k, int e) {
    record(k, e);
    return true;
  }
  bool imu_interval(std::int64_t k) {
    const Matrix3d C_old = filter_.ins().C_b_e;
    const nav::ImuIncrement inc = truth_.increment(k);
    filter_.propagate(inc, dt_);
    acc_.add(C_old, filter_.ins().C_b_e, inc.dv_ib_b / dt_, inc.dtheta_ib_b / dt_, dt_);
    if (acc_.steps() >= beliefs_.config.covariance_interval) flush();
    return false;
  }

 private:
  static FilterBeliefs filter_beliefs(const Scenario& s) {
    FilterBeliefs b = make_beliefs(s);
    b.config.gate_threshold = 0.0;         // every fix is taken
    b.config.aiding_gate_threshold = 0.0;  // and every aid row
    return b;
  }
  static nav::InsGnssFilter<N> make_filter(const sim::Truth& truth, const FilterBeliefs& b, const nav::StateLayout& L) {
    const nav::NavState truth0 = truth.state(0);
    const nav::Geodetic g0 = nav::ecef_to_geodetic(truth0.r_eb_e);
    return nav::InsGnssFilter<N>(b.config, truth0,
                                 initial_covariance<N>(b.prior, nav::C_e_n(g0.latitude, g0.longitude), L),
                                 nav::ImuErrorEstimate{});
  }
  JointPropagation make_joint(const CovarianceOptions& opt) {
    const nav::Geodetic g0 = nav::ecef_to_geodetic(truth_.state(0).r_eb_e);
    VectorXd mean0;
    std::vector<Source> sources =
        build_sources(s_, n_, nav::C_e_n(g0.latitude, g0.longitude), beliefs_.fuse_velocity, pass_, mean0);
    if (opt.budget)
      for (const Source& x : sources) res_.sources.push_back(x.name);
    return JointPropagation(n_, std::move(sources), opt.budget, mean0, {{{0, 9}, {applied_, S_f_}}});
  }

  // The joint system over the block the filter's covariance propagation closed.
  void flush();
  // The GNSS fix at step k: the filter's update and the joint update with its gain.
  void update(std::int64_t k);
  // The receiver's own fix at step k, GNSS epoch j (gnss.solution: least_squares).
  void satellite_update(std::int64_t k, int j);
  // Tight coupling at step k, GNSS epoch j: each satellite's pseudo-range and
  // range-rate row into the joint system with the filter's own gain.
  void ranging_update(std::int64_t k, int j);
  // A satellite of visible_ absent from the previous measuring call starts its pass states.
  void start_passes();
  // Column of the truth's 48-state (or kTruthVehicle) rows for y index t; -1: none (the clock).
  static int truth_row_column(int t) { return t < kTruthStates ? t : (t < kVeh + 3 ? t - kVeh + kTruthStates : -1); }
  // The fix just fused at step k (antenna at r, v): Hy_, the truth's rows on
  // y without the receiver's error terms, and GK_, the filter's gain on y.
  void fix_rows(std::int64_t k, const Vector3d& r, const Vector3d& v);
  // Epoch e of the result at step k.
  void record(std::int64_t k, int e);
  // The true antenna position and velocity at step k (ECEF).
  std::pair<Vector3d, Vector3d> true_antenna(std::int64_t k) const {
    const nav::NavState T = truth_.state(k);
    const Vector3d& w = truth_.w_ib_b[static_cast<std::size_t>(k)];
    return {sim::antenna_position(T, s_.gnss.lever_arm_b), sim::antenna_velocity(T, w, s_.gnss.lever_arm_b)};
  }
  // Runs the filter's update with the row observer on: rows_ gets each scalar row's gain.
  template <class Update>
  void observed(Update&& update) {
    rows_.clear();
    filter_.set_row_observer({&CovarianceRun<N>::observe_row, &rows_});
    update();
    filter_.set_row_observer({});
  }
  // A row's gain on y (the filter's K: navigation errors "estimated minus
  // true" are corrected by -K, the applied estimate by +K).
  void gain_on_y(const VectorXd& K, VectorXd& gk) const {
    gk.setZero();
    gk.head(9) = -K.head(9);
    gk.segment(applied_, S_f_) = K.segment(9, S_f_);  // (rows beyond the layout: the capacity's padding)
  }
  // The truth's specific force over the IMU interval that ends at step k
  // (the linearization point of the rows, as the filter's own f_ib_b).
  Vector3d last_specific_force(std::int64_t k) const {
    return truth_.dv_ib_b[static_cast<std::size_t>(k > 0 ? k - 1 : 0)] / dt_;
  }
  // The land-vehicle aids due at step k (the trial's aid_updates, on the
  // exact measurements), each row into the joint system with the filter's gain.
  void aid_updates(std::int64_t k, const AidsDue& due);
  // The rows of one aid update: Hy, the truth's rows on y; r_of(source, i), row i's noise.
  template <class Update, class RowVariance>
  void aid_rows(const Eigen::MatrixXd& Hv, Update&& update, RowVariance&& r_of);
  struct Row {
    VectorXd K;
    double r = 0.0;
  };
  static void observe_row(void* context, const typename nav::InsGnssFilter<N>::StateVector& K,
                          const Eigen::Matrix<double, 1, N>&, double r, bool) {
    auto& rows = *static_cast<std::vector<Row>*>(context);
    rows.push_back({K, r});
  }

  const Scenario& s_;
  const sim::Truth& truth_;
  CovarianceResult& res_;
  FilterBeliefs beliefs_;
  nav::StateLayout Lf_;
  int S_f_;      // the filter's sensor (and clock, vehicle, consider) states [-]
  int applied_;  // index of the filter's applied estimate in y
  PassStates pass_;  // the receiver's per-satellite error states (after the applied estimate)
  int n_;        // states of the joint system y [-]
  double dt_;
  nav::Discretization method_;
  Matrix3d C_b_v_true_;  // the truth's nominal mounting (its random part is a source)
  std::vector<sim::StationaryInterval> stationary_;  // the truth's (ZUPT, ZARU: detection scenario)
  sim::StationaryCursor truth_stationary_{stationary_};
  std::vector<Row> rows_;  // the filter's rows of one aid update (RowObserver)
  GnssSky sky_;            // the satellites of each GNSS epoch (least_squares), as the trial's
  std::array<std::int64_t, sim::kMaxSatelliteId> last_call_{};  // per id: the last epoch call that saw it
  std::int64_t calls_ = 0;  // GNSS epoch calls so far (the receiver's measure calls)
  nav::SatelliteSet visible_;
  std::array<double, nav::kMaxSatellites> elevations_{};
  nav::RangingVariances variances_{};
  nav::InsGnssFilter<N> filter_;
  JointPropagation joint_;
  std::vector<int> to_truth_;  // filter sensor state j -> index in y of the truth state of the same term (-1: none)
  nav::ImuNoiseModel truth_model_;
  double tau_c_ = 0.0;
  VectorXd fs_f_;
  std::vector<QuantityMap> maps_;
  nav::DynamicsAccumulator<kTruthStates> acc_;
  Transition Phi_;
  MatrixXd Fns_, GK_, Hy_;
};

template <int N>
void CovarianceRun<N>::flush() {
  if (acc_.steps() == 0) return;
  const double T = acc_.time();
  const nav::NavState& ins = filter_.ins();
  const nav::DynamicsAverages avg = acc_.mean(ins.r_eb_e, Matrix3d::Identity(), Matrix3d::Identity());
  const nav::ErrorDynamicsBlocks<kTruthStates> Ft =
      nav::error_dynamics_blocks<kTruthStates>(avg, truth_model_, nav::GravityGradient::full, kTruth);
  Phi_.A = nav::structured_transition<kTruthStates>(Ft, T, method_).nn;
  // F of y: truth sensor columns, no c columns, minus the truth's column of each applied state.
  Fns_.leftCols(kTruthStates - 9) = Ft.Fns;
  for (int j = 0; j < S_f_; ++j) {
    const int t = to_truth_[static_cast<std::size_t>(j)];
    if (t >= 9 && t < kTruthStates) Fns_.col(applied_ - 9 + j) = -Ft.Fns.col(t - 9);  // (vehicle, clock: none here)
  }
  Phi_.fs.head(kTruthStates - 9) = Ft.fs;
  Phi_.fs.segment<3>(kCorr - 9).setConstant(tau_c_ > 0.0 ? -1.0 / tau_c_ : 0.0);
  Phi_.fs.segment(applied_ - 9, S_f_) = fs_f_;
  Phi_.B = T * Fns_;
  if (method_ == nav::Discretization::trapezoidal) {  // + (F T)^2 / 2: Fnn Fns + Fns diag(fs)
    MatrixXd G = Ft.Fnn * Fns_;
    G.noalias() += Fns_ * Phi_.fs.asDiagonal();
    Phi_.B += (0.5 * T * T) * G;
  }
  for (Eigen::Index i = 0; i < Phi_.fs.size(); ++i) Phi_.d(i) = Phi_.fs(i) == 0.0 ? 1.0 : std::exp(Phi_.fs(i) * T);
  Phi_.decaying.clear();
  for (Eigen::Index i = 0; i < Phi_.d.size(); ++i)
    if (Phi_.d(i) != 1.0) Phi_.decaying.push_back(i);
  Phi_.T = T;
  joint_.predict(Phi_, ins.C_b_e, T, method_);
  acc_.reset();
}

template <int N>
void CovarianceRun<N>::update(std::int64_t k) {
  const auto [r, v] = true_antenna(k);
  filter_.flush_covariance();
  flush();
  // The receiver's NED noise, resolved where the filter resolves its R (its
  // own position, on the reference trajectory): the receiver resolves it at
  // the antenna, |l| / R_earth ~ 2e-7 rad away, which a matched filter's
  // covariance would otherwise see at 1e-7.
  const nav::Geodetic ga = nav::ecef_to_geodetic(filter_.solution().r_eb_e);
  const Matrix3d C_n_e = nav::C_e_n(ga.latitude, ga.longitude).transpose();  // NED -> ECEF
  (void)fuse_gnss_fix<N>(filter_, beliefs_, r, v);
  fix_rows(k, r, v);
  Hy_.block(0, kCorr, 3, 3) = C_n_e;
  joint_.update(GK_, Hy_, [&](const Source& src) {
    const Eigen::Index m = Hy_.rows();
    MatrixXd R = MatrixXd::Zero(m, m);
    R.topLeftCorner(3, 3) = C_n_e * src.pos_var_ned.asDiagonal() * C_n_e.transpose();
    if (m == 6) R.bottomRightCorner(3, 3) = C_n_e * src.vel_var_ned.asDiagonal() * C_n_e.transpose();
    return R;
  });
  ++res_.updates;
}

template <int N>
void CovarianceRun<N>::satellite_update(std::int64_t k, int j) {
  filter_.flush_covariance();
  flush();
  sky_.visible(j, visible_, elevations_);
  start_passes();
  // No fix below 4 satellites or above the PDOP mask (sim::SatelliteFixReceiver).
  if (visible_.count < 4 || !(sky_.dop[static_cast<std::size_t>(j)].pdop <= s_.gnss.pdop_mask)) return;
  // the weights the receiver believes (sim::SatelliteFixReceiver)
  sim::ranging_variances(s_.filter.model_gnss.ranging, visible_.count, elevations_, variances_);
  const auto [r, v] = true_antenna(k);
  // The fix's error, linearized: the sensitivity of the epoch's geometry at
  // the true antenna applied to each satellite's range errors.
  const nav::LeastSquaresSensitivity g = nav::least_squares_sensitivity(visible_, r, v, variances_);
  if (!g.valid) return;
  sim::GnssFix fix;
  fix.time = truth_.time(k);
  fix.r_ea_e = r;
  fix.v_ea_e = v;
  fix.R_position_e = g.P_position_clock.topLeftCorner<3, 3>();
  fix.R_velocity_e = g.P_velocity_drift.topLeftCorner<3, 3>();
  fix.has_velocity = true;
  (void)fuse_receiver_fix<N>(filter_, beliefs_, fix);
  fix_rows(k, r, v);
  // Each satellite's pseudo-range error into the fix: position rows, and the
  // velocity rows through the position the velocity is solved at.
  const Eigen::Index m = Hy_.rows();
  Eigen::Matrix<double, 6, nav::kMaxSatellites> fix_of_range;
  fix_of_range.topRows<3>() = g.position_clock.topRows<3>();
  fix_of_range.bottomRows<3>() = g.velocity_drift_per_position.topRows<3>() * g.position_clock.topRows<3>();
  for (int i = 0; i < visible_.count; ++i) {
    const int id = visible_.sat[static_cast<std::size_t>(i)].id;
    const double el = elevations_[static_cast<std::size_t>(i)];
    // d rho_j per unit of each pass state: the zenith delays mapped by elevation (Groves 9.79, 9.80)
    const double per_unit[kPassTerms] = {1.0, sim::iono_mapping(el), sim::tropo_mapping(el), 1.0};
    for (int t = 0; t < kPassTerms; ++t)
      if (pass_.offset[static_cast<std::size_t>(t)] >= 0)
        Hy_.block(0, pass_.index(id, t), m, 1) = per_unit[t] * fix_of_range.col(i).head(m);
  }
  const Eigen::Index count = visible_.count;
  // The white noise: code noise through both rows (the velocity is solved at the position), range-rate noise.
  const MatrixXd Gr = fix_of_range.topRows(m).leftCols(count), Gv = g.velocity_drift.topRows<3>().leftCols(count);
  const MatrixXd GGr = Gr * Gr.transpose();
  const Matrix3d GGv = Gv * Gv.transpose();
  joint_.update(GK_, Hy_, [&](const Source& src) {
    MatrixXd R = src.code_var * GGr;
    if (m == 6) R.bottomRightCorner(3, 3) += src.rate_var * GGv;
    return R;
  });
  ++res_.updates;
}

template <int N>
void CovarianceRun<N>::start_passes() {
  // A satellite absent from the previous call starts a pass, as in RangingReceiver::measure.
  for (int i = 0; i < visible_.count; ++i) {
    const int id = visible_.sat[static_cast<std::size_t>(i)].id;
    if (last_call_[static_cast<std::size_t>(id)] != calls_ - 1)
      for (int t = 0; t < kPassTerms; ++t)
        if (pass_.offset[static_cast<std::size_t>(t)] >= 0) joint_.start_pass(pass_.index(id, t), t);
    last_call_[static_cast<std::size_t>(id)] = calls_;
  }
  ++calls_;
}

template <int N>
void CovarianceRun<N>::ranging_update(std::int64_t k, int j) {
  filter_.flush_covariance();
  flush();
  sky_.visible(j, visible_, elevations_);
  if (visible_.count == 0) return;  // the trial measures nothing (and starts no pass) at such an epoch
  start_passes();
  sim::ranging_variances(s_.filter.model_gnss.ranging, visible_.count, elevations_, variances_);
  const auto [r, v] = true_antenna(k);
  // The truth's rows, at the filter's state of the epoch (every row is
  // linearized there; the feedback comes after the last): H_r, H_v on the
  // 48-state truth layout and each satellite's line-of-sight derivatives at
  // the INS antenna (nav/gnss/tightly_coupled.hpp).
  const nav::NavState ins = filter_.ins();
  const Vector3d& l = s_.gnss.lever_arm_b;
  const Vector3d r_ea = nav::antenna_position(ins, l), v_ea = nav::antenna_velocity(ins, filter_.corrected_angular_rate(), l);
  const Eigen::Matrix<double, 6, kTruthStates> H48 =
      nav::position_velocity_measurement<kTruthStates>(ins, filter_.corrected_angular_rate(), last_specific_force(k),
                                                       Matrix3d::Identity(), l, r, v,
                                                       Eigen::Matrix<double, 6, 6>::Identity(), kTruth)
          .H;
  // The exact measurements of the reference: the true ranges with the
  // filter's own clock (its innovations are zero but for the INS's rounding).
  nav::RangingMeasurements z;
  z.count = visible_.count;
  for (int i = 0; i < visible_.count; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const nav::RangingPrediction p =
        nav::predict_ranging(visible_.sat[u], r, v, filter_.clock_offset(), filter_.clock_drift());
    z.pseudorange[u] = p.pseudorange;
    z.pseudo_range_rate[u] = p.pseudo_range_rate;
  }
  observed([&] { (void)filter_.update_ranging(visible_, z, variances_); });
  if (static_cast<int>(rows_.size()) != 2 * visible_.count)
    throw std::logic_error("covariance analysis: the filter's ranging rows do not match the truth's");
  const int c = clock_index(s_);
  Eigen::RowVectorXd hy(n_);
  VectorXd gk(n_);
  for (int i = 0; i < visible_.count; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const int id = visible_.sat[u].id;
    const nav::RangingPrediction p = nav::predict_ranging(visible_.sat[u], r_ea, v_ea, 0.0, 0.0);
    const double el = elevations_[u];
    for (int row = 0; row < 2; ++row) {
      // The truth's row on y: the antenna error through the line of sight,
      // minus the clock error (offset for the pseudo-range, drift for the
      // rate), then the same columns of the applied estimate with the sign flipped.
      hy.setZero();
      if (row == 0)
        hy.head(kTruthStates) = p.d_rho_d_r * H48.topRows<3>();
      else
        hy.head(kTruthStates) = p.d_rate_d_v * H48.bottomRows<3>() + p.d_rate_d_r * H48.topRows<3>();
      hy(c + row) = -1.0;
      for (int jf = 0; jf < S_f_; ++jf) {
        const int t = to_truth_[static_cast<std::size_t>(jf)];
        if (t >= 0) hy(applied_ + jf) = -hy(t);
      }
      // The pseudo-range's pass terms, mapped by elevation as the truth draws them (Groves 9.79, 9.80).
      if (row == 0) {
        const double per_unit[kPassTerms] = {1.0, sim::iono_mapping(el), sim::tropo_mapping(el), 1.0};
        for (int t = 0; t < kPassTerms; ++t)
          if (pass_.offset[static_cast<std::size_t>(t)] >= 0) hy(pass_.index(id, t)) = per_unit[t];
      }
      gain_on_y(rows_[static_cast<std::size_t>(2 * i + row)].K, gk);
      joint_.update_row(gk, hy, [&](const Source& src) { return row == 0 ? src.code_var : src.rate_var; });
    }
  }
  ++res_.updates;
}

template <int N>
void CovarianceRun<N>::fix_rows(std::int64_t k, const Vector3d& r, const Vector3d& v) {
  const int m = filter_.last_update_dim();
  // The truth's measurement matrix on the 48-state layout, at the filter's INS.
  const nav::NavState& ins = filter_.ins();
  const Vector3d f = last_specific_force(k);
  Eigen::Matrix<double, 6, kTruthStates> H48 = Eigen::Matrix<double, 6, kTruthStates>::Zero();
  if (m == 6)
    H48 = nav::position_velocity_measurement<kTruthStates>(ins, filter_.corrected_angular_rate(), f,
                                                           Matrix3d::Identity(), s_.gnss.lever_arm_b, r, v,
                                                           Eigen::Matrix<double, 6, 6>::Identity(), kTruth)
              .H;
  else
    H48.topRows<3>() = nav::position_measurement<kTruthStates>(ins, s_.gnss.lever_arm_b, r, Matrix3d::Identity()).H;
  Hy_ = MatrixXd::Zero(m, n_);
  Hy_.leftCols(kTruthStates) = H48.topRows(m);
  for (int j = 0; j < S_f_; ++j) {
    const int t = to_truth_[static_cast<std::size_t>(j)];
    if (t >= 0 && t < kTruthStates) Hy_.col(applied_ + j) = -H48.topRows(m).col(t);
  }
  const Eigen::Matrix<double, N, 6>& K = filter_.last_gain();
  GK_ = MatrixXd::Zero(n_, m);
  GK_.topRows(9) = -K.template topRows<9>().leftCols(m);
  GK_.middleRows(applied_, S_f_) = K.middleRows(9, S_f_).leftCols(m);  // (rows beyond the layout: the capacity's padding)
}

template <int N>
template <class Update, class RowVariance>
void CovarianceRun<N>::aid_rows(const MatrixXd& Hv, Update&& update, RowVariance&& r_of) {
  observed(update);
  if (static_cast<Eigen::Index>(rows_.size()) != Hv.rows())
    throw std::logic_error("covariance analysis: the filter's aid rows do not match the truth's");
  Eigen::RowVectorXd hy(n_);
  VectorXd gk(n_);
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    // The truth's row on y (kTruthVehicle columns: the 48 truth states, then
    // the 3 vehicle states), minus its columns at the filter's applied estimate.
    const auto h = Hv.row(static_cast<Eigen::Index>(i));
    hy.setZero();
    hy.head(kTruthStates) = h.head(kTruthStates);
    hy.segment(kVeh, 3) = h.segment(kTruthStates, 3);
    for (int j = 0; j < S_f_; ++j) {
      const int col = truth_row_column(to_truth_[static_cast<std::size_t>(j)]);
      if (col >= 0) hy(applied_ + j) = -h(col);
    }
    gain_on_y(rows_[i].K, gk);
    joint_.update_row(gk, hy, [&](const Source& src) { return r_of(src, static_cast<int>(i)); });
  }
}

template <int N>
void CovarianceRun<N>::aid_updates(std::int64_t k, const AidsDue& due) {
  const AidingSpec& aid = s_.filter.aiding;
  const AidingVariances& R = beliefs_.aiding;
  const bool odometer_epoch = due.odometer && aid.odometer;
  const bool nhc_epoch = due.aiding && aid.nonholonomic;
  const bool stationary = due.aiding && (aid.zero_velocity || aid.zero_angular_rate) && truth_stationary_.at(truth_.time(k));
  if (!odometer_epoch && !nhc_epoch && !stationary) return;
  filter_.flush_covariance();
  flush();
  constexpr int NT = kTruthVehicle.size;
  const nav::NavState T = truth_.state(k);
  const std::size_t kk = static_cast<std::size_t>(k);
  const Vector3d u_v = nav::wheel_velocity_v(T, truth_.w_ib_b[kk], s_.vehicle.odometer.lever_arm_b, C_b_v_true_);
  const Vector3d f = last_specific_force(k);
  const Vector3d& l_bw = s_.vehicle.odometer.lever_arm_b;
  // The truth's rows at the filter's state of each update (each aid feeds back before the next).
  auto vehicle_rows = [&] {
    return nav::VehicleRows<NT>(filter_.ins(), filter_.corrected_angular_rate(), f, Matrix3d::Identity(), l_bw,
                                filter_.mounting_estimate(), kTruthVehicle);
  };
  if (odometer_epoch) {
    const double z = (1.0 + s_.vehicle.odometer.scale_factor_value) * u_v.x();  // the odometer without its noise
    const MatrixXd Hv = vehicle_rows().odometer(z, filter_.odometer_scale_factor(), R.odometer).H;
    const bool moving = std::abs(u_v.x()) > 1e-6;
    aid_rows(Hv, [&] { filter_.update_odometer(z, R.odometer); },
             [&](const Source& src, int) { return src.aid.odometer + (moving ? src.aid.odometer_moving : 0.0); });
  }
  if (nhc_epoch) {
    const Eigen::Vector2d z = u_v.tail<2>();
    const MatrixXd Hv = vehicle_rows().nonholonomic(z, R.nonholonomic.asDiagonal()).H;
    aid_rows(Hv, [&] { filter_.update_nonholonomic(z, R.nonholonomic.asDiagonal()); },
             [&](const Source& src, int i) { return src.aid.nonholonomic(i); });
  }
  if (!stationary) return;
  if (aid.zero_velocity) {
    const MatrixXd Hv = nav::zero_velocity_measurement<NT>(filter_.ins(), Vector3d::Zero(), R.zero_velocity).H;
    aid_rows(Hv, [&] { filter_.update_zero_velocity(Vector3d::Zero(), R.zero_velocity); },
             [&](const Source& src, int) { return src.aid.zero_velocity; });
  }
  if (aid.zero_angular_rate) {
    const MatrixXd Hv =
        nav::zero_angular_rate_measurement<NT>(filter_.ins(), filter_.corrected_angular_rate(), f, Matrix3d::Identity(),
                                               kTruthVehicle, Vector3d::Zero(), R.zero_angular_rate)
            .H;
    aid_rows(Hv, [&] { filter_.update_zero_angular_rate(Vector3d::Zero(), R.zero_angular_rate); },
             [&](const Source& src, int i) { return src.aid.zero_angular_rate(i); });
  }
}

template <int N>
void CovarianceRun<N>::record(std::int64_t k, int e) {
  filter_.flush_covariance();
  flush();
  res_.time.push_back(static_cast<double>(k) * dt_);
  const nav::NavState T = truth_.state(k);
  const nav::Geodetic gt = nav::ecef_to_geodetic(T.r_eb_e);
  const Matrix3d C_n_e = nav::C_e_n(gt.latitude, gt.longitude);  // ECEF -> NED, as the trial
  const auto& P = filter_.P();
  const MatrixXd& Y = joint_.total();
  const VectorXd& mu = joint_.mean();
  for (std::size_t qi = 0; qi < maps_.size(); ++qi) {
    const QuantityMap& q = maps_[qi];
    CovarianceQuantity& out = res_.quantities[qi];
    for (int i = 0; i < q.dim; ++i) {
      Terms o;
      double pf = 0.0;
      if (q.ned) {
        for (int j = 0; j < 3; ++j) o.push_back({q.nav_block + j, C_n_e(i, j)});
        pf = (C_n_e * P.template block<3, 3>(q.nav_block, q.nav_block) * C_n_e.transpose())(i, i);
      } else {
        o = q.body_rows[static_cast<std::size_t>(i)];
        const auto [a, b] = q.filter_index[static_cast<std::size_t>(i)];
        pf = P(a, a);
        if (b >= 0) pf += P(b, b) + 2.0 * P(a, b);
      }
      out.filter_sigma(e, i) = std::sqrt(std::max(pf, 0.0));
      out.true_sigma(e, i) = std::sqrt(std::max(JointPropagation::quadratic(Y, o), 0.0));
      double mean = 0.0;
      for (const auto& [j, c] : o) mean += c * mu(j);
      out.mean(e, i) = mean;
      for (std::size_t si = 0; si < joint_.source_count(); ++si) out.budget[si](e, i) = joint_.source_variance(si, o);
    }
  }
  // Expected NEES of each navigation block: trace(P_f^-1 (Y + mu mu^T)), frame-invariant (ECEF).
  const int blocks[3] = {nav::ix::pos, nav::ix::vel, nav::ix::att};
  for (int b = 0; b < 3; ++b) {
    const int i0 = blocks[b];
    const Matrix3d E = Y.block<3, 3>(i0, i0) + mu.segment<3>(i0) * mu.segment<3>(i0).transpose();
    const Matrix3d Pf = P.template block<3, 3>(i0, i0);
    res_.expected_nees[static_cast<std::size_t>(b)](e) = Pf.llt().solve(E).trace();
  }
}

template <int N>
CovarianceResult analyse(const Scenario& s, const sim::Truth& truth, const CovarianceOptions& opt,
                         const std::atomic<bool>* stop) {
  CovarianceResult res;
  const Schedule schedule = scenario_schedule(s);
  CovarianceRun<N> run(s, truth, opt, schedule.epochs, res);
  if (run_schedule(schedule, run, stop).end == LoopEnd::stopped) res.interrupted = true;
  return res;
}

}  // namespace

CovarianceResult covariance_analysis(const Scenario& s, const sim::Truth& truth, const CovarianceOptions& o,
                                     const std::atomic<bool>* stop) {
  check_covariance_scenario(s);
  return with_capacity(nav::state_layout(s.filter.options).size,
                       [&](auto N) { return analyse<N()>(s, truth, o, stop); });
}

}  // namespace navmc::engine
