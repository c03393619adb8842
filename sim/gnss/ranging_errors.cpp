#include "sim/gnss/ranging_errors.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace navmc::sim {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("RangingErrorSpec: " + what);
}
bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

/// Obliquity factor 1 / sqrt(1 - a cos^2 el) of a thin shell, Groves (9.79)/(9.80).
double obliquity(double a, double elevation) {
  const double c = std::cos(elevation);
  return 1.0 / std::sqrt(1.0 - a * c * c);
}
constexpr double kIonoShell = 0.899;   // Groves (9.79)
constexpr double kTropoShell = 0.998;  // Groves (9.80)
}  // namespace

void check_ranging_error_spec(const RangingErrorSpec& s) {
  require(nonneg(s.sis_sigma), "sis_sigma must be >= 0");
  require(nonneg(s.zenith_iono_sigma), "zenith_iono_sigma must be >= 0");
  require(nonneg(s.zenith_tropo_sigma), "zenith_tropo_sigma must be >= 0");
  require(nonneg(s.code_noise_sigma), "code_noise_sigma must be >= 0");
  require(nonneg(s.range_rate_noise_sigma), "range_rate_noise_sigma must be >= 0");
  require(nonneg(s.multipath.sigma), "multipath.sigma must be >= 0");
  require(s.multipath.sigma == 0.0 || (s.multipath.correlation_time > 0.0 && std::isfinite(s.multipath.correlation_time)),
          "multipath.correlation_time must be > 0 when multipath.sigma > 0");
  require(std::isfinite(s.clock.offset) && std::isfinite(s.clock.drift), "clock offset and drift must be finite");
  require(nonneg(s.clock.offset_sigma) && nonneg(s.clock.drift_sigma), "clock sigmas must be >= 0");
  require(nonneg(s.clock.phase_psd) && nonneg(s.clock.frequency_psd), "clock PSDs must be >= 0");
}

double iono_mapping(double elevation) { return obliquity(kIonoShell, elevation); }
double tropo_mapping(double elevation) { return obliquity(kTropoShell, elevation); }

double pseudorange_variance(const RangingErrorSpec& s, double el) {
  const double iono = s.zenith_iono_sigma * iono_mapping(el);
  const double tropo = s.zenith_tropo_sigma * tropo_mapping(el);
  return s.sis_sigma * s.sis_sigma + iono * iono + tropo * tropo + s.code_noise_sigma * s.code_noise_sigma +
         s.multipath.sigma * s.multipath.sigma;
}

double pseudo_range_rate_variance(const RangingErrorSpec& s) {
  return s.range_rate_noise_sigma * s.range_rate_noise_sigma;
}

void ranging_variances(const RangingErrorSpec& s, int count, const std::array<double, nav::kMaxSatellites>& el,
                       nav::RangingVariances& out) {
  const double var_rate = pseudo_range_rate_variance(s);
  for (int j = 0; j < count; ++j) {
    const auto u = static_cast<std::size_t>(j);
    out.pseudorange[u] = pseudorange_variance(s, el[u]);
    out.pseudo_range_rate[u] = var_rate;
  }
}

Eigen::Matrix2d clock_process_noise(const ReceiverClockSpec& c, double dt) {
  Eigen::Matrix2d Q;
  Q(0, 0) = c.phase_psd * dt + c.frequency_psd * dt * dt * dt / 3.0;
  Q(0, 1) = Q(1, 0) = c.frequency_psd * dt * dt / 2.0;
  Q(1, 1) = c.frequency_psd * dt;
  return Q;
}

RangingReceiver::RangingReceiver(const RangingErrorSpec& spec, const Rng& noise)
    : spec_(spec),
      rng_sis_(noise.substream(ranging_sub::sis)),
      rng_iono_(noise.substream(ranging_sub::iono)),
      rng_tropo_(noise.substream(ranging_sub::tropo)),
      rng_code_(noise.substream(ranging_sub::code)),
      rng_rate_(noise.substream(ranging_sub::range_rate)),
      rng_mp_(noise.substream(ranging_sub::multipath)),
      rng_clock_(noise.substream(ranging_sub::clock_noise)) {
  check_ranging_error_spec(spec);
  Rng init = noise.substream(ranging_sub::clock_initial);
  const double n_offset = init.normal();
  const double n_drift = init.normal();
  clock_offset_ = spec.clock.offset + spec.clock.offset_sigma * n_offset;
  clock_drift_ = spec.clock.drift + spec.clock.drift_sigma * n_drift;
}

void RangingReceiver::propagate_clock(double dt) {
  const ReceiverClockSpec& c = spec_.clock;
  clock_offset_ += clock_drift_ * dt;  // Phi = [[1, dt], [0, 1]]
  if (c.phase_psd + c.frequency_psd > 0.0) {
    const double n_f = rng_clock_.normal();
    const double n_phi = rng_clock_.normal();
    const double q_d = std::sqrt(c.frequency_psd * dt) * n_f;
    const double q_b = 0.5 * dt * q_d + std::sqrt(c.phase_psd * dt + c.frequency_psd * dt * dt * dt / 12.0) * n_phi;
    clock_offset_ += q_b;
    clock_drift_ += q_d;
  }
}

void RangingReceiver::measure(double t, const Eigen::Vector3d& r_ea_e, const Eigen::Vector3d& v_ea_e,
                              const nav::SatelliteSet& sats, const std::array<double, nav::kMaxSatellites>& el,
                              nav::RangingMeasurements& out) {
  if (!(t >= t_last_)) throw std::logic_error("RangingReceiver::measure: time went backwards");
  if (sats.count < 0 || sats.count > nav::kMaxSatellites)
    throw std::invalid_argument("RangingReceiver::measure: satellite count out of range");
  for (int j = 0; j < sats.count; ++j) {  // validate before any draw, so a bad call changes nothing
    const int id = sats.sat[j].id;
    if (id < 0 || id >= kMaxSatelliteId)
      throw std::out_of_range("RangingReceiver::measure: satellite id " + std::to_string(id) + " outside [0, " +
                              std::to_string(kMaxSatelliteId) + ")");
    for (int i = 0; i < j; ++i)
      if (sats.sat[i].id == id)
        throw std::invalid_argument("RangingReceiver::measure: satellite id " + std::to_string(id) + " repeated");
  }

  if (t > t_last_) propagate_clock(t - t_last_);
  t_last_ = t;

  const MultipathSpec& mp = spec_.multipath;
  const bool mp_on = mp.sigma > 0.0;
  out.count = sats.count;
  for (int j = 0; j < sats.count; ++j) {
    const nav::SatelliteState& s = sats.sat[j];
    SatelliteErrors& e = sat_[static_cast<std::size_t>(s.id)];
    if (e.last_call != calls_ - 1) {  // a new pass: draw the per-pass terms
      e.sis = spec_.sis_sigma > 0.0 ? spec_.sis_sigma * rng_sis_.normal() : 0.0;
      e.n_iono = spec_.zenith_iono_sigma > 0.0 ? rng_iono_.normal() : 0.0;
      e.n_tropo = spec_.zenith_tropo_sigma > 0.0 ? rng_tropo_.normal() : 0.0;
      e.multipath = mp_on ? mp.sigma * rng_mp_.normal() : 0.0;  // stationary start
    } else if (mp_on) {  // continuing pass: exact Gauss-Markov step over the actual gap
      const double dt = t - e.t_last;
      const double phi = std::exp(-dt / mp.correlation_time);
      const double drive = std::sqrt(-std::expm1(-2.0 * dt / mp.correlation_time));
      e.multipath = phi * e.multipath + mp.sigma * drive * rng_mp_.normal();
    }
    e.last_call = calls_;
    e.t_last = t;

    const double w_code = spec_.code_noise_sigma > 0.0 ? spec_.code_noise_sigma * rng_code_.normal() : 0.0;
    const double v_rate =
        spec_.range_rate_noise_sigma > 0.0 ? spec_.range_rate_noise_sigma * rng_rate_.normal() : 0.0;
    const double el_j = el[static_cast<std::size_t>(j)];
    const double delay = e.sis + spec_.zenith_iono_sigma * iono_mapping(el_j) * e.n_iono +
                         spec_.zenith_tropo_sigma * tropo_mapping(el_j) * e.n_tropo + e.multipath;
    const nav::RangingPrediction p = nav::predict_ranging(s, r_ea_e, v_ea_e, clock_offset_, clock_drift_);
    out.pseudorange[static_cast<std::size_t>(j)] = p.pseudorange + delay + w_code;
    out.pseudo_range_rate[static_cast<std::size_t>(j)] = p.pseudo_range_rate + v_rate;
  }
  ++calls_;
}

}  // namespace navmc::sim
