// The scenario's `checks:` block -> analysis::CheckSpec (the consistency gate,
// analysis/metrics/checks.hpp). Conditions are validated at load time (errors
// name the key path and file:line), evaluated after the run on the ensemble
// statistics; the run exits 0 when all hold and 1 when any fails.
//
// The `checks:` block is a list; each item is a map with exactly one of the
// keys nees, nis, mean_nis, rms, rms_over_sigma, plus its parameters:
//
//   checks:
//     - {nees: position, inside_share: 90%}          # position|velocity|attitude|full
//     - {nis: true, inside_share: 0.9}
//     - {mean_nis: inside}                            # confidence 99.9% unless given
//     - {rms: position_ned, axis: horizontal, below: 5 m, window: {start: 300 s, end: 360 s}}
//     - {rms_over_sigma: velocity_ned, within: [0.7, 1.3]}
//
// Common optional keys: `window: {start: t0, end: t1}` (epochs with t0 <= t <= t1;
// either key may be omitted: start 0, end the end of the run), `name:` (the
// label printed in the report). nees/nis/mean_nis also take `confidence:`
// (two-sided probability of the chi-square interval; 0.95 for nees/nis, 0.999
// for mean_nis). rms/rms_over_sigma take `axis:` (a component label N/E/D,
// x/y/z or xy..zy; horizontal, vertical (NED groups only), norm, or each; the
// default `each` requires every component to hold). The error groups, their
// units and axes are those of engine/error_groups.hpp. Units: `below:` takes the
// unit of the group (position_ned: m, velocity_ned: m/s, attitude_ned: rad/deg,
// accel_bias: m/s^2 (ug, mg), gyro_bias: rad/s (deg/h), scale factors and
// cross-couplings: dimensionless (ppm)); shares accept "90%" or 0.9.
// The statistics and their bounds are defined in docs/CONSISTENCY.md.
#pragma once

#include <vector>

#include "analysis/metrics/checks.hpp"
#include "analysis/metrics/ensemble.hpp"
#include "config/node.hpp"

namespace navmc::app {

/// Parses a `checks:` list. Throws ConfigError naming key path and file:line.
std::vector<analysis::CheckSpec> parse_checks(const Node& checks);

/// Checks that need the run's layout (analysis::unavailable_reason): the group
/// exists (scale-factor and cross-coupling groups need the matching
/// filter.states), NIS checks need GNSS updates, a window must contain at least
/// one epoch. Throws ConfigError naming the check's file:line and key path. Call
/// it before the run, so that a bad declaration is bad input (exit 2) found
/// before any work; evaluate_checks reports the same problems as failed checks.
void validate_checks(const std::vector<analysis::CheckSpec>& checks, const analysis::EnsembleLayout& layout);

}  // namespace navmc::app
