// Consistency gate: `navmc run --check` and the scenario's `checks:` block.
// Conditions are declared in the scenario, validated at load time (errors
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
// default `each` requires every component to hold). Units: `below:` takes the
// unit of the group (position_ned: m, velocity_ned: m/s, attitude_ned: rad/deg,
// accel_bias: m/s^2 (ug, mg), gyro_bias: rad/s (deg/h), scale factors and
// cross-couplings: dimensionless (ppm)); shares accept "90%" or 0.9.
// The statistics and their bounds are defined in README "Consistency checks".
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "analysis/metrics/ensemble.hpp"
#include "app/config/node.hpp"

namespace navmc::app {

/// One declared condition (see README "Consistency checks" for the keys).
struct CheckSpec {
  enum class Kind { nees_share, nis_share, mean_nis, rms_below, rms_sigma_ratio };
  /// How the components of a group are combined (rms_below, rms_sigma_ratio).
  enum class Axis {
    each,        // every component on its own must hold
    component,   // one component: `axis` is its index
    horizontal,  // sqrt(N^2 + E^2) of the RMS (ratio: of the RMS over that of the sigma)
    vertical,    // |D|
    norm,        // sqrt(sum of the squares of all components)
  };
  Kind kind = Kind::nees_share;
  std::string quantity;   // NEES block ("position", "velocity", "attitude", "full") or error group
  int axis = -1;          // component index when axis_mode == component, else -1
  Axis axis_mode = Axis::each;
  std::string axis_name = "each";  // as written (for the report)
  double min_share = 0.0; // share of epochs required inside the interval [-]
  double confidence = 0.95;  // two-sided probability of the chi-square interval [-]
  double limit = 0.0;     // RMS limit [SI unit of the group]
  double ratio_lo = 0.0, ratio_hi = 0.0;  // bounds of RMS / sigma [-]
  double window_start = 0.0, window_end = -1.0;  // [s]; end < 0: to the end of the run
  std::string label;      // text shown in the report
  std::string where;      // "file:line: checks[i]" of the declaration ("" for the default gate)
};

/// Parses a `checks:` list. Throws ConfigError naming key path and file:line.
std::vector<CheckSpec> parse_checks(const Node& checks);

/// The default gate: ANEES of position, velocity and attitude inside the 95%
/// interval at >= 85% of epochs, and (with GNSS) the mean NIS over all updates
/// and trials inside its 99.9% interval (see README for why 99.9%).
std::vector<CheckSpec> default_checks(bool has_gnss);

/// Checks that need the run's layout: the group exists (scale-factor and
/// cross-coupling groups need the matching filter.states), NIS checks need
/// GNSS updates, a window must contain at least one epoch. Throws ConfigError
/// naming the check's file:line and key path. Call it before the run, so that
/// a bad declaration is bad input (exit 2) found before any work; evaluate_checks
/// reports the same problems as failed checks.
void validate_checks(const std::vector<CheckSpec>& checks, const analysis::EnsembleLayout& layout);

struct CheckResult {
  CheckSpec spec;
  bool pass = false;
  double measured = 0.0;        // the measured value compared with the bound
  std::string measured_text;    // the measured value as text, with its unit
  std::string bound;            // the bound as text
  std::string detail;           // what was compared (interval, trials, epochs), or why it could not be
  std::vector<double> failing_times;   // first epochs [s] where it failed (a few)
  std::vector<double> failing_values;  // the statistic at those epochs
};

/// Evaluates the checks on the statistics of a run.
std::vector<CheckResult> evaluate_checks(const std::vector<CheckSpec>& checks,
                                         const analysis::EnsembleAccumulator& stats);

/// Prints one line per check (PASS/FAIL, measured value, bound, first failing
/// epochs); returns true when all pass.
bool report_checks(const std::vector<CheckResult>& results, std::ostream& out);

}  // namespace navmc::app
