// `navmc check`: every key of the scenario with the value navmc uses, absent
// keys with their defaults, in the units a navigation engineer reads them in
// (the numbers inside are SI; see scenario.hpp). The block is valid scenario
// YAML: each quantity is written as "<number> <unit>".
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "config/filter_words.hpp"
#include "config/display_units.hpp"
#include "config/scenario.hpp"

namespace navmc::app {

namespace {

using namespace display;

void triad(std::ostream& os, const std::string& ind, const char* name, const sim::SensorSpec& t, const TriadUnits& u) {
  os << ind << name << ":\n";
  const std::string in = ind + "  ";
  os << in << "bias: {sigma: " << v3(t.bias.sigma, u.bias, u.bias_unit) << ", value: " << v3(t.bias.value, u.bias, u.bias_unit)
     << "}\n";
  if (t.bias_instability.correlation_time > 0.0)
    os << in << "bias_instability: {sigma: " << v3(t.bias_instability.sigma, u.bias, u.bias_unit)
       << ", correlation_time: " << q(t.bias_instability.correlation_time, 1.0, "s") << "}\n";
  else
    os << in << "# bias_instability: none\n";
  os << in << "random_walk: " << v3(t.random_walk, u.rw, u.rw_unit) << "\n";
  os << in << "noise: " << v3(t.noise, u.noise, u.noise_unit) << "\n";
  os << in << "scale_factor: {sigma: " << v3(t.scale_factor.sigma, 1e-6, "ppm")
     << ", value: " << v3(t.scale_factor.value, 1e-6, "ppm") << "}\n";
  os << in << "cross_coupling: {sigma: " << m3(t.cross_coupling.sigma, 1e-6, "ppm")
     << ", value: " << m3(t.cross_coupling.value, 1e-6, "ppm") << "}\n";
  os << in << "quantization: " << v3(t.quantization, u.increment, u.increment_unit) << "  # 0: none\n";
  os << in << "range: " << v3(t.range, u.range, u.range_unit) << "  # 0: unlimited\n";
}

void imu(std::ostream& os, const std::string& ind, const sim::ImuSpec& m) {
  os << ind << "rate: " << q(m.rate_hz, 1.0, "Hz") << "\n";
  triad(os, ind, "accel", m.accel, kAccelUnits);
  triad(os, ind, "gyro", m.gyro, kGyroUnits);
  const double dhg = kDeg / 3600.0 / kG0;
  os << ind << "  g_sensitivity: {sigma: " << m3(m.gyro.g_sensitivity.sigma, dhg, "deg/h/g")
     << ", value: " << m3(m.gyro.g_sensitivity.value, dhg, "deg/h/g") << "}\n";
}

void gnss(std::ostream& os, const std::string& ind, const sim::GnssSpec& g) {
  os << ind << "enabled: " << yes(g.enabled) << "\n";
  os << ind << "rate: " << q(g.rate_hz, 1.0, "Hz") << "\n";
  os << ind << "position_noise: " << v3(g.position_noise, 1.0, "m") << "\n";
  os << ind << "velocity: " << yes(g.velocity) << "\n";
  os << ind << "velocity_noise: " << v3(g.velocity_noise, 1.0, "m/s") << "\n";
  os << ind << "lever_arm: " << v3(g.lever_arm_b, 1.0, "m") << "\n";
  if (g.correlated_position_error.correlation_time > 0.0)
    os << ind << "correlated_position_error: {sigma: " << v3(g.correlated_position_error.sigma, 1.0, "m")
       << ", correlation_time: " << q(g.correlated_position_error.correlation_time, 1.0, "s") << "}\n";
  else
    os << ind << "# correlated_position_error: none\n";
  os << ind << "outages: [";
  for (std::size_t i = 0; i < g.outages.size(); ++i)
    os << (i ? ", " : "") << "{start: " << q(g.outages[i].start, 1.0, "s")
       << ", duration: " << q(g.outages[i].duration, 1.0, "s") << "}";
  os << "]\n";
}

void initial(std::ostream& os, const std::string& ind, const InitialErrorSpec& e) {
  os << ind << "attitude: {sigma: " << v3(e.attitude_sigma, kDeg, "deg") << ", value: " << v3(e.attitude_value, kDeg, "deg")
     << "}\n";
  os << ind << "velocity: {sigma: " << v3(e.velocity_sigma, 1.0, "m/s") << ", value: " << v3(e.velocity_value, 1.0, "m/s")
     << "}\n";
  os << ind << "position: {sigma: " << v3(e.position_sigma, 1.0, "m") << ", value: " << v3(e.position_value, 1.0, "m")
     << "}\n";
}

void vehicle(std::ostream& os, const std::string& ind, const sim::VehicleSpec& v) {
  os << ind << "mounting: {sigma: " << v3(v.mounting_sigma, kDeg, "deg")
     << ", value: " << v3(v.mounting_value, kDeg, "deg") << "}  # roll, pitch, yaw of the IMU in the vehicle frame\n";
  os << ind << "constraint_noise: {lateral: " << q(v.lateral_noise, 1.0, "m/s")
     << ", vertical: " << q(v.vertical_noise, 1.0, "m/s") << "}\n";
  os << ind << "stationary_noise: {velocity: " << q(v.zero_velocity_noise, 1.0, "m/s")
     << ", angular_rate: " << q(v.zero_rate_noise, kDeg, "deg/s") << "}\n";
  const sim::OdometerSpec& o = v.odometer;
  if (!o.enabled) {
    os << ind << "# odometer: none\n";
    return;
  }
  os << ind << "odometer:\n";
  const std::string in = ind + "  ";
  os << in << "rate: " << q(o.rate_hz, 1.0, "Hz") << "\n";
  os << in << "lever_arm: " << v3(o.lever_arm_b, 1.0, "m") << "\n";
  os << in << "scale_factor: {sigma: " << q(o.scale_factor_sigma, 1e-2, "%")
     << ", value: " << q(o.scale_factor_value, 1e-2, "%") << "}\n";
  os << in << "noise: " << q(o.noise, 1.0, "m/s") << "\n";
  os << in << "quantization: " << q(o.quantization, 1.0, "m") << "  # 0: none\n";
}

void aiding(std::ostream& os, const std::string& ind, const engine::AidingSpec& a) {
  os << ind << "odometer: " << yes(a.odometer) << "\n";
  os << ind << "nonholonomic: " << yes(a.nonholonomic) << "\n";
  os << ind << "zero_velocity: " << yes(a.zero_velocity) << "\n";
  os << ind << "zero_angular_rate: " << yes(a.zero_angular_rate) << "\n";
  os << ind << "rate: " << q(a.rate_hz, 1.0, "Hz") << "  # NHC, and ZUPT / ZARU with scenario detection\n";
  os << ind << "stationary: {detection: " << words::text_of(a.detection)
     << ", window: " << q(a.detector.window, 1.0, "s") << ", accel_std: " << q(a.detector.accel_std, 1.0, "m/s^2")
     << ", gyro_rate: " << q(a.detector.gyro_rate, kDeg, "deg/s") << "}\n";
}

// "21 states" or "42 states: 15 estimated, 27 considered".
std::string state_summary(const nav::StateLayout& L) {
  std::string t = std::to_string(L.size) + " states";
  if (L.considered() > 0)
    t += ": " + std::to_string(L.estimated) + " estimated, " + std::to_string(L.considered()) + " considered";
  return t;
}

}  // namespace

std::string describe_effective(const Scenario& s) {
  std::ostringstream os;
  os << "# Effective values: every key as navmc uses it, defaults filled in, presets\n"
     << "# expanded (the same YAML keys; numbers converted to the units shown).\n";
  os << "name: " << s.name << "\n";
  os << "duration: " << q(s.duration, 1.0, "s") << "\n";
  os << "trials: " << s.trials << "\n";
  os << "seed: " << s.seed << "\n";
  const sim::StartSpec& st = s.trajectory.start;
  os << "trajectory:\n  start: {latitude: " << q(st.latitude, kDeg, "deg") << ", longitude: " << q(st.longitude, kDeg, "deg")
     << ", height: " << q(st.height, 1.0, "m") << ", heading: " << q(st.heading, kDeg, "deg")
     << ", pitch: " << q(st.pitch, kDeg, "deg") << ", roll: " << q(st.roll, kDeg, "deg")
     << ", speed: " << q(st.speed, 1.0, "m/s") << "}\n";
  os << "  # " << s.trajectory.segments.size() << " segments, " << s.trajectory.waypoints.size() << " waypoints"
     << (s.trajectory.file.empty() ? "" : ", profile " + s.trajectory.file) << " (as written above)\n";
  os << "  transition: " << q(s.trajectory.transition, 1.0, "s") << "\n";
  os << "imu:\n";
  imu(os, "  ", s.imu);
  os << "gnss:\n";
  gnss(os, "  ", s.gnss);
  os << "initial_errors:\n";
  initial(os, "  ", s.initial_errors);
  if (s.vehicle.present) {
    os << "vehicle:\n";
    vehicle(os, "  ", s.vehicle);
  } else {
    os << "# vehicle: none (land-vehicle aiding needs a vehicle: block)\n";
  }
  const FilterSpec& f = s.filter;
  os << "filter:\n"
     << "  architecture: " << words::text_of(f.options.architecture) << "\n"
     << "  states: " << words::text_of(f.options.states) << "  # " << state_summary(nav::state_layout(f.options)) << "\n"
     << "  consider: " << words::consider_text(f.options.consider) << "\n"
     << "  discretization: " << words::text_of(f.options.discretization) << "\n"
     << "  gravity_gradient: " << words::text_of(f.options.gravity_gradient) << "\n"
     << "  bias_model: " << words::text_of(f.options.bias_model)
     << (f.options.bias_model == nav::BiasModel::gauss_markov ? "  # + 6 Gauss-Markov bias states" : "") << "\n"
     << "  integration: " << words::text_of(f.options.integration)
     << (f.options.integration == nav::Integration::tightly_coupled ? "  # + 2 receiver clock states" : "") << "\n"
     << "  covariance_interval: " << f.options.covariance_interval << "\n"
     << "  use_velocity: " << yes(f.use_velocity) << "\n"
     << (f.gate_probability > 0.0 ? "  gate: {probability: " + q(f.gate_probability, 1.0, "") + "}\n"
                                  : std::string("  # gate: off (no innovation gate)\n"))
     << "  aiding:"
     << (f.options.vehicle_states ? "  # + 3 vehicle states (odometer scale factor, mounting pitch and yaw)" : "") << "\n";
  aiding(os, "    ", f.aiding);
  os << "  model:\n    imu:\n";
  imu(os, "      ", f.model_imu);
  os << "    gnss:\n";
  gnss(os, "      ", f.model_gnss);
  os << "    initial_errors:\n";
  initial(os, "      ", f.model_initial);
  if (f.model_vehicle.present) {
    os << "    vehicle:\n";
    vehicle(os, "      ", f.model_vehicle);
  }
  os << "output: {rate: " << q(s.output.rate_hz, 1.0, "Hz") << ", per_trial: " << yes(s.output.per_trial) << "}\n";
  os << "# checks: " << (s.has_checks ? std::to_string(s.checks.size()) + " declared" : std::string("none declared"))
     << " (--check applies the default gate when none are declared)\n";
  return os.str();
}

}  // namespace navmc::app
