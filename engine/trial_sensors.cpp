#include "engine/trial_sensors.hpp"

#include "engine/trial.hpp"
#include "nav/aiding/land_vehicle.hpp"
#include "nav/core/earth.hpp"

namespace navmc::engine {

namespace {
// Three normals in order x, y, z (a constructor's arguments have no order).
Eigen::Vector3d normal3(sim::Rng& rng) {
  Eigen::Vector3d n;
  n.x() = rng.normal();
  n.y() = rng.normal();
  n.z() = rng.normal();
  return n;
}
}  // namespace

TrialSensors::TrialSensors(const Scenario& s, const sim::Truth& truth, std::int64_t trial)
    : s_(s), truth_(truth),
      rng_init_(s.seed, static_cast<std::uint64_t>(trial), sim::stream::initial_errors),
      rng_imu_const_(s.seed, static_cast<std::uint64_t>(trial), sim::stream::imu_turn_on),
      rng_imu_run_(s.seed, static_cast<std::uint64_t>(trial), sim::stream::imu_in_run),
      rng_gnss_(s.seed, static_cast<std::uint64_t>(trial), sim::stream::gnss_noise),
      rng_sat_(s.seed, static_cast<std::uint64_t>(trial), sim::stream::gnss_satellites),
      rng_vehicle_(s.seed, static_cast<std::uint64_t>(trial), sim::stream::vehicle),
      rng_constraint_(rng_vehicle_.substream(sim::vehicle_sub::constraint)),
      rng_stationary_(rng_vehicle_.substream(sim::vehicle_sub::stationary)),
      imu_(s.imu, sim::draw_imu_errors(s.imu, rng_imu_const_), 1.0 / s.imu.rate_hz, rng_imu_run_),
      gnss_(s.gnss, rng_gnss_),
      sat_rx_(s.gnss, s.filter.model_gnss.ranging, rng_sat_),
      vehicle_(sim::draw_vehicle_errors(s.vehicle, rng_vehicle_)),
      odometer_(s.vehicle.odometer, vehicle_.odometer_scale_factor, rng_vehicle_) {}

nav::NavState TrialSensors::initial_ins() {
  const nav::NavState truth0 = truth_.state(0);
  const nav::Geodetic g0 = nav::ecef_to_geodetic(truth0.r_eb_e);
  return draw_initial_ins(s_.initial_errors, truth0, nav::C_e_n(g0.latitude, g0.longitude), rng_init_);
}

sim::GnssFix TrialSensors::fix(std::int64_t k, double t) {
  return gnss_.measure(t, truth_.state(k), truth_.w_ib_b[static_cast<std::size_t>(k)]);
}

bool TrialSensors::satellite_fix(std::int64_t k, double t, const nav::SatelliteSet& visible,
                                 const std::array<double, nav::kMaxSatellites>& elevations, sim::GnssFix& out) {
  return sat_rx_.measure(t, truth_.state(k), truth_.w_ib_b[static_cast<std::size_t>(k)], visible, elevations, out);
}

const nav::RangingMeasurements& TrialSensors::ranges(std::int64_t k, double t, const nav::SatelliteSet& visible,
                                                     const std::array<double, nav::kMaxSatellites>& elevations) {
  return sat_rx_.measure_ranges(t, truth_.state(k), truth_.w_ib_b[static_cast<std::size_t>(k)], visible, elevations);
}

Eigen::Vector3d TrialSensors::wheel_velocity_v(std::int64_t k) const {
  return nav::wheel_velocity_v(truth_.state(k), truth_.w_ib_b[static_cast<std::size_t>(k)],
                               s_.vehicle.odometer.lever_arm_b, vehicle_.C_b_v);
}

Eigen::Vector2d TrialSensors::nonholonomic(const Eigen::Vector3d& u_v) {
  // The vertical draw comes first: the order the trial has always had (it
  // was one constructor call, whose arguments GCC evaluates right to left),
  // now written out so that it no longer depends on the compiler.
  const double vertical = u_v.z() + s_.vehicle.vertical_noise * rng_constraint_.normal();
  const double lateral = u_v.y() + s_.vehicle.lateral_noise * rng_constraint_.normal();
  return {lateral, vertical};
}

Eigen::Vector3d TrialSensors::zero_velocity() { return s_.vehicle.zero_velocity_noise * normal3(rng_stationary_); }

Eigen::Vector3d TrialSensors::zero_angular_rate() { return s_.vehicle.zero_rate_noise * normal3(rng_stationary_); }

}  // namespace navmc::engine
