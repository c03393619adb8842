#include "sim/vehicle/vehicle_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/aiding/land_vehicle.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"

namespace navmc::sim {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

// Stream use: `rng` is the trial's stream::vehicle stream (top level, as the
// Odometer receives it); the draws come from its sub-stream
// vehicle_sub::turn_on, so `rng` itself is not advanced. This is the pattern of
// draw_imu_errors (one stream owned by the turn-on draws alone, consumed in a
// fixed layout), with the vehicle's turn-on stream being a sub-stream.
// Layout: 3 mounting normals (roll, pitch, yaw), then 1 scale-factor normal,
// always drawn, so a zero sigma never shifts a later draw.
VehicleErrors draw_vehicle_errors(const VehicleSpec& spec, Rng& rng) {
  require((spec.mounting_sigma.array() >= 0.0).all() && spec.mounting_sigma.allFinite() &&
              spec.mounting_value.allFinite(),
          "VehicleSpec: mounting sigma must be >= 0 and values finite");
  require(nonneg(spec.odometer.scale_factor_sigma) && std::isfinite(spec.odometer.scale_factor_value),
          "VehicleSpec: odometer scale_factor sigma must be >= 0 and value finite");
  Rng turn_on = rng.substream(vehicle_sub::turn_on);
  Vector3d n;
  n(0) = turn_on.normal();
  n(1) = turn_on.normal();
  n(2) = turn_on.normal();
  const double n_s = turn_on.normal();

  VehicleErrors e;
  e.mounting = spec.mounting_value + spec.mounting_sigma.cwiseProduct(n);
  e.C_b_v = nav::mounting_dcm(e.mounting);
  e.odometer_scale_factor = spec.odometer.scale_factor_value + spec.odometer.scale_factor_sigma * n_s;
  return e;
}

Odometer::Odometer(const OdometerSpec& spec, double scale_factor, const Rng& vehicle_stream)
    : spec_(spec), scale_factor_(scale_factor), rng_(vehicle_stream.substream(vehicle_sub::odometer)) {
  require(spec.rate_hz > 0.0 && std::isfinite(spec.rate_hz), "OdometerSpec: rate must be > 0");
  require(nonneg(spec.noise), "OdometerSpec: noise must be >= 0");
  require(nonneg(spec.quantization), "OdometerSpec: quantization must be >= 0");
  require(std::isfinite(scale_factor), "Odometer: scale factor must be finite");
}

// Error model of a wheel odometer: scale factor, white noise, and the pulse
// count of an incremental encoder whose fractional pulse carries over to the
// next interval (Groves 2013, sec. 6.3, odometry: scale-factor error and
// quantization of a pulse-counting wheel sensor). One normal per output is
// always drawn (vehicle_sub::odometer), whatever the spec.
double Odometer::measure(double u_x, double T) {
  if (!(T > 0.0) || !std::isfinite(T)) throw std::invalid_argument("Odometer::measure: interval must be > 0");
  const double w = rng_.normal();
  const double speed = (1.0 + scale_factor_) * u_x + spec_.noise * w;
  const double q = spec_.quantization;
  if (q == 0.0) return speed;
  // Distance the wheel covered this interval plus the fraction of a pulse left
  // over from earlier intervals; whole pulses are reported, the rest carried.
  // trunc (toward zero) keeps reverse driving symmetric: speed -> -speed gives
  // exactly the negated outputs; for d >= 0 it is floor.
  const double d = speed * T + carried_;
  const double pulses = std::trunc(d / q);
  carried_ = d - pulses * q;
  return pulses * q / T;
}

// At rest relative to the Earth: v_eb_e = 0 and w_eb_b = w_ib_b - C_e_b w_ie_e = 0
// (w_ib_b = w_ie_b + w_eb_b, Groves sec. 2.5).
std::vector<StationaryInterval> stationary_intervals(const Truth& truth, double speed_tolerance,
                                                     double rate_tolerance) {
  require(nonneg(speed_tolerance) && nonneg(rate_tolerance),
          "stationary_intervals: tolerances must be finite and >= 0");
  std::vector<StationaryInterval> out;
  const std::int64_t K = truth.epochs();
  const Vector3d w_ie_e = nav::omega_ie_e();
  auto at_rest = [&](std::int64_t k) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (!(truth.v_eb_e[i].norm() <= speed_tolerance)) return false;
    const Vector3d w_eb_b = truth.w_ib_b[i] - truth.C_b_e(k).transpose() * w_ie_e;
    return w_eb_b.norm() <= rate_tolerance;
  };
  std::int64_t run_start = -1;  // first epoch of the current run of rest, -1 when moving
  for (std::int64_t k = 0; k <= K; ++k) {
    const bool rest = k < K && at_rest(k);
    if (rest && run_start < 0) run_start = k;
    if (!rest && run_start >= 0) {
      if (k - 1 > run_start) out.push_back({truth.time(run_start), truth.time(k - 1)});  // >= 2 epochs
      run_start = -1;
    }
  }
  return out;
}

}  // namespace navmc::sim
