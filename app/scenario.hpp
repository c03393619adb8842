// The scenario: everything a run needs, as plain structs in SI, filled in one
// place (load_scenario) from YAML, presets, includes and --set overrides.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/metrics/checks.hpp"
#include "app/config/node.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/imu/imu_model.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::app {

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

/// How the filter's bias states evolve (filter.bias_model).
enum class FilterBiasModel { random_walk, gauss_markov };

/// The filter of the scenario: structure plus the models it believes in.
struct FilterSpec {
  nav::Architecture architecture = nav::Architecture::closed_loop;
  nav::StateSet states = nav::StateSet::biases;
  nav::Discretization discretization = nav::Discretization::trapezoidal;
  nav::GravityGradient gravity_gradient = nav::GravityGradient::full;
  FilterBiasModel bias_model = FilterBiasModel::random_walk;
  // Propagate P every k IMU steps [-]. 20 by measurement (`navmc bench
  // --accuracy`, README "The filter"): on the default and aircraft scenarios it
  // changes the ensemble sigma and RMS by < 5e-5 relative and cuts the cost per
  // epoch by 3.5x against k = 1, the exact path.
  int covariance_interval = 20;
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
  std::string resolved_yaml;   // the resolved scenario (presets, includes, --set applied)
  TreePtr resolved_tree;       // the same as a tree (for sweeps)

  std::int64_t imu_steps() const;             // IMU intervals in the run
  std::int64_t steps_per_output() const;      // IMU steps between statistics epochs
  std::int64_t steps_per_gnss() const;        // IMU steps between GNSS fixes
};

/// Where presets live: <scenario dir>/presets, <scenario dir>/../presets,
/// then the installed scenarios/presets.
std::vector<std::string> preset_search_path(const std::string& scenario_file);

/// Reads, merges and validates a scenario. Throws ConfigError (one line,
/// "file:line: key.path: message") on any problem, before any work starts.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& set_overrides = {});
/// Same, from an already merged tree (used by sweeps, which vary keys).
Scenario scenario_from_tree(const TreePtr& merged, const std::string& source_file);
/// The merged tree of a file (includes + --set), before presets are expanded.
TreePtr load_scenario_tree(const std::string& path, const std::vector<std::string>& set_overrides = {});

/// What the truth of a scenario depends on (trajectory, IMU rate, duration) as
/// text: scenarios with equal keys share one generated truth (sweeps, MPI ranks).
std::string truth_key(const Scenario& s);

/// Human-readable resolved scenario for `navmc check` (units shown): the
/// resolved YAML as written, then describe_effective().
std::string describe(const Scenario& s);
/// Every key with the value navmc uses (absent keys: their defaults; presets
/// expanded), as scenario YAML in engineering units (effective.cpp).
std::string describe_effective(const Scenario& s);

}  // namespace navmc::app
