#include "config/sensors_config.hpp"

#include <cmath>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "config/terms.hpp"
#include "config/units.hpp"

namespace navmc::app {

namespace fs = std::filesystem;

// --- shared readers (terms.hpp) ---

double quantity_any(const Node& n, const std::vector<Dim>& allowed, int* which) {
  if (!n.is_scalar()) n.fail("expected a value in " + si_unit(allowed.front()) + " (or with a unit)");
  Quantity q;
  try {
    q = parse_quantity(n.string());
  } catch (const UnitError& e) {
    n.fail(e.what());
  }
  if (!q.had_unit) {
    *which = 0;
    return q.value;
  }
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (q.dim == allowed[i]) {
      *which = static_cast<int>(i);
      return q.value;
    }
  }
  std::string list;
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (i > 0) list += " or ";
    list += si_unit(allowed[i]);
  }
  // (built with += : GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&)
  std::string msg = "'";
  msg += n.string();
  msg += "' has unit of ";
  msg += si_unit(q.dim);
  msg += ", expected ";
  msg += list;
  n.fail(msg);
}

double nonneg_scalar(const Node& n, const Dim& d) {
  const double v = n.quantity(d);
  if (!(v >= 0.0)) n.fail("must be >= 0");
  return v;
}

Eigen::Vector3d nonneg_vector(const Node& n, const Dim& d, const char* what) {
  const Eigen::Vector3d v = n.vector3(d);
  if (!((v.array() >= 0.0).all())) n.fail(std::string(what) + " must be >= 0");
  return v;
}

sim::VectorTerm vector_term(const Node& n, const Dim& d) {
  n.expect_map();
  n.check_keys({"sigma", "value"});
  sim::VectorTerm t;
  if (auto s = n.get("sigma")) t.sigma = nonneg_vector(*s, d, "sigma");
  if (auto v = n.get("value")) t.value = v->vector3(d);
  return t;
}

void scalar_term(const Node& n, const Dim& d, double& value, double& sigma) {
  n.expect_map();
  n.check_keys({"sigma", "value"});
  if (auto v = n.get("value")) value = v->quantity(d);
  if (auto v = n.get("sigma")) sigma = nonneg_scalar(*v, d);
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kMaxImuRateHz = 2000.0;

// Vector / matrix readers with a per-element reader.
template <class Elem>
Vector3d vector3_with(const Node& n, Elem elem) {
  if (n.is_scalar()) return Vector3d::Constant(elem(n));
  if (!n.is_sequence() || n.size() != 3) n.fail("expected a value or a list of 3 values");
  Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = elem(n.at(static_cast<std::size_t>(i)));
  return v;
}

template <class Elem>
Matrix3d matrix3_with(const Node& n, Elem elem) {
  if (!n.is_sequence()) n.fail("expected a 3x3 matrix (3 rows of 3 values)");
  Matrix3d M;
  if (n.size() == 9) {
    for (int i = 0; i < 9; ++i) M(i / 3, i % 3) = elem(n.at(static_cast<std::size_t>(i)));
    return M;
  }
  if (n.size() != 3) n.fail("expected a 3x3 matrix (3 rows of 3 values)");
  for (int r = 0; r < 3; ++r) {
    const Node row = n.at(static_cast<std::size_t>(r));
    if (!row.is_sequence() || row.size() != 3) row.fail("expected a row of 3 values");
    for (int c = 0; c < 3; ++c) M(r, c) = elem(row.at(static_cast<std::size_t>(c)));
  }
  return M;
}

void require_nonneg(const Node& n, const Vector3d& v, const char* what) {
  if (!((v.array() >= 0.0).all())) n.fail(std::string(what) + " must be >= 0");
}
void require_nonneg(const Node& n, const Matrix3d& m, const char* what) {
  if (!((m.array() >= 0.0).all())) n.fail(std::string(what) + " must be >= 0");
}

// {sigma: scalar | m3, value: m3}; `off_diagonal` for cross-coupling (zero diagonal).
template <class Elem>
sim::MatrixTerm matrix_term(const Node& n, Elem elem, bool off_diagonal) {
  n.expect_map();
  n.check_keys({"sigma", "value"});
  sim::MatrixTerm t;
  if (auto s = n.get("sigma")) {
    if (s->is_scalar()) {
      t.sigma = Matrix3d::Constant(elem(*s));
      if (off_diagonal) t.sigma.diagonal().setZero();
    } else {
      t.sigma = matrix3_with(*s, elem);
      if (off_diagonal && !t.sigma.diagonal().isZero(0.0))
        s->fail("the diagonal of cross_coupling must be zero (scale factors are set by scale_factor)");
    }
    require_nonneg(*s, t.sigma, "sigma");
  }
  if (auto v = n.get("value")) {
    t.value = matrix3_with(*v, elem);
    if (off_diagonal && !t.value.diagonal().isZero(0.0))
      v->fail("the diagonal of cross_coupling must be zero (scale factors are set by scale_factor)");
  }
  return t;
}

// {sigma: v3, correlation_time: s}, shared by the IMU bias instability and the GNSS correlated error.
void gauss_markov(const Node& n, const Dim& d, Vector3d& sigma, double& correlation_time) {
  n.expect_map();
  n.check_keys({"sigma", "correlation_time"});
  sigma = Vector3d::Zero();
  correlation_time = 0.0;
  if (auto s = n.get("sigma")) sigma = nonneg_vector(*s, d, "sigma");
  if (auto t = n.get("correlation_time")) {
    correlation_time = t->quantity(dims::time);
    if (!(correlation_time > 0.0)) t->fail("correlation_time must be > 0");
  } else if (!sigma.isZero(0.0)) {
    n.fail("a sigma > 0 needs a correlation_time");
  }
}

struct TriadDims {
  Dim bias, random_walk, noise, increment, range;
};

sim::SensorSpec parse_sensor(const Node& n, const TriadDims& d, double rate_hz, bool gyro, sim::MatrixTerm* g_sens) {
  n.expect_map();
  if (gyro) {
    n.check_keys({"bias", "bias_instability", "random_walk", "noise", "scale_factor", "cross_coupling", "quantization",
                  "range", "g_sensitivity"});
  } else {
    n.check_keys({"bias", "bias_instability", "random_walk", "noise", "scale_factor", "cross_coupling", "quantization",
                  "range"});
  }
  sim::SensorSpec s;
  if (auto b = n.get("bias")) s.bias = vector_term(*b, d.bias);
  if (auto b = n.get("bias_instability"))
    gauss_markov(*b, d.bias, s.bias_instability.sigma, s.bias_instability.correlation_time);
  if (auto r = n.get("random_walk")) s.random_walk = nonneg_vector(*r, d.random_walk, "random_walk");
  if (auto w = n.get("noise")) s.noise = nonneg_vector(*w, d.noise, "noise");
  if (auto f = n.get("scale_factor")) s.scale_factor = vector_term(*f, dims::none);
  if (auto c = n.get("cross_coupling")) {
    // dimensionless, or a small angle (misalignment): 1 mrad = 1e-3
    auto elem = [](const Node& e) {
      int which = 0;
      return quantity_any(e, {dims::none, dims::angle}, &which);
    };
    s.cross_coupling = matrix_term(*c, elem, true);
  }
  if (auto q = n.get("quantization")) {
    // the increment step, or the step of a rate output times the interval
    const Dim rate_dim = d.range;
    auto elem = [&](const Node& e) {
      int which = 0;
      const double v = quantity_any(e, {d.increment, rate_dim}, &which);
      return which == 1 ? v / rate_hz : v;
    };
    s.quantization = vector3_with(*q, elem);
    require_nonneg(*q, s.quantization, "quantization");
  }
  if (auto r = n.get("range")) s.range = nonneg_vector(*r, d.range, "range");
  if (gyro) {
    if (auto g = n.get("g_sensitivity")) {
      auto elem = [](const Node& e) { return e.quantity(dims::g_sensitivity); };
      *g_sens = matrix_term(*g, elem, false);
    }
  }
  return s;
}

std::string hz(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v << " Hz";
  return os.str();
}

}  // namespace

sim::ImuSpec parse_imu(const Node& imu) {
  imu.expect_map();
  imu.check_keys({"rate", "preset", "accel", "gyro"});
  sim::ImuSpec spec;
  if (auto p = imu.get("preset")) (void)p->string();  // merged by the caller
  const Node rate = imu["rate"];
  spec.rate_hz = rate.quantity(dims::frequency);
  if (!(spec.rate_hz > 0.0)) rate.fail("the IMU rate must be > 0");
  if (spec.rate_hz > kMaxImuRateHz) rate.fail("the IMU rate must be at most 2 kHz, got " + hz(spec.rate_hz));

  const TriadDims accel{dims::acceleration, dims::accel_random_walk, dims::velocity_random_walk, dims::velocity,
                        dims::acceleration};
  const TriadDims gyro{dims::angular_rate, dims::rate_random_walk, dims::angle_random_walk, dims::angle,
                       dims::angular_rate};
  if (auto a = imu.get("accel")) spec.accel = parse_sensor(*a, accel, spec.rate_hz, false, nullptr);
  if (auto g = imu.get("gyro")) {
    sim::MatrixTerm g_sens;
    static_cast<sim::SensorSpec&>(spec.gyro) = parse_sensor(*g, gyro, spec.rate_hz, true, &g_sens);
    spec.gyro.g_sensitivity = g_sens;
  }
  return spec;
}

namespace {
// Dimensions of the receiver clock's noise PSDs (Groves 14.2.7).
constexpr Dim kPhasePsd{4, -2, 0};      // S_cphi [m^2/s]
constexpr Dim kFrequencyPsd{4, -6, 0};  // S_cf [m^2/s^3]

// The satellite keys of gnss: (solution least_squares): constellation,
// visibility and the per-satellite ranging errors.
void parse_satellites(const Node& gnss, const std::string& scenario_dir, sim::GnssSpec& s) {
  double time_offset = 0.0, longitude_offset = 0.0;
  if (auto t = gnss.get("constellation_time_offset")) time_offset = t->quantity(dims::time);
  if (auto l = gnss.get("constellation_longitude_offset")) longitude_offset = l->quantity(dims::angle);
  s.constellation = sim::nominal_constellation(time_offset, longitude_offset);
  if (auto c = gnss.get("constellation")) {
    if (c->is_scalar()) {
      (void)c->choice({"nominal"});
    } else {
      c->expect_map();
      c->check_keys({"almanac"});
      const Node a = (*c)["almanac"];
      fs::path file = a.string();
      if (file.is_relative() && !scenario_dir.empty()) file = fs::path(scenario_dir) / file;
      if (gnss.has("constellation_longitude_offset"))
        (*gnss.get("constellation_longitude_offset")).fail("a longitude offset applies to the nominal constellation only");
      try {
        s.constellation = sim::read_yuma_almanac(file.string(), time_offset);
      } catch (const std::exception& e) {
        a.fail(e.what());
      }
    }
  }
  if (auto m = gnss.get("elevation_mask"))
    s.visibility.elevation_mask = m->quantity_in(dims::angle, -90.0 * nav::units::deg, 90.0 * nav::units::deg);
  if (auto p = gnss.get("pdop_mask")) {
    s.pdop_mask = p->quantity(dims::none);
    if (!(s.pdop_mask > 0.0)) p->fail("pdop_mask must be > 0");
  }
  if (auto u = gnss.get("urban_canyon")) {
    u->expect_map();
    u->check_keys({"street_width", "building_height"});
    s.visibility.canyon = true;
    const Node w = (*u)["street_width"];
    s.visibility.street_width = w.quantity(dims::length);
    if (!(s.visibility.street_width > 0.0)) w.fail("street_width must be > 0");
    s.visibility.building_height = nonneg_scalar((*u)["building_height"], dims::length);
  }
  sim::RangingErrorSpec& r = s.ranging;
  if (auto v = gnss.get("signal_in_space")) r.sis_sigma = nonneg_scalar(*v, dims::length);
  if (auto v = gnss.get("ionosphere")) r.zenith_iono_sigma = nonneg_scalar(*v, dims::length);
  if (auto v = gnss.get("troposphere")) r.zenith_tropo_sigma = nonneg_scalar(*v, dims::length);
  if (auto v = gnss.get("code_noise")) r.code_noise_sigma = nonneg_scalar(*v, dims::length);
  if (auto v = gnss.get("range_rate_noise")) r.range_rate_noise_sigma = nonneg_scalar(*v, dims::velocity);
  if (auto m = gnss.get("multipath")) {
    m->expect_map();
    m->check_keys({"sigma", "correlation_time"});
    if (auto v = m->get("sigma")) r.multipath.sigma = nonneg_scalar(*v, dims::length);
    if (auto t = m->get("correlation_time")) {
      r.multipath.correlation_time = t->quantity(dims::time);
      if (!(r.multipath.correlation_time > 0.0)) t->fail("correlation_time must be > 0");
    } else if (r.multipath.sigma > 0.0) {
      m->fail("a sigma > 0 needs a correlation_time");
    }
  }
  if (auto c = gnss.get("receiver_clock")) {
    c->expect_map();
    c->check_keys({"offset", "drift", "phase_psd", "frequency_psd"});
    if (auto o = c->get("offset")) scalar_term(*o, dims::length, r.clock.offset, r.clock.offset_sigma);
    if (auto d = c->get("drift")) scalar_term(*d, dims::velocity, r.clock.drift, r.clock.drift_sigma);
    if (auto p = c->get("phase_psd")) r.clock.phase_psd = nonneg_scalar(*p, kPhasePsd);
    if (auto f = c->get("frequency_psd")) r.clock.frequency_psd = nonneg_scalar(*f, kFrequencyPsd);
  }
}
}  // namespace

sim::GnssSpec parse_gnss(const Node& gnss, const std::string& scenario_dir) {
  gnss.expect_map();
  gnss.check_keys({"enabled", "rate", "position_noise", "velocity_noise", "velocity", "lever_arm", "outages",
                   "correlated_position_error", "solution", "constellation", "constellation_time_offset",
                   "constellation_longitude_offset", "elevation_mask", "pdop_mask", "urban_canyon", "signal_in_space",
                   "ionosphere", "troposphere", "code_noise", "range_rate_noise", "multipath", "receiver_clock"});
  sim::GnssSpec s;
  if (auto e = gnss.get("enabled")) s.enabled = e->boolean();
  if (auto v = gnss.get("velocity")) s.velocity = v->boolean();
  if (auto so = gnss.get("solution"))
    s.solution = so->choice({"fix", "least_squares"}) == "fix" ? sim::GnssSolution::fix
                                                               : sim::GnssSolution::least_squares;
  if (s.enabled || gnss.has("rate")) {
    const Node rate = gnss["rate"];
    s.rate_hz = rate.quantity(dims::frequency);
    if (!(s.rate_hz > 0.0)) rate.fail("the GNSS rate must be > 0");
  }
  const bool fix = !s.uses_satellites();
  if ((s.enabled && fix) || gnss.has("position_noise"))
    s.position_noise = nonneg_vector(gnss["position_noise"], dims::length, "position_noise");
  if ((s.enabled && fix && s.velocity) || gnss.has("velocity_noise"))
    s.velocity_noise = nonneg_vector(gnss["velocity_noise"], dims::velocity, "velocity_noise");
  if (s.uses_satellites()) {
    parse_satellites(gnss, scenario_dir, s);
  } else {
    for (const char* key : {"constellation", "constellation_time_offset", "constellation_longitude_offset",
                            "elevation_mask", "pdop_mask", "urban_canyon", "signal_in_space", "ionosphere", "troposphere",
                            "code_noise", "range_rate_noise", "multipath", "receiver_clock"})
      if (auto k = gnss.get(key)) k->fail(std::string(key) + " needs gnss.solution: least_squares (satellites)");
  }
  if (auto l = gnss.get("lever_arm")) s.lever_arm_b = l->vector3(dims::length, false);
  if (auto c = gnss.get("correlated_position_error"))
    gauss_markov(*c, dims::length, s.correlated_position_error.sigma, s.correlated_position_error.correlation_time);
  if (auto o = gnss.get("outages")) {
    if (!o->is_sequence()) o->fail("expected a list of {start, duration}");
    for (std::size_t i = 0; i < o->size(); ++i) {
      const Node w = o->at(i);
      w.expect_map();
      w.check_keys({"start", "duration"});
      sim::GnssOutage out;
      out.start = w["start"].quantity(dims::time);
      if (!(out.start >= 0.0)) w["start"].fail("an outage cannot start before the run (start >= 0)");
      out.duration = w["duration"].quantity(dims::time);
      if (!(out.duration > 0.0)) w["duration"].fail("an outage duration must be > 0");
      s.outages.push_back(out);
    }
  }
  return s;
}

void validate_gnss(const sim::GnssSpec& s, const Node& gnss, double imu_rate_hz, double duration_s) {
  if (!s.enabled) return;
  const Node rate = gnss["rate"];
  if (s.rate_hz > imu_rate_hz * (1.0 + 1e-9))
    rate.fail("the GNSS rate " + hz(s.rate_hz) + " is above the IMU rate " + hz(imu_rate_hz));
  const double ratio = imu_rate_hz / s.rate_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    rate.fail("the IMU rate " + hz(imu_rate_hz) + " must be an integer multiple of the GNSS rate " + hz(s.rate_hz) +
              " (fixes fall on IMU samples)");
  if (s.outages.empty()) return;
  const Node outages = gnss["outages"];
  for (std::size_t i = 0; i < s.outages.size(); ++i) {
    const sim::GnssOutage& a = s.outages[i];
    if (a.start >= duration_s) {
      std::ostringstream os;
      os << "outage starts at " << a.start << " s, at or after the end of the run (" << duration_s << " s)";
      outages.at(i)["start"].fail(os.str());
    }
    for (std::size_t j = 0; j < i; ++j) {
      const sim::GnssOutage& b = s.outages[j];
      if (a.start < b.start + b.duration && b.start < a.start + a.duration)
        outages.at(i).fail("outage " + std::to_string(i + 1) + " overlaps outage " + std::to_string(j + 1));
    }
  }
}

}  // namespace navmc::app
