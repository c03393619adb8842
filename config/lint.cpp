#include "config/lint.hpp"

#include <cmath>
#include <cstdio>

#include "config/filter_words.hpp"
#include "config/display_units.hpp"

namespace navmc::app {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using namespace display;

// Four significant digits: a lint line is read, not reloaded.
std::string num(double si, double factor, const char* unit) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g %s", si / factor, unit);
  return buf;
}

std::string vec(const Vector3d& v, double factor, const char* unit) {
  if (v(0) == v(1) && v(1) == v(2)) return num(v(0), factor, unit);
  std::string s = "[";
  for (int i = 0; i < 3; ++i) s += (i ? ", " : "") + num(v(i), factor, unit);
  return s + "]";
}

// 1-sigma a trial's value + sigma n has about zero, as the filter sees it.
Vector3d rms(const sim::VectorTerm& t) { return (t.sigma.cwiseAbs2() + t.value.cwiseAbs2()).cwiseSqrt(); }
Matrix3d rms(const sim::MatrixTerm& t) { return (t.sigma.cwiseAbs2() + t.value.cwiseAbs2()).cwiseSqrt(); }

// The filter believes less than the truth on some axis (1e-9 relative slack).
bool less(const Vector3d& model, const Vector3d& truth) {
  return ((model.array() < truth.array() * (1.0 - 1e-9))).any();
}
bool less(double model, double truth) { return model < truth * (1.0 - 1e-9); }

std::string believes_less(const std::string& model_key, const std::string& model, const std::string& truth) {
  return ": the filter believes less than the truth (" + model_key + ": " + model + " against " + truth +
         "): expect overconfidence";
}

// The filter estimates or considers the term.
bool in_filter(const FilterSpec& f, unsigned term) {
  return ((nav::estimated_terms(f.options.states) | f.options.consider) & term) != 0;
}

std::string states_text(const FilterSpec& f) {
  return "filter.states: " + std::string(words::text_of(f.options.states)) +
         ", filter.consider: " + words::consider_text(f.options.consider);
}

void triad(const char* name, const sim::SensorSpec& T, const sim::SensorSpec& M, const TriadUnits& u,
           const FilterSpec& f, std::vector<std::string>& out) {
  const std::string key = std::string("imu.") + name;
  const std::string model = std::string("filter.model.imu.") + name;
  const bool accel = std::string(name) == "accel";
  if (less(rms(M.bias), rms(T.bias)))
    out.push_back(key + ".bias" +
                  believes_less(model + ".bias", vec(rms(M.bias), u.bias, u.bias_unit), vec(rms(T.bias), u.bias, u.bias_unit)));
  const auto& Ti = T.bias_instability;
  if ((Ti.sigma.array() > 0.0).any()) {
    if (less(M.bias_instability.sigma, Ti.sigma))
      out.push_back(key + ".bias_instability" +
                    believes_less(model + ".bias_instability.sigma", vec(M.bias_instability.sigma, u.bias, u.bias_unit),
                                  vec(Ti.sigma, u.bias, u.bias_unit)));
    if (f.options.bias_model == nav::BiasModel::random_walk)
      out.push_back(key + ".bias_instability: Gauss-Markov in the truth (" + vec(Ti.sigma, u.bias, u.bias_unit) + ", " +
                    num(Ti.correlation_time, 1.0, "s") +
                    "), a random walk of PSD 2 sigma^2 / tau in the filter (filter.bias_model: random_walk): the "
                    "filter's bias variance grows without bound where the truth's stays at sigma^2");
  }
  if (less(M.random_walk, T.random_walk))
    out.push_back(key + ".random_walk" + believes_less(model + ".random_walk", vec(M.random_walk, u.rw, u.rw_unit),
                                                       vec(T.random_walk, u.rw, u.rw_unit)));
  if (less(M.noise, T.noise))
    out.push_back(key + ".noise" + believes_less(model + ".noise", vec(M.noise, u.noise, u.noise_unit),
                                                 vec(T.noise, u.noise, u.noise_unit)));
  if ((rms(T.scale_factor).array() > 0.0).any()) {
    if (!in_filter(f, nav::kScaleFactorTerms))
      out.push_back(key + ".scale_factor: in the truth (1-sigma " + vec(rms(T.scale_factor), 1e-6, "ppm") +
                    "), not in the filter (" + states_text(f) + "): expect overconfidence " +
                    (accel ? "under acceleration and at rest (the scale factor times g acts as an unmodelled bias)"
                           : "in turns"));
    else if (less(rms(M.scale_factor), rms(T.scale_factor)))
      out.push_back(key + ".scale_factor" + believes_less(model + ".scale_factor", vec(rms(M.scale_factor), 1e-6, "ppm"),
                                                          vec(rms(T.scale_factor), 1e-6, "ppm")));
  }
  const double cc = rms(T.cross_coupling).maxCoeff();
  if (cc > 0.0) {
    if (!in_filter(f, nav::kCrossCouplingTerms))
      out.push_back(key + ".cross_coupling: in the truth (largest 1-sigma " + num(cc, 1e-6, "ppm") +
                    "), not in the filter (" + states_text(f) + "): expect overconfidence " +
                    (accel ? "under acceleration and at rest (cross-coupling times g acts as an unmodelled bias)"
                           : "in turns"));
    else if (less(rms(M.cross_coupling).maxCoeff(), cc))
      out.push_back(key + ".cross_coupling" + believes_less(model + ".cross_coupling",
                                                            num(rms(M.cross_coupling).maxCoeff(), 1e-6, "ppm"),
                                                            num(cc, 1e-6, "ppm")) +
                    " (largest element)");
  }
  if ((T.quantization.array() > 0.0).any())
    out.push_back(key + ".quantization: in the truth (step " + vec(T.quantization, u.increment, u.increment_unit) +
                  " per increment, the residual carried), not in the filter's noise model: its error stays within one "
                  "step and does not accumulate");
  if ((T.range.array() > 0.0).any())
    out.push_back(key + ".range: the truth saturates at " + vec(T.range, u.range, u.range_unit) +
                  ", the filter does not know it (the summary counts saturated samples)");
}

}  // namespace

std::vector<std::string> model_mismatches(const Scenario& s) {
  std::vector<std::string> out;
  const FilterSpec& f = s.filter;
  triad("accel", s.imu.accel, f.model_imu.accel, kAccelUnits, f, out);
  triad("gyro", s.imu.gyro, f.model_imu.gyro, kGyroUnits, f, out);
  // G_g, unless estimated or considered. Its largest row norm times g is the
  // gyro bias it makes at rest in the worst orientation.
  const Matrix3d G = rms(s.imu.gyro.g_sensitivity);
  if (G.maxCoeff() > 0.0) {
    const double at_rest = G.rowwise().norm().maxCoeff() * kG0;
    if (!in_filter(f, nav::kGSensitivityTerms))
      out.push_back("imu.gyro.g_sensitivity: in the truth (largest 1-sigma " +
                    num(G.maxCoeff(), kDeg / 3600.0 / kG0, "deg/h/g") + "), not in the filter (" + states_text(f) +
                    "): at rest it acts as a gyro bias of up to " + num(at_rest, kDeg / 3600.0, "deg/h") +
                    " outside the filter's bias prior; expect overconfidence");
    else if (less(rms(f.model_imu.gyro.g_sensitivity).maxCoeff(), G.maxCoeff()))
      out.push_back("imu.gyro.g_sensitivity" +
                    believes_less("filter.model.imu.gyro.g_sensitivity",
                                  num(rms(f.model_imu.gyro.g_sensitivity).maxCoeff(), kDeg / 3600.0 / kG0, "deg/h/g"),
                                  num(G.maxCoeff(), kDeg / 3600.0 / kG0, "deg/h/g")) +
                    " (largest element)");
  }
  if (s.gnss.enabled) {
    const sim::GnssSpec &T = s.gnss, &M = f.model_gnss;
    if (less(M.position_noise, T.position_noise))
      out.push_back("gnss.position_noise" + believes_less("filter.model.gnss.position_noise", vec(M.position_noise, 1.0, "m"),
                                                          vec(T.position_noise, 1.0, "m")));
    if (f.use_velocity && T.velocity && less(M.velocity_noise, T.velocity_noise))
      out.push_back("gnss.velocity_noise" + believes_less("filter.model.gnss.velocity_noise",
                                                          vec(M.velocity_noise, 1.0, "m/s"),
                                                          vec(T.velocity_noise, 1.0, "m/s")));
    const auto& Tc = T.correlated_position_error;
    if ((Tc.sigma.array() > 0.0).any()) {
      if (less(M.correlated_position_error.sigma, Tc.sigma))
        out.push_back("gnss.correlated_position_error" +
                      believes_less("filter.model.gnss.correlated_position_error.sigma",
                                    vec(M.correlated_position_error.sigma, 1.0, "m"), vec(Tc.sigma, 1.0, "m")));
      out.push_back("gnss.correlated_position_error: correlated over " + num(Tc.correlation_time, 1.0, "s") +
                    " in the truth, white in the filter (its variance is added to R): consecutive fixes' errors are "
                    "not independent as the filter assumes");
    }
    if (T.uses_satellites()) {
      // The per-satellite terms (sim/gnss/ranging_errors.hpp): constant over
      // a pass or Gauss-Markov in the truth; the filter (or the receiver's
      // weights) counts their variance as white at every epoch.
      const sim::RangingErrorSpec& r = T.ranging;
      const std::pair<const char*, double> per_pass[] = {{"gnss.signal_in_space", r.sis_sigma},
                                                         {"gnss.ionosphere", r.zenith_iono_sigma},
                                                         {"gnss.troposphere", r.zenith_tropo_sigma}};
      const char* how = f.options.integration == nav::Integration::tightly_coupled
                            ? "white in the filter (its variance is added to each pseudo-range's R)"
                            : "white in the filter (the receiver's fix covariance counts it as white)";
      for (const auto& [key, sigma] : per_pass)
        if (sigma > 0.0)
          out.push_back(std::string(key) + ": constant over each satellite's pass in the truth (1-sigma " +
                        num(sigma, 1.0, "m") + (std::string(key) == "gnss.signal_in_space" ? "" : " at zenith") +
                        "), " + how + ": the errors of consecutive epochs are not independent; expect overconfidence "
                        "in position");
      if (r.multipath.sigma > 0.0)
        out.push_back("gnss.multipath: Gauss-Markov over " + num(r.multipath.correlation_time, 1.0, "s") +
                      " in the truth (1-sigma " + num(r.multipath.sigma, 1.0, "m") + "), " + how);
    }
    if ((M.lever_arm_b - T.lever_arm_b).cwiseAbs().maxCoeff() > 1e-9)
      out.push_back("gnss.lever_arm: the filter's (filter.model.gnss.lever_arm) differs from the truth's by " +
                    vec(M.lever_arm_b - T.lever_arm_b, 1.0, "m") + " (body axes)");
  }
  const InitialErrorSpec &Ti = s.initial_errors, &Mi = f.model_initial;
  auto initial = [&](const char* name, const Vector3d& ts, const Vector3d& tv, const Vector3d& ms, const Vector3d& mv,
                     double factor, const char* unit) {
    const Vector3d t = (ts.cwiseAbs2() + tv.cwiseAbs2()).cwiseSqrt(), m = (ms.cwiseAbs2() + mv.cwiseAbs2()).cwiseSqrt();
    if (less(m, t))
      out.push_back(std::string("initial_errors.") + name +
                    believes_less(std::string("filter.model.initial_errors.") + name, vec(m, factor, unit),
                                  vec(t, factor, unit)));
  };
  initial("attitude", Ti.attitude_sigma, Ti.attitude_value, Mi.attitude_sigma, Mi.attitude_value, kDeg, "deg");
  initial("velocity", Ti.velocity_sigma, Ti.velocity_value, Mi.velocity_sigma, Mi.velocity_value, 1.0, "m/s");
  initial("position", Ti.position_sigma, Ti.position_value, Mi.position_sigma, Mi.position_value, 1.0, "m");
  return out;
}

}  // namespace navmc::app
