// The scenario's `initial_errors:` block (and filter.model.initial_errors)
// -> engine::InitialErrorSpec: each trial's initial INS error, local NED at
// the true initial position, value + sigma n.
//
// initial_errors:
//   attitude: v3 | {sigma: v3, value: v3}   roll/pitch/yaw-axis error [rad] (deg, mrad)
//   velocity: v3 | {sigma: v3, value: v3}   [m/s]
//   position: v3 | {sigma: v3, value: v3}   [m]
// A bare v3 is the sigma; a sigma must not be negative. Absent: zero.
#pragma once

#include <optional>

#include "config/node.hpp"
#include "engine/scenario.hpp"

namespace navmc::app {

engine::InitialErrorSpec parse_initial_errors(const std::optional<Node>& initial_errors);

}  // namespace navmc::app
