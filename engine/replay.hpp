// Interop in the engine (issue 21): one trial's sensor data as plain records
// (what `navmc export` writes), and the filter run on recorded data (what
// `navmc replay` does), with the trial's own steps so that exporting trial N
// and replaying it gives the errors of trial N.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "analysis/metrics/ensemble.hpp"
#include "engine/scenario.hpp"
#include "nav/ins/mechanization.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::engine {

/// One GNSS fix as a receiver reports it: antenna position (and velocity)
/// with the 1-sigma of each NED axis.
struct RecordedFix {
  double time = 0.0;                              // [s]
  Eigen::Vector3d r_ea_e = Eigen::Vector3d::Zero();  // ECEF [m]
  Eigen::Vector3d v_ea_e = Eigen::Vector3d::Zero();  // ECEF [m/s]
  bool has_velocity = false;
  Eigen::Vector3d position_sigma_ned = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d velocity_sigma_ned = Eigen::Vector3d::Zero();  // [m/s]
};

/// Recorded (or exported) data of one run. IMU interval k runs from
/// t0 + k dt to t0 + (k + 1) dt.
struct RecordedData {
  double t0 = 0.0;                          // time of the first IMU epoch [s]
  double dt = 0.0;                          // IMU interval [s]
  std::vector<nav::ImuIncrement> imu;       // measured increments, body axes (x forward, y right, z down)
  std::vector<RecordedFix> gnss;            // in time order
  nav::NavState initial;                    // the INS state at t0 (the filter's initial state)
  std::optional<std::vector<double>> truth_time;       // [s]
  std::optional<std::vector<nav::NavState>> truth;     // true states at truth_time
};

/// The data of trial `trial` of the scenario, drawn from the trial's own
/// random streams in the trial's order: its corrupted increments, the fixes
/// it fuses (outside outages), its initial INS state, and the truth at every
/// IMU epoch. The GNSS sigma is the receiver's (white plus the correlated
/// error's stationary sigma, NED), t0 = 0.
RecordedData trial_data(const Scenario& s, const sim::Truth& truth, std::int64_t trial);

/// The layout of a replay record: position, velocity and attitude (NED), their
/// NEES and the NIS, at the scenario's output rate over the recorded span.
analysis::EnsembleLayout replay_layout(const Scenario& s, const RecordedData& d);

struct ReplayResult {
  analysis::TrialRecord record;  // errors against the truth (NaN without one), variances, NEES, NIS
  analysis::EnsembleLayout layout;
  int updates = 0;               // fixes fused
  int rejected = 0;              // fixes gated out
  bool interrupted = false;
};

/// Runs the scenario's filter (its structure and filter.model beliefs; R of
/// each fix from the fix's own sigma; P0 resolved in NED at the truth's first
/// position if there is a truth, as a trial does, else at the initial state) on recorded data, with the trial's
/// steps: at each IMU epoch the fix of that epoch (if any), the statistics
/// epoch, then the propagation over the interval. Throws std::invalid_argument
/// for data the filter cannot take (no increments, a fix off the IMU epochs).
ReplayResult replay(const Scenario& s, const RecordedData& d, const std::atomic<bool>* stop = nullptr);

}  // namespace navmc::engine
