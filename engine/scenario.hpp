// The scenario: everything a run needs, as plain structs in SI. The engine's
// input; filled in one place by the command line's loader (app/scenario.cpp)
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

/// The filter of the scenario: structure plus the models it believes in
/// (turned into the filter's configuration by engine/beliefs.hpp).
struct FilterSpec {
  nav::FilterOptions options = scenario_filter_options();
  bool use_velocity = true;             // fuse GNSS velocity as well as position
  double gate_probability = 0.0;        // chi-square innovation gate; 0 = off [-]
  sim::ImuSpec model_imu;               // filter.model.imu (defaults to imu: matched)
  sim::GnssSpec model_gnss;             // filter.model.gnss (defaults to gnss)
  InitialErrorSpec model_initial;       // filter.model.initial_errors (defaults to initial_errors)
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
  FilterSpec filter;
  OutputSpec output;
  std::vector<analysis::CheckSpec> checks;  // the `checks:` block (empty: none declared)
  bool has_checks = false;
  std::string resolved_yaml;    // the resolved scenario (presets, includes, --set applied)
  std::string trajectory_yaml;  // its `trajectory:` block as resolved YAML (for truth_key)

  std::int64_t imu_steps() const;             // IMU intervals in the run
  std::int64_t steps_per_output() const;      // IMU steps between statistics epochs
  std::int64_t steps_per_gnss() const;        // IMU steps between GNSS fixes
};

/// What the truth of a scenario depends on (trajectory, IMU rate, duration) as
/// text: scenarios with equal keys share one generated truth (sweeps, MPI ranks).
std::string truth_key(const Scenario& s);

}  // namespace navmc::engine
