// The consistency gate (`navmc run --check`, the scenario's `checks:` block):
// conditions on the ensemble statistics of a run, each evaluated to a pass or
// a failure with the measured value, the bound and what was compared.
//
// Kinds of condition (docs/CONSISTENCY.md defines the statistics):
//   nees_share       the share of epochs whose ANEES of a block lies inside its
//                    chi-square interval is at least min_share
//   nis_share        the same for the average NIS per GNSS update
//   mean_nis         the mean NIS over all updates and trials lies inside its interval
//   rms_below        the ensemble RMS of an error group stays below a limit
//   rms_sigma_ratio  the ensemble RMS over the filter's sigma stays within [lo, hi]
// each over the epochs of a window [window_start, window_end].
//
// Plain data in, plain data out: the scenario parser (config/checks_config.hpp)
// fills CheckSpec, the command line prints the results (app/check_report.hpp).
#pragma once

#include <string>
#include <vector>

#include "analysis/metrics/ensemble.hpp"

namespace navmc::analysis {

/// One declared condition (see docs/CONSISTENCY.md for the keys).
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
  std::string absent_hint;  // error groups: why a run may lack the group, e.g. "estimated only
                            // with filter.states: cross_couplings" ("" : none), for the report
};

/// Confidence of the chi-square interval of nees_share and nis_share checks
/// unless declared [-].
inline constexpr double kShareConfidence = 0.95;
/// Confidence of the interval of the mean NIS unless declared [-] (README: why 99.9%).
inline constexpr double kMeanNisConfidence = 0.999;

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

/// The label of a check that has no `name`: its kind, quantity, axis and window
/// ("rms position_ned horizontal in [300 s, 360 s]").
[[nodiscard]] std::string default_label(const CheckSpec& check);

/// The default gate: ANEES of position, velocity and attitude inside the 95%
/// interval at >= 85% of epochs, and (with GNSS) the mean NIS over all updates
/// and trials inside its 99.9% interval (see README for why 99.9%).
[[nodiscard]] std::vector<CheckSpec> default_checks(bool has_gnss);

/// Why a check cannot be evaluated on a run of this layout ("" if it can): the
/// NEES block or error group is absent (adding check.absent_hint), a NIS
/// check in a run without GNSS updates, a component or axis the group lacks, a
/// window that holds no statistics epoch.
[[nodiscard]] std::string unavailable_reason(const CheckSpec& check, const EnsembleLayout& layout);

/// Evaluates the checks on the statistics of a run. A check that cannot be
/// evaluated (unavailable_reason, or no trial in the statistics) fails.
[[nodiscard]] std::vector<CheckResult> evaluate_checks(const std::vector<CheckSpec>& checks,
                                                       const EnsembleAccumulator& stats);

}  // namespace navmc::analysis
