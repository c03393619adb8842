// Consistency gate: `navmc run --check` and the scenario's `checks:` block.
// Conditions are declared in the scenario, validated at load time (errors
// name the key path and file:line), evaluated after the run on the ensemble
// statistics; the run exits 0 when all hold and 1 when any fails.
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
  Kind kind = Kind::nees_share;
  std::string quantity;   // NEES block ("position", "velocity", "attitude", "full") or error group
  int axis = -1;          // component of a group (-1: every component / horizontal norm, see README)
  double min_share = 0.0; // share of epochs required inside the 95% interval [-]
  double limit = 0.0;     // RMS limit [SI unit of the group]
  double ratio_lo = 0.0, ratio_hi = 0.0;  // bounds of RMS / sigma [-]
  double window_start = 0.0, window_end = -1.0;  // [s]; end < 0: to the end of the run
  std::string label;      // text shown in the report
};

/// Parses a `checks:` list. Throws ConfigError naming key path and file:line.
std::vector<CheckSpec> parse_checks(const Node& checks);

/// The default gate: ANEES of position, velocity and attitude inside the 95%
/// interval at >= 85% of epochs, and the mean NIS inside its interval.
std::vector<CheckSpec> default_checks(bool has_gnss);

struct CheckResult {
  CheckSpec spec;
  bool pass = false;
  double measured = 0.0;        // the measured value compared with the bound
  std::string bound;            // the bound as text
  std::vector<double> failing_times;  // first epochs [s] where it failed (a few)
};

/// Evaluates the checks on the statistics of a run.
std::vector<CheckResult> evaluate_checks(const std::vector<CheckSpec>& checks,
                                         const analysis::EnsembleAccumulator& stats);

/// Prints one line per check (PASS/FAIL, measured value, bound, first failing
/// epochs); returns true when all pass.
bool report_checks(const std::vector<CheckResult>& results, std::ostream& out);

}  // namespace navmc::app
