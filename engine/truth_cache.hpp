// The truth of the last trajectory generated, kept for the next scenario with
// the same truth_key (engine/scenario.hpp): a sweep's points, and the tasks
// and trial blocks one process serves, often share their trajectory, IMU rate
// and duration. One cache per caller, one caller at a time (not thread-safe).
#pragma once

#include <optional>
#include <string>

#include "engine/scenario.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::engine {

class TruthCache {
 public:
  /// The truth of `s`: the one kept when truth_key(s) equals the key it was
  /// generated for, else sim::generate_truth's (kept in its place). Throws
  /// sim::TrajectoryError like generate_truth; the kept truth is then unchanged.
  const sim::Truth& truth_for(const Scenario& s);

 private:
  std::optional<sim::Truth> truth_;
  std::string key_;  // truth_key of truth_
};

}  // namespace navmc::engine
