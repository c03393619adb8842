#include "engine/beliefs.hpp"

#include <algorithm>

#include "analysis/metrics/chi_square.hpp"
#include "nav/ins/error_state.hpp"

namespace navmc::engine {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d sq(const Vector3d& v) { return v.cwiseProduct(v); }

Vector3d prior_var(const Vector3d& sigma, const Vector3d& value, double floor) {
  return (sq(sigma) + sq(value)).cwiseMax(floor);
}

// Turn-on bias (value + sigma n), plus the in-run Gauss-Markov instability at
// its steady state when no Gauss-Markov state carries it: the bias a trial
// starts with, as far as the bias state is concerned.
Vector3d bias_var(const sim::SensorSpec& t, bool gm_states, double floor) {
  Vector3d v = sq(t.bias.sigma) + sq(t.bias.value);
  if (!gm_states) v += sq(t.bias_instability.sigma);
  return v.cwiseMax(floor);
}

Eigen::Matrix<double, 6, 1> cross_var(const sim::MatrixTerm& t) {
  Eigen::Matrix<double, 6, 1> v;
  for (int k = 0; k < 6; ++k) {
    const int r = nav::offdiag_row[k], c = nav::offdiag_col[k];
    v(k) = std::max(t.sigma(r, c) * t.sigma(r, c) + t.value(r, c) * t.value(r, c), prior_floor::scale);
  }
  return v;
}

Eigen::Matrix<double, 9, 1> matrix_var(const sim::MatrixTerm& t, double floor) {
  Eigen::Matrix<double, 9, 1> v;
  for (int k = 0; k < 9; ++k) {
    const int r = k / 3, c = k % 3;
    v(k) = std::max(t.sigma(r, c) * t.sigma(r, c) + t.value(r, c) * t.value(r, c), floor);
  }
  return v;
}

// One sensor's bias model. With Gauss-Markov states (filter.bias_model:
// gauss_markov) the bias state is a random constant driven by the bias random
// walk, and a Gauss-Markov state per axis with the configured correlation time
// and steady sigma carries the instability. Without them, the bias state also
// stands in for the instability with a random walk of PSD 2 sigma^2 / tau
// (docs/FILTER_MODELS.md: this under-covers some histories of the bias).
void bias_model(const sim::SensorSpec& t, bool gm_states, Vector3d& psd, double& tau, Vector3d& gm_sigma) {
  psd = sq(t.random_walk);
  if (t.bias_instability.correlation_time > 0.0) {
    if (gm_states) {
      tau = t.bias_instability.correlation_time;
      gm_sigma = t.bias_instability.sigma;
    } else {
      psd += 2.0 * sq(t.bias_instability.sigma) / t.bias_instability.correlation_time;
    }
  }
}

}  // namespace

nav::ImuNoiseModel imu_noise_model(const FilterSpec& f) {
  const sim::ImuSpec& m = f.model_imu;
  nav::ImuNoiseModel n;
  n.accel_noise = m.accel.noise;
  n.gyro_noise = m.gyro.noise;
  const bool gm = f.options.bias_model == nav::BiasModel::gauss_markov;
  bias_model(m.accel, gm, n.accel_bias_psd, n.accel_bias_tau, n.accel_bias_gm_sigma);
  bias_model(m.gyro, gm, n.gyro_bias_psd, n.gyro_bias_tau, n.gyro_bias_gm_sigma);
  return n;
}

bool fuses_velocity(const Scenario& s) { return s.filter.use_velocity && s.gnss.velocity; }

FilterBeliefs make_beliefs(const Scenario& s) {
  const FilterSpec& f = s.filter;
  FilterBeliefs b;
  static_cast<nav::FilterOptions&>(b.config) = f.options;
  b.config.imu = imu_noise_model(f);
  b.config.lever_arm_b = f.model_gnss.lever_arm_b;
  b.fuse_velocity = fuses_velocity(s);
  b.measurement_dim = b.fuse_velocity ? 6 : 3;
  if (f.options.integration == nav::Integration::tightly_coupled) {
    // One scalar update per pseudorange and per range rate, each gated alone.
    b.measurement_dim = 1;
    const sim::ReceiverClockSpec& clk = f.model_gnss.ranging.clock;
    b.config.clock_phase_psd = clk.phase_psd;
    b.config.clock_frequency_psd = clk.frequency_psd;
    b.config.clock_offset = clk.offset;  // the receiver clock's nominal value, its sigma in P0
    b.config.clock_drift = clk.drift;
    b.prior.clock_offset = std::max(clk.offset_sigma * clk.offset_sigma, prior_floor::clock_offset);
    b.prior.clock_drift = std::max(clk.drift_sigma * clk.drift_sigma, prior_floor::clock_drift);
  }
  // The gate's dof is that of the innovation it tests.
  b.config.gate_threshold = f.gate_probability > 0.0 ? analysis::chi2_quantile(f.gate_probability, b.measurement_dim) : 0.0;
  // The land-vehicle aids update and gate row by row: 1 dof.
  b.config.aiding_gate_threshold = f.gate_probability > 0.0 ? analysis::chi2_quantile(f.gate_probability, 1) : 0.0;

  // Land vehicle (filter.model.vehicle): the filter knows neither the
  // mounting nor the odometer scale factor (nominal 0, like every drawn
  // term: variance sigma^2 + value^2); the wheel lever arm it is told.
  const sim::VehicleSpec& mv = f.model_vehicle;
  if (f.options.vehicle_states) {
    b.config.odometer_lever_arm_b = mv.odometer.lever_arm_b;
    b.prior.odometer_scale = std::max(mv.odometer.scale_factor_sigma * mv.odometer.scale_factor_sigma +
                                          mv.odometer.scale_factor_value * mv.odometer.scale_factor_value,
                                      prior_floor::odometer_scale);
    for (int i = 0; i < 2; ++i)
      b.prior.mounting(i) = std::max(mv.mounting_sigma(i + 1) * mv.mounting_sigma(i + 1) +
                                         mv.mounting_value(i + 1) * mv.mounting_value(i + 1),
                                     prior_floor::mounting);
  }
  auto aid_var = [](double sigma) { return std::max(sigma * sigma, prior_floor::aid_variance); };
  // Quantization with the remainder carried: the speed error of an output is
  // (r_{k-1} - r_k) / T with r uniform on [0, q): variance q^2 / (6 T^2),
  // anticorrelated at lag 1 (so treating it as white overstates the
  // integrated effect, never understates it).
  b.aiding.odometer = aid_var(mv.odometer.noise) + mv.odometer.quantization * mv.odometer.quantization / 6.0 *
                                                       mv.odometer.rate_hz * mv.odometer.rate_hz;
  b.aiding.nonholonomic = Eigen::Vector2d(aid_var(mv.lateral_noise), aid_var(mv.vertical_noise));
  b.aiding.zero_velocity = aid_var(mv.zero_velocity_noise);
  // ZARU compares the corrected rate of one IMU interval. Its white noise the
  // filter adds itself (S_g / dt); a gyro that quantizes with the remainder
  // carried (sim/imu/imu_model.hpp) adds the residual of two increments,
  // (r_k-1 - r_k) / dt: q^2 / (6 dt^2) per axis, the largest axis's here (R
  // is per axis and isotropic). Without it the budget of car-odometer.yaml
  // found the heading 1.30x overconfident (docs/LAND_VEHICLE.md).
  const double q_g = f.model_imu.gyro.quantization.cwiseAbs().maxCoeff();
  const double dt_imu = 1.0 / f.model_imu.rate_hz;
  b.aiding.zero_angular_rate = aid_var(mv.zero_rate_noise) + q_g * q_g / (6.0 * dt_imu * dt_imu);

  const InitialErrorSpec& ie = f.model_initial;
  const sim::ImuSpec& m = f.model_imu;
  PriorVariances& p = b.prior;
  p.attitude_ned = prior_var(ie.attitude_sigma, ie.attitude_value, prior_floor::attitude);
  p.velocity_ned = prior_var(ie.velocity_sigma, ie.velocity_value, prior_floor::velocity);
  p.position_ned = prior_var(ie.position_sigma, ie.position_value, prior_floor::position);
  const bool gm = f.options.bias_model == nav::BiasModel::gauss_markov;
  p.accel_bias = bias_var(m.accel, gm, prior_floor::accel);
  p.gyro_bias = bias_var(m.gyro, gm, prior_floor::gyro);
  p.accel_gm = sq(b.config.imu.accel_bias_gm_sigma).cwiseMax(prior_floor::accel);
  p.gyro_gm = sq(b.config.imu.gyro_bias_gm_sigma).cwiseMax(prior_floor::gyro);
  p.gyro_g_sensitivity = matrix_var(m.gyro.g_sensitivity, prior_floor::g_sensitivity);
  p.accel_scale = prior_var(m.accel.scale_factor.sigma, m.accel.scale_factor.value, prior_floor::scale);
  p.gyro_scale = prior_var(m.gyro.scale_factor.sigma, m.gyro.scale_factor.value, prior_floor::scale);
  p.accel_cross = cross_var(m.accel.cross_coupling);
  p.gyro_cross = cross_var(m.gyro.cross_coupling);

  // The receiver's white noise and its correlated error, which the filter
  // (having no state for it) treats as white.
  const sim::GnssSpec& g = f.model_gnss;
  b.gnss_position_var_ned = sq(g.position_noise) + sq(g.correlated_position_error.sigma);
  b.gnss_velocity_var_ned = sq(g.velocity_noise);
  return b;
}

Matrix3d ned_to_ecef_covariance(const Matrix3d& C_e_n, const Vector3d& var_ned) {
  return C_e_n.transpose() * var_ned.asDiagonal() * C_e_n;
}

template <int N>
Eigen::Matrix<double, N, N> initial_covariance(const PriorVariances& prior, const Matrix3d& C_e_n,
                                               const nav::StateLayout& L) {
  nav::require_fits(L, N, "initial_covariance");
  using Cov = Eigen::Matrix<double, N, N>;
  Cov P = Cov::Zero();
  for (int i = L.size; i < N; ++i) P(i, i) = 1.0;  // padding (nav/ins/error_state.hpp, capacities)
  P.template block<3, 3>(nav::ix::att, nav::ix::att) = ned_to_ecef_covariance(C_e_n, prior.attitude_ned);
  P.template block<3, 3>(nav::ix::vel, nav::ix::vel) = ned_to_ecef_covariance(C_e_n, prior.velocity_ned);
  P.template block<3, 3>(nav::ix::pos, nav::ix::pos) = ned_to_ecef_covariance(C_e_n, prior.position_ned);
  auto diag = [&P](int at, const auto& v) {
    if (at >= 0) P.diagonal().segment(at, v.size()) = v;
  };
  diag(nav::ix::ba, prior.accel_bias);
  diag(nav::ix::bg, prior.gyro_bias);
  diag(L.gma, prior.accel_gm);
  diag(L.gmg, prior.gyro_gm);
  diag(L.sa, prior.accel_scale);
  diag(L.sg, prior.gyro_scale);
  diag(L.ma, prior.accel_cross);
  diag(L.mg, prior.gyro_cross);
  diag(L.gg, prior.gyro_g_sensitivity);
  if (L.clk >= 0) {
    P(L.clk, L.clk) = prior.clock_offset;
    P(L.clk + 1, L.clk + 1) = prior.clock_drift;
  }
  if (L.veh >= 0) {
    P(L.veh, L.veh) = prior.odometer_scale;
    P(L.veh + 1, L.veh + 1) = prior.mounting(0);
    P(L.veh + 2, L.veh + 2) = prior.mounting(1);
  }
  return P;
}

#define NAVMC_BELIEFS_INSTANTIATE(N)                                                                        \
  template Eigen::Matrix<double, N, N> initial_covariance<N>(const PriorVariances&, const Matrix3d&,      \
                                                             const nav::StateLayout&);
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_BELIEFS_INSTANTIATE)
#undef NAVMC_BELIEFS_INSTANTIATE

}  // namespace navmc::engine
