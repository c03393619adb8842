#include "sim/imu/imu_allan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace navmc::sim {

analysis::AllanTerms allan_terms(const SensorSpec& s, int axis) {
  analysis::AllanTerms t;
  t.white = s.noise(axis);
  t.random_walk = s.random_walk(axis);
  t.gm_sigma = s.bias_instability.sigma(axis);
  t.gm_correlation_time = s.bias_instability.correlation_time;
  t.quantization = s.quantization(axis);
  return t;
}

Eigen::MatrixX3d theoretical_adev(const SensorSpec& s, const std::vector<double>& tau) {
  Eigen::MatrixX3d out(static_cast<Eigen::Index>(tau.size()), 3);
  for (int a = 0; a < 3; ++a) {
    const analysis::AllanTerms t = allan_terms(s, a);
    for (std::size_t i = 0; i < tau.size(); ++i) out(static_cast<Eigen::Index>(i), a) = analysis::theoretical_adev(t, tau[i]);
  }
  return out;
}

AllanResult simulate_allan(const ImuSpec& spec, const AllanOptions& opt) {
  check_imu_spec(spec);
  const double dt = 1.0 / spec.rate_hz;
  const std::int64_t n = std::llround(opt.duration_s * spec.rate_hz);
  if (!(opt.duration_s > 0.0) || n < 4) throw std::invalid_argument("simulate_allan: duration gives fewer than 4 samples");

  std::vector<std::int64_t> m;
  if (opt.taus.empty()) {
    m = analysis::octave_cluster_sizes(n);
  } else {
    for (const double tau : opt.taus) {
      const std::int64_t k = std::llround(tau / dt);
      if (k < 1 || 2 * k > n) throw std::invalid_argument("simulate_allan: tau outside [dt, duration / 2]");
      m.push_back(k);
    }
  }
  analysis::AllanAccumulator acc(n, 6, m);

  Rng turn_on(opt.seed, opt.trial, stream::imu_turn_on);
  const ImuErrors errors = draw_imu_errors(spec, turn_on);
  const Rng in_run(opt.seed, opt.trial, stream::imu_in_run);
  ImuSensor imu(spec, errors, dt, in_run);
  // The constant deterministic part of every output (removed; see header).
  const nav::ImuIncrement det = apply_error_model(opt.truth, errors.b_a, errors.b_g, errors.M_a, errors.M_g, errors.G_g, dt);

  double x[6];
  for (std::int64_t k = 0; k < n; ++k) {
    const nav::ImuIncrement out = imu.measure(opt.truth);
    for (int i = 0; i < 3; ++i) {
      x[i] = out.dtheta_ib_b(i) - det.dtheta_ib_b(i);
      x[3 + i] = out.dv_ib_b(i) - det.dv_ib_b(i);
    }
    acc.add(x);
  }

  AllanResult r;
  r.dt = dt;
  r.samples = n;
  r.cluster_size = acc.cluster_sizes();
  r.terms = acc.terms();
  for (const std::int64_t k : r.cluster_size) r.tau.push_back(static_cast<double>(k) * dt);
  const Eigen::MatrixXd adev = acc.adev(dt);
  r.gyro_adev = adev.leftCols<3>();
  r.accel_adev = adev.rightCols<3>();
  r.gyro_theory = theoretical_adev(spec.gyro, r.tau);
  r.accel_theory = theoretical_adev(spec.accel, r.tau);
  r.saturated_samples = imu.saturated_samples();
  return r;
}

AllanResult simulate_allan(const ImuSpec& spec, double duration_s, std::uint64_t seed, std::uint64_t trial) {
  AllanOptions o;
  o.duration_s = duration_s;
  o.seed = seed;
  o.trial = trial;
  return simulate_allan(spec, o);
}

}  // namespace navmc::sim
