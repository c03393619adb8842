#include "sim/gnss/gnss_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/core/earth.hpp"

namespace navmc::sim {

namespace {
constexpr double kOutageSlack = 1e-9;  // [s]

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("GnssSpec: " + what);
}
bool nonneg(const Vector3d& v) { return (v.array() >= 0.0).all() && v.allFinite(); }

Vector3d draw3(Rng& rng) {
  Vector3d n;
  n(0) = rng.normal();
  n(1) = rng.normal();
  n(2) = rng.normal();
  return n;
}
}  // namespace

bool GnssSpec::in_outage(double t) const {
  for (const GnssOutage& o : outages)
    if (t >= o.start - kOutageSlack && t < o.start + o.duration - kOutageSlack) return true;
  return false;
}

void check_gnss_spec(const GnssSpec& s) {
  require(s.rate_hz > 0.0 && std::isfinite(s.rate_hz), "rate must be > 0");
  require(nonneg(s.position_noise), "position_noise must be >= 0");
  require(nonneg(s.velocity_noise), "velocity_noise must be >= 0");
  require(s.lever_arm_b.allFinite(), "lever_arm must be finite");
  require(nonneg(s.correlated_position_error.sigma), "correlated_position_error.sigma must be >= 0");
  require(s.correlated_position_error.sigma.isZero(0.0) || s.correlated_position_error.correlation_time > 0.0,
          "correlated_position_error.correlation_time must be > 0 when sigma > 0");
  for (const GnssOutage& o : s.outages) require(o.duration > 0.0 && o.start >= 0.0, "outages need start >= 0, duration > 0");
}

std::int64_t gnss_steps_per_fix(const GnssSpec& spec, double imu_rate_hz) {
  const double ratio = imu_rate_hz / spec.rate_hz;
  const std::int64_t n = std::llround(ratio);
  if (!(ratio >= 1.0 - 1e-9) || std::abs(ratio - static_cast<double>(n)) > 1e-9 * ratio)
    throw std::invalid_argument("GNSS rate " + std::to_string(spec.rate_hz) + " Hz does not divide the IMU rate " +
                                std::to_string(imu_rate_hz) + " Hz");
  return n;
}

bool is_fix_epoch(const GnssSpec& spec, std::int64_t k, std::int64_t steps_per_fix, double imu_rate_hz) {
  if (!spec.enabled || steps_per_fix < 1 || k % steps_per_fix != 0) return false;
  return !spec.in_outage(static_cast<double>(k) / imu_rate_hz);
}

Vector3d antenna_position(const nav::NavState& x, const Vector3d& l) { return x.r_eb_e + x.C_b_e * l; }

Vector3d antenna_velocity(const nav::NavState& x, const Vector3d& w_ib_b, const Vector3d& l) {
  const Vector3d w_eb_b = w_ib_b - x.C_b_e.transpose() * nav::omega_ie_e();
  return x.v_eb_e + x.C_b_e * w_eb_b.cross(l);
}

GnssReceiver::GnssReceiver(const GnssSpec& spec, const Rng& noise)
    : spec_(spec),
      rng_pos_(noise.substream(gnss_sub::position)),
      rng_vel_(noise.substream(gnss_sub::velocity)),
      rng_corr_(noise.substream(gnss_sub::correlated)) {
  check_gnss_spec(spec);
  const CorrelatedPositionError& c = spec.correlated_position_error;
  corr_on_ = !c.sigma.isZero(0.0);
  if (corr_on_) e_c_ = c.sigma.cwiseProduct(draw3(rng_corr_));  // stationary start at t = 0
  var_pos_ = spec.position_noise.cwiseAbs2() + c.sigma.cwiseAbs2();
  var_vel_ = spec.velocity_noise.cwiseAbs2();
}

GnssFix GnssReceiver::measure(double t, const nav::NavState& truth, const Vector3d& w_ib_b) {
  if (t < t_last_) throw std::logic_error("GnssReceiver::measure: time went backwards");
  if (corr_on_) {
    const double T = spec_.correlated_position_error.correlation_time;
    const double gap = t - t_last_;
    const double phi = std::exp(-gap / T);
    const double drive = std::sqrt(-std::expm1(-2.0 * gap / T));
    e_c_ = phi * e_c_ + drive * spec_.correlated_position_error.sigma.cwiseProduct(draw3(rng_corr_));
  }
  t_last_ = t;

  GnssFix fix;
  fix.time = t;
  const Vector3d r_ea_e = antenna_position(truth, spec_.lever_arm_b);
  const nav::Geodetic g = nav::ecef_to_geodetic(r_ea_e);
  const Matrix3d C_e_n = nav::C_e_n(g.latitude, g.longitude);
  const Matrix3d C_n_e = C_e_n.transpose();
  const Vector3d w_r_n = spec_.position_noise.cwiseProduct(draw3(rng_pos_));
  fix.r_ea_e = r_ea_e + C_n_e * (w_r_n + e_c_);
  fix.R_position_e = C_n_e * var_pos_.asDiagonal() * C_e_n;
  fix.has_velocity = spec_.velocity;
  if (spec_.velocity) {
    const Vector3d w_v_n = spec_.velocity_noise.cwiseProduct(draw3(rng_vel_));
    fix.v_ea_e = antenna_velocity(truth, w_ib_b, spec_.lever_arm_b) + C_n_e * w_v_n;
    fix.R_velocity_e = C_n_e * var_vel_.asDiagonal() * C_e_n;
  }
  return fix;
}

}  // namespace navmc::sim
