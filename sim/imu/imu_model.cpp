#include "sim/imu/imu_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/core/earth.hpp"

namespace navmc::sim {

namespace {

constexpr double kMaxRateHz = 2000.0;
// Off-diagonal elements in the documented draw order (xy, xz, yx, yz, zx, zy).
constexpr int kOffRow[6] = {0, 0, 1, 1, 2, 2};
constexpr int kOffCol[6] = {1, 2, 0, 2, 0, 1};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ImuSpec: " + what);
}

bool nonneg(const Vector3d& v) { return (v.array() >= 0.0).all() && v.allFinite(); }
bool nonneg(const Matrix3d& m) { return (m.array() >= 0.0).all() && m.allFinite(); }

void check_sensor(const SensorSpec& s, const std::string& name) {
  require(nonneg(s.bias.sigma) && s.bias.value.allFinite(), name + ".bias: sigma must be >= 0 and values finite");
  require(nonneg(s.bias_instability.sigma), name + ".bias_instability.sigma must be >= 0");
  require(s.bias_instability.sigma.isZero(0.0) ||
              (s.bias_instability.correlation_time > 0.0 && std::isfinite(s.bias_instability.correlation_time)),
          name + ".bias_instability.correlation_time must be > 0 when sigma > 0");
  require(nonneg(s.random_walk), name + ".random_walk must be >= 0");
  require(nonneg(s.noise), name + ".noise must be >= 0");
  require(nonneg(s.scale_factor.sigma) && s.scale_factor.value.allFinite(), name + ".scale_factor: sigma must be >= 0");
  require(nonneg(s.cross_coupling.sigma) && s.cross_coupling.value.allFinite(),
          name + ".cross_coupling: sigma must be >= 0");
  require(s.cross_coupling.sigma.diagonal().isZero(0.0) && s.cross_coupling.value.diagonal().isZero(0.0),
          name + ".cross_coupling: the diagonal must be zero (scale factors are separate)");
  require(nonneg(s.quantization), name + ".quantization must be >= 0");
  require(nonneg(s.range), name + ".range must be >= 0");
}

Vector3d draw3(Rng& rng) {
  Vector3d n;
  n(0) = rng.normal();
  n(1) = rng.normal();
  n(2) = rng.normal();
  return n;
}

}  // namespace

void check_imu_spec(const ImuSpec& spec) {
  require(spec.rate_hz > 0.0 && spec.rate_hz <= kMaxRateHz, "rate must be in (0, 2000] Hz");
  check_sensor(spec.accel, "accel");
  check_sensor(spec.gyro, "gyro");
  require(nonneg(spec.gyro.g_sensitivity.sigma) && spec.gyro.g_sensitivity.value.allFinite(),
          "gyro.g_sensitivity: sigma must be >= 0");
}

ImuErrors draw_imu_errors(const ImuSpec& spec, Rng& rng) {
  check_imu_spec(spec);
  // Fixed layout of 39 normals (imu_model.hpp); every element is drawn even
  // when its sigma is zero, so that the layout never depends on the spec.
  ImuErrors e;
  e.b_a = spec.accel.bias.value + spec.accel.bias.sigma.cwiseProduct(draw3(rng));
  e.b_g = spec.gyro.bias.value + spec.gyro.bias.sigma.cwiseProduct(draw3(rng));
  const Vector3d s_a = spec.accel.scale_factor.value + spec.accel.scale_factor.sigma.cwiseProduct(draw3(rng));
  const Vector3d s_g = spec.gyro.scale_factor.value + spec.gyro.scale_factor.sigma.cwiseProduct(draw3(rng));
  e.M_a = s_a.asDiagonal();
  e.M_g = s_g.asDiagonal();
  for (int k = 0; k < 6; ++k) {
    const int r = kOffRow[k], c = kOffCol[k];
    e.M_a(r, c) = spec.accel.cross_coupling.value(r, c) + spec.accel.cross_coupling.sigma(r, c) * rng.normal();
  }
  for (int k = 0; k < 6; ++k) {
    const int r = kOffRow[k], c = kOffCol[k];
    e.M_g(r, c) = spec.gyro.cross_coupling.value(r, c) + spec.gyro.cross_coupling.sigma(r, c) * rng.normal();
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      e.G_g(r, c) = spec.gyro.g_sensitivity.value(r, c) + spec.gyro.g_sensitivity.sigma(r, c) * rng.normal();
  // Stationary initial state of the Gauss-Markov biases: N(0, sigma^2).
  e.b_a_gm0 = spec.accel.bias_instability.sigma.cwiseProduct(draw3(rng));
  e.b_g_gm0 = spec.gyro.bias_instability.sigma.cwiseProduct(draw3(rng));
  e.b_a_rw0.setZero();
  e.b_g_rw0.setZero();
  return e;
}

ImuSensor::ImuSensor(const ImuSpec& spec, const ImuErrors& errors, double dt, const Rng& in_run)
    : errors_(errors),
      dt_(dt),
      rng_noise_(in_run.substream(imu_sub::noise)),
      rng_gm_(in_run.substream(imu_sub::bias_instability)),
      rng_rw_(in_run.substream(imu_sub::random_walk)) {
  check_imu_spec(spec);
  if (!(dt > 0.0) || std::abs(dt * spec.rate_hz - 1.0) > 1e-9)
    throw std::invalid_argument("ImuSensor: dt = " + std::to_string(dt) + " s is not 1 / rate (" +
                                std::to_string(spec.rate_hz) + " Hz)");
  const SensorSpec& a = spec.accel;
  const SensorSpec& g = spec.gyro;
  const double sqrt_dt = std::sqrt(dt);

  // White noise integrated over the interval: sigma = root-PSD sqrt(dt) (seed (4)).
  sd_vrw_ = a.noise * sqrt_dt;
  sd_arw_ = g.noise * sqrt_dt;
  noise_on_ = !(sd_vrw_.isZero(0.0) && sd_arw_.isZero(0.0));

  // Gauss-Markov: exact discrete recursion (docs/EQUATIONS.md "Discretization").
  auto gm = [&](const GaussMarkovTerm& t, double& phi, Vector3d& drive) {
    if (t.sigma.isZero(0.0)) {
      phi = 0.0;
      drive.setZero();
      return;
    }
    phi = std::exp(-dt / t.correlation_time);
    drive = t.sigma * std::sqrt(-std::expm1(-2.0 * dt / t.correlation_time));
  };
  gm(a.bias_instability, phi_a_, gm_drive_a_);
  gm(g.bias_instability, phi_g_, gm_drive_g_);
  gm_on_ = !(a.bias_instability.sigma.isZero(0.0) && g.bias_instability.sigma.isZero(0.0));
  gm_a_ = errors.b_a_gm0;
  gm_g_ = errors.b_g_gm0;

  // Random walk: b(k+1) = b(k) + K sqrt(dt) n.
  rw_sd_a_ = a.random_walk * sqrt_dt;
  rw_sd_g_ = g.random_walk * sqrt_dt;
  rw_on_ = !(rw_sd_a_.isZero(0.0) && rw_sd_g_.isZero(0.0));
  rw_a_ = errors.b_a_rw0;
  rw_g_ = errors.b_g_rw0;

  limit_a_ = a.range * dt;
  limit_g_ = g.range * dt;
  range_a_on_ = !limit_a_.isZero(0.0);
  range_g_on_ = !limit_g_.isZero(0.0);

  q_a_ = a.quantization;
  q_g_ = g.quantization;
  for (int i = 0; i < 3; ++i) {
    inv_q_a_(i) = q_a_(i) > 0.0 ? 1.0 / q_a_(i) : 0.0;
    inv_q_g_(i) = q_g_(i) > 0.0 ? 1.0 / q_g_(i) : 0.0;
  }
  quant_a_on_ = !q_a_.isZero(0.0);
  quant_g_on_ = !q_g_.isZero(0.0);
}

namespace {
// Clamps |x_i| to limit_i (limit 0 = none); true when any axis was clamped.
inline bool saturate(Vector3d& x, const Vector3d& limit) {
  bool hit = false;
  for (int i = 0; i < 3; ++i) {
    const double l = limit(i);
    if (l > 0.0 && std::abs(x(i)) > l) {
      x(i) = std::copysign(l, x(i));
      hit = true;
    }
  }
  return hit;
}
// Round to the nearest integer, ties to even, without a libm call: adding and
// subtracting 1.5 * 2^52 leaves the integer part under IEEE round-to-nearest
// (x86-64 SSE2 arithmetic; no -ffast-math). Large values are integers already.
inline double round_nearest(double v) {
  if (std::abs(v) < 0x1p51) return (v + 0x1.8p52) - 0x1.8p52;
  return std::nearbyint(v);
}
// Quantization with the residual carried to the next sample (Groves 4.4.5).
inline void quantize(Vector3d& x, Vector3d& residual, const Vector3d& q, const Vector3d& inv_q) {
  for (int i = 0; i < 3; ++i) {
    if (!(q(i) > 0.0)) continue;
    const double total = x(i) + residual(i);
    const double out = q(i) * round_nearest(total * inv_q(i));
    residual(i) = total - out;
    x(i) = out;
  }
}
}  // namespace

nav::ImuIncrement ImuSensor::measure(const nav::ImuIncrement& truth) {
  // Eq. (4) with the bias at the start of the interval.
  nav::ImuIncrement m = apply_error_model(truth, errors_.b_a + gm_a_ + rw_a_, errors_.b_g + gm_g_ + rw_g_,
                                          errors_.M_a, errors_.M_g, errors_.G_g, dt_);
  double n[6];
  if (noise_on_) {
    rng_noise_.fill_normal(n, 6);
    m.dv_ib_b += sd_vrw_.cwiseProduct(Vector3d(n[0], n[1], n[2]));
    m.dtheta_ib_b += sd_arw_.cwiseProduct(Vector3d(n[3], n[4], n[5]));
  }
  // In-run states step to the end of the interval.
  if (gm_on_) {
    rng_gm_.fill_normal(n, 6);
    gm_a_ = phi_a_ * gm_a_ + gm_drive_a_.cwiseProduct(Vector3d(n[0], n[1], n[2]));
    gm_g_ = phi_g_ * gm_g_ + gm_drive_g_.cwiseProduct(Vector3d(n[3], n[4], n[5]));
  }
  if (rw_on_) {
    rng_rw_.fill_normal(n, 6);
    rw_a_ += rw_sd_a_.cwiseProduct(Vector3d(n[0], n[1], n[2]));
    rw_g_ += rw_sd_g_.cwiseProduct(Vector3d(n[3], n[4], n[5]));
  }
  const bool sat_a = range_a_on_ && saturate(m.dv_ib_b, limit_a_);
  const bool sat_g = range_g_on_ && saturate(m.dtheta_ib_b, limit_g_);
  saturated_a_ += sat_a ? 1 : 0;
  saturated_g_ += sat_g ? 1 : 0;
  saturated_ += (sat_a || sat_g) ? 1 : 0;
  if (quant_a_on_) quantize(m.dv_ib_b, res_a_, q_a_, inv_q_a_);
  if (quant_g_on_) quantize(m.dtheta_ib_b, res_g_, q_g_, inv_q_g_);
  ++samples_;
  return m;
}

ImuSensor make_imu_sensor(const ImuSpec& spec, std::uint64_t seed, std::uint64_t trial) {
  Rng turn_on(seed, trial, stream::imu_turn_on);
  const ImuErrors errors = draw_imu_errors(spec, turn_on);
  const Rng in_run(seed, trial, stream::imu_in_run);
  return ImuSensor(spec, errors, 1.0 / spec.rate_hz, in_run);
}

nav::ImuIncrement level_at_rest_increment(double latitude, double height, double dt) {
  const Vector3d r_eb_e = nav::geodetic_to_ecef({latitude, 0.0, height});
  const Matrix3d C_e_n = nav::C_e_n(latitude, 0.0);
  nav::ImuIncrement inc;
  // Body axes = NED: f_ib_b = -g_b_n, w_ib_b = C_e_n w_ie_e.
  inc.dv_ib_b = -(C_e_n * nav::gravity_ecef(r_eb_e)) * dt;
  inc.dtheta_ib_b = (C_e_n * nav::omega_ie_e()) * dt;
  return inc;
}

}  // namespace navmc::sim
