// The sensors of one trial: its random streams (fixed by (seed, trial,
// stream) only) and every sensor that corrupts the shared truth with them.
// The Monte-Carlo trial (trial_impl.hpp) and the export (replay.cpp) both
// take their measurements from here, so an exported trial is bit for bit
// the data the trial fuses, and a new sensor is added once.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "engine/scenario.hpp"
#include "nav/gnss/satellite.hpp"
#include "nav/ins/mechanization.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/gnss/satellite_receiver.hpp"
#include "sim/imu/imu_model.hpp"
#include "sim/random/rng.hpp"
#include "sim/trajectory/truth.hpp"
#include "sim/vehicle/vehicle_model.hpp"

namespace navmc::engine {

class TrialSensors {
 public:
  /// Draws the trial's turn-on errors (IMU, vehicle) from its streams.
  TrialSensors(const Scenario& s, const sim::Truth& truth, std::int64_t trial);

  /// The trial's initial INS state: the truth at k = 0 with the scenario's
  /// initial errors (NED at the true initial position); draw it once.
  nav::NavState initial_ins();
  /// The measured increments of IMU interval k (call in order k = 0, 1, ...).
  nav::ImuIncrement imu(std::int64_t k) { return imu_.measure(truth_.increment(k)); }
  /// The fix receiver's fix at IMU epoch k, time t (gnss.solution: fix).
  sim::GnssFix fix(std::int64_t k, double t);
  /// The satellite receiver's least-squares fix from `visible`; false: none.
  bool satellite_fix(std::int64_t k, double t, const nav::SatelliteSet& visible,
                     const std::array<double, nav::kMaxSatellites>& elevations, sim::GnssFix& out);
  /// The raw pseudoranges and range rates of `visible` (tight coupling).
  const nav::RangingMeasurements& ranges(std::int64_t k, double t, const nav::SatelliteSet& visible,
                                         const std::array<double, nav::kMaxSatellites>& elevations);
  /// The truth's wheel-point velocity at epoch k in the trial's true vehicle frame [m/s].
  Eigen::Vector3d wheel_velocity_v(std::int64_t k) const;
  /// The odometer's speed [m/s] for a true forward wheel speed u_x [m/s].
  double odometer(double u_x) { return odometer_.measure(u_x, 1.0 / s_.vehicle.odometer.rate_hz); }
  /// The NHC "measurement": lateral and vertical wheel velocity u_v.y, u_v.z with slip / suspension noise.
  Eigen::Vector2d nonholonomic(const Eigen::Vector3d& u_v);
  /// ZUPT and ZARU: white noise around zero (a false detection shows in the filter).
  Eigen::Vector3d zero_velocity();
  Eigen::Vector3d zero_angular_rate();

  const sim::ImuSensor& imu_sensor() const { return imu_; }
  const sim::VehicleErrors& vehicle() const { return vehicle_; }

 private:
  const Scenario& s_;
  const sim::Truth& truth_;
  sim::Rng rng_init_, rng_imu_const_, rng_imu_run_, rng_gnss_, rng_sat_;
  sim::Rng rng_vehicle_, rng_constraint_, rng_stationary_;
  sim::ImuSensor imu_;
  sim::GnssReceiver gnss_;
  sim::SatelliteFixReceiver sat_rx_;
  sim::VehicleErrors vehicle_;
  sim::Odometer odometer_;
};

}  // namespace navmc::engine
