// The sweep table: one row per point, the varied values and the summary
// metrics read back from each point's result group (so a resumed sweep and an
// uninterrupted one compute it from the same bits), the targets' evaluation
// and interpolated crossing, and its three renderings: /sweep/table in the
// HDF5 file, an aligned text table and CSV.
//
// Metric columns (SI; NaN when not defined):
//   final_horizontal_error       [m] RunSummary::final_horizontal_rms (ensemble RMS at the last epoch)
//   final_vertical_error         [m] RunSummary::final_vertical_rms
//   rms_horizontal_error         [m] RunSummary::time_rms_horizontal (RMS over epochs of the ensemble RMS)
//   rms_vertical_error           [m] RunSummary::time_rms_vertical
//   cep95                        [m] 95 % quantile of the trials' final horizontal errors
//   max_outage_horizontal_error  [m] max over the outages of outage_<i>_horizontal_error (NaN: no outage)
//   outage_<i>_horizontal_error  [m] ensemble-RMS horizontal error at the last statistics epoch before
//                                    GNSS returns from outage i (t < start + duration; the run's last
//                                    epoch if the outage outlasts the run), i = 0, 1, ... as in /outages
//   nees_position_share ... nees_share [1] share of the epochs whose ANEES lies in the 95 % bounds
//   nis_share                    [1] the same for the average NIS
//   mean_nis                     [1] average NIS over all updates and trials (dof: consistency/nis@dof)
//   diverged_trials              [1] trials excluded as diverged
//   dominant_source              (text) sweep.method covariance: the error source with the largest
//                                share of the true horizontal variance at the epoch of
//                                max_outage_horizontal_error (the final epoch without an outage)
//   dominant_source_share        [1] that share
// A covariance point (sweep.method: covariance, the budget layout) has the errors from
// its true covariance and mean: RMS = sqrt(sigma^2 + mean^2); cep95, the NEES and NIS
// shares and mean_nis are NaN (no trials), diverged_trials 0.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analysis/io/h5.hpp"
#include "study/sweep_definition.hpp"

namespace navmc::app {

/// The metrics of one point, read from its result group (layout of analysis/io/run_file.hpp).
struct PointMetrics {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double final_horizontal_error = nan, final_vertical_error = nan;  // [m]
  double rms_horizontal_error = nan, rms_vertical_error = nan;      // [m]
  double cep95 = nan;                                                // [m]
  double max_outage_horizontal_error = nan;                          // [m]
  std::vector<double> outage_horizontal_error;                       // [m] per outage
  double nees_position_share = nan, nees_velocity_share = nan, nees_attitude_share = nan, nees_share = nan;
  double nis_share = nan, mean_nis = nan;
  std::int64_t diverged_trials = 0;
  std::string dominant_source;  // covariance points only
  double dominant_source_share = nan;
};

/// Reads a point's metrics. @throws analysis::h5::Error if the group is not a run.
PointMetrics read_point_metrics(const analysis::h5::Group& point);

/// One column of the table.
struct SweepColumn {
  enum class Type { integer, real, text };
  std::string name;
  std::string units;  ///< SI unit, "" for text or unknown
  Type type = Type::real;
  bool varied = false;
  std::vector<std::int64_t> integer;
  std::vector<double> real;
  std::vector<std::string> text;  ///< text columns; for varied columns also the display labels
};

/// A target's evaluation.
struct TargetResult {
  SweepTarget target;
  std::vector<bool> meets;       ///< per point
  std::int64_t cheapest = -1;    ///< this target alone: the meeting point with the worst metric
  std::string crossing_key;      ///< the single numeric varied key, "" if none
  double crossing = std::numeric_limits<double>::quiet_NaN();  ///< SI value of crossing_key at the target
  std::string crossing_text;     ///< the crossing in the key's own unit, or why there is none
};

struct SweepTable {
  std::vector<std::string> varied;
  std::vector<SweepColumn> columns;
  std::vector<TargetResult> targets;
  /// Meets every target and has the worst value of the first target's metric among those
  /// ("cheapest": the least capable configuration that is still good enough); -1: none or no target.
  std::int64_t cheapest = -1;
  [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns.front().integer.size(); }
  [[nodiscard]] const SweepColumn* column(const std::string& name) const;
};

/// Builds the table of a sweep from its points' metrics (point p = metrics[p]). Targets whose
/// metric is not a column (e.g. an outage the points do not have) throw ConfigError.
SweepTable build_table(const SweepDefinition& def, const std::vector<PointMetrics>& metrics);

/// Writes /sweep/table (a group of 1-D datasets, attribute `varied` and `columns`, `units` per
/// column) and the target attributes of `sweep` (see docs/SWEEP.md).
void write_table(analysis::h5::Group& sweep, const SweepTable& table);

/// The aligned text table (names wrapped at '_', units below) and the target report.
std::string format_table(const SweepTable& table);
std::string format_targets(const SweepTable& table);
/// RFC 4180 CSV: a header of column names, then one row per point (SI values, %.17g).
std::string table_csv(const SweepTable& table);

/// Interpolates the x where y crosses y_target between two points, linearly, or in
/// log x / log y when log_x (log y only if both y > 0). Exposed for tests.
double interpolate_crossing(double x0, double y0, double x1, double y1, double y_target, bool log_x);

}  // namespace navmc::app
