// The scenario: everything a run needs, as plain structs in SI. The engine's
// input; filled in one place by the scenario loader (config/scenario.cpp)
// from YAML, presets, includes and --set overrides.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/metrics/checks.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/imu/imu_model.hpp"
#include "sim/trajectory/trajectory.hpp"
#include "sim/vehicle/vehicle_model.hpp"
#include "nav/aiding/stationarity.hpp"

namespace navmc::engine {

/// Each trial's initial INS error, local NED at the true initial position.
/// A trial draws value + sigma .* n, n ~ N(0, I).
struct InitialErrorSpec {
  Eigen::Vector3d attitude_sigma = Eigen::Vector3d::Zero();  // roll/pitch/yaw-axis (NED) error 1-sigma [rad]
  Eigen::Vector3d attitude_value = Eigen::Vector3d::Zero();  // fixed NED attitude error [rad]
  Eigen::Vector3d velocity_sigma = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d velocity_value = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d position_sigma = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d position_value = Eigen::Vector3d::Zero();  // [m]
};

/// A scenario's filter structure when its `filter:` block says nothing. The
/// covariance interval 20 is by measurement (`navmc bench --accuracy`, README
/// "The filter"): on the default and aircraft scenarios it changes the
/// ensemble sigma and RMS by < 5e-5 relative and cuts the cost per epoch by
/// 3.5x against k = 1, the exact path.
inline nav::FilterOptions scenario_filter_options() {
  nav::FilterOptions o;
  o.architecture = nav::Architecture::closed_loop;
  o.states = nav::StateSet::biases;
  o.discretization = nav::Discretization::trapezoidal;
  o.gravity_gradient = nav::GravityGradient::full;
  o.covariance_interval = 20;
  return o;
}

/// How the filter learns that the vehicle stands still (filter.aiding.stationary.detection).
enum class StationaryDetection {
  scenario,  // the truth's stationary periods (sim::stationary_intervals), updates at the aiding rate
  imu,       // nav::StationarityDetector on the raw IMU, updates at the end of each stationary window
};

/// The land-vehicle aids the filter uses (filter.aiding, issue 20). The
/// odometer and the non-holonomic constraint add the 3 vehicle states
/// (odometer scale factor, mounting pitch and yaw; nav::StateLayout::veh).
struct AidingSpec {
  bool odometer = false;           // odometer speed, at vehicle.odometer.rate
  bool nonholonomic = false;       // lateral and vertical vehicle velocity zero, at `rate`
  bool zero_velocity = false;      // ZUPT while stationary
  bool zero_angular_rate = false;  // ZARU while stationary
  double rate_hz = 10.0;           // NHC, and ZUPT / ZARU with scenario detection [Hz]; divides the IMU rate
  StationaryDetection detection = StationaryDetection::scenario;
  nav::StationarityThresholds detector;  // detection: imu
  bool any() const { return odometer || nonholonomic || zero_velocity || zero_angular_rate; }
  bool vehicle_states() const { return odometer || nonholonomic; }
  bool stationary_updates() const { return zero_velocity || zero_angular_rate; }
};

/// The filter of the scenario: structure plus the models it believes in
/// (turned into the filter's configuration by engine/beliefs.hpp).
struct FilterSpec {
  nav::FilterOptions options = scenario_filter_options();
  bool use_velocity = true;             // fuse GNSS velocity as well as position
  double gate_probability = 0.0;        // chi-square innovation gate; 0 = off [-]
  sim::ImuSpec model_imu;               // filter.model.imu (defaults to imu: matched)
  sim::GnssSpec model_gnss;             // filter.model.gnss (defaults to gnss)
  InitialErrorSpec model_initial;       // filter.model.initial_errors (defaults to initial_errors)
  AidingSpec aiding;                    // filter.aiding: land-vehicle aids (none by default)
  sim::VehicleSpec model_vehicle;       // filter.model.vehicle (defaults to vehicle: matched)
};

struct OutputSpec {
  double rate_hz = 1.0;     // statistics epochs [Hz]
  bool per_trial = false;   // also write /trials/<q> (N x K x 3)
};

struct Scenario {
  std::string name;
  std::string source_file;     // path of the scenario file
  double duration = 0.0;       // [s]
  std::int64_t trials = 0;     // Monte-Carlo trials [-]
  std::uint64_t seed = 0;      // random seed [-]
  sim::TrajectorySpec trajectory;
  sim::ImuSpec imu;
  sim::GnssSpec gnss;
  InitialErrorSpec initial_errors;
  sim::VehicleSpec vehicle;    // the `vehicle:` block (land-vehicle aiding; absent: present = false)
  FilterSpec filter;
  OutputSpec output;
  std::vector<analysis::CheckSpec> checks;  // the `checks:` block (empty: none declared)
  bool has_checks = false;
  std::string resolved_yaml;    // the resolved scenario (presets, includes, --set applied)
  std::string trajectory_yaml;  // its `trajectory:` block as resolved YAML (for truth_key)

  std::int64_t imu_steps() const;             // IMU intervals in the run
  std::int64_t steps_per_output() const;      // IMU steps between statistics epochs
  std::int64_t steps_per_gnss() const;        // IMU steps between GNSS fixes
  std::int64_t steps_per_aiding() const;      // IMU steps between NHC / ZUPT / ZARU epochs
  std::int64_t steps_per_odometer() const;    // IMU steps between odometer outputs
};

/// What the truth of a scenario depends on (trajectory, IMU rate, duration) as
/// text: scenarios with equal keys share one generated truth (sweeps, MPI ranks).
std::string truth_key(const Scenario& s);

}  // namespace navmc::engine
