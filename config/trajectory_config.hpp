// The scenario's `trajectory:` block -> sim::TrajectorySpec (SI). Syntax and
// semantics of every key: sim/trajectory/SEGMENTS.md.
//
//   trajectory:
//     start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}  # + pitch, roll, speed
//     transition: 1 s            # optional: duration of every ramp
//     segments: [...]            # or waypoints: [...], or file: profile.csv (one of them)
//
// `start` is required unless `file` is given (a profile starts at its first
// row; `start` is then an error). A block with only `start` is a body at rest
// (or, with a start speed, at constant velocity) for the whole scenario.
// Everything is checked before any work starts: unknown keys (with a "did you
// mean"), units, ranges (e.g. a speed below zero), then the description itself
// is planned up to `duration_s` (a segment whose end condition can never be
// met, a static segment while moving, ...), the waypoint path built and the
// CSV read (a row out of time order, too few rows). Errors are ConfigError
// "file:line: trajectory.segments[2].repeat.segments[1]: message", or for the
// CSV "file:line: trajectory.file: profile.csv:57: message".
#pragma once

#include <limits>
#include <string>

#include "config/node.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::app {

/// `trajectory` is the node of the block; `scenario_dir` the directory that a
/// relative `file` is resolved against; `duration_s` the scenario's duration,
/// the horizon of the checks (segments that start after it are never flown and
/// are checked for syntax only; pass it, or a long repeat is expanded in full).
sim::TrajectorySpec parse_trajectory(const Node& trajectory, const std::string& scenario_dir,
                                     double duration_s = std::numeric_limits<double>::infinity());

}  // namespace navmc::app
