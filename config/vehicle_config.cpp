#include "config/vehicle_config.hpp"

#include <string>

#include "config/filter_words.hpp"
#include "config/terms.hpp"
#include "config/units.hpp"
#include "nav/core/constants.hpp"

namespace navmc::app {

namespace {

// A threshold that must be > 0.
double positive(const Node& n, const Dim& d, const char* what) {
  const double v = n.quantity(d);
  if (!(v > 0.0)) n.fail(std::string(what) + " must be > 0");
  return v;
}

sim::OdometerSpec parse_odometer(const Node& n) {
  n.expect_map();
  n.check_keys({"rate", "lever_arm", "scale_factor", "noise", "quantization"});
  sim::OdometerSpec o;
  o.enabled = true;
  o.rate_hz = positive(n["rate"], dims::frequency, "the odometer rate");
  if (auto l = n.get("lever_arm")) o.lever_arm_b = l->vector3(dims::length, false);
  if (auto s = n.get("scale_factor")) {
    scalar_term(*s, dims::none, o.scale_factor_value, o.scale_factor_sigma);
    if (!(o.scale_factor_value > -1.0))
      (*s)["value"].fail("the scale factor must be > -1 (-100 %: the odometer would read no speed)");
  }
  if (auto w = n.get("noise")) o.noise = nonneg_scalar(*w, dims::velocity);
  if (auto q = n.get("quantization")) o.quantization = nonneg_scalar(*q, dims::length);
  return o;
}

}  // namespace

sim::VehicleSpec parse_vehicle(const Node& vehicle) {
  vehicle.expect_map();
  vehicle.check_keys({"mounting", "constraint_noise", "stationary_noise", "odometer"});
  sim::VehicleSpec v;
  v.present = true;
  if (auto m = vehicle.get("mounting")) {
    const sim::VectorTerm t = vector_term(*m, dims::angle);
    v.mounting_sigma = t.sigma;
    v.mounting_value = t.value;
  }
  if (auto c = vehicle.get("constraint_noise")) {
    c->expect_map();
    c->check_keys({"lateral", "vertical"});
    if (auto l = c->get("lateral")) v.lateral_noise = nonneg_scalar(*l, dims::velocity);
    if (auto u = c->get("vertical")) v.vertical_noise = nonneg_scalar(*u, dims::velocity);
  }
  if (auto s = vehicle.get("stationary_noise")) {
    s->expect_map();
    s->check_keys({"velocity", "angular_rate"});
    if (auto u = s->get("velocity")) v.zero_velocity_noise = nonneg_scalar(*u, dims::velocity);
    if (auto w = s->get("angular_rate")) v.zero_rate_noise = nonneg_scalar(*w, dims::angular_rate);
  }
  if (auto o = vehicle.get("odometer")) v.odometer = parse_odometer(*o);
  return v;
}

engine::AidingSpec parse_aiding(const Node& aiding) {
  aiding.expect_map();
  aiding.check_keys({"odometer", "nonholonomic", "zero_velocity", "zero_angular_rate", "rate", "stationary"});
  engine::AidingSpec a;
  if (auto b = aiding.get("odometer")) a.odometer = b->boolean();
  if (auto b = aiding.get("nonholonomic")) a.nonholonomic = b->boolean();
  if (auto b = aiding.get("zero_velocity")) a.zero_velocity = b->boolean();
  if (auto b = aiding.get("zero_angular_rate")) a.zero_angular_rate = b->boolean();
  if (auto r = aiding.get("rate")) a.rate_hz = positive(*r, dims::frequency, "the aiding rate");
  if (auto s = aiding.get("stationary")) {
    s->expect_map();
    s->check_keys({"detection", "window", "accel_std", "gyro_rate"});
    if (auto d = s->get("detection")) a.detection = words::choose(*d, words::kStationaryDetection);
    nav::StationarityThresholds& t = a.detector;
    if (auto w = s->get("window")) t.window = positive(*w, dims::time, "the detection window");
    if (auto f = s->get("accel_std")) t.accel_std = positive(*f, dims::acceleration, "accel_std");
    if (auto g = s->get("gyro_rate")) {
      t.gyro_rate = positive(*g, dims::angular_rate, "gyro_rate");
      // A vehicle at rest measures the Earth rate: a threshold below it never detects a standstill.
      if (!(t.gyro_rate > nav::wgs84::omega_ie))
        g->fail("gyro_rate must be above the Earth rate (7.292115e-5 rad/s = 15.04 deg/h), which a vehicle at rest "
                "measures");
    }
  }
  return a;
}

}  // namespace navmc::app
