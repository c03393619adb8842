// The result-file layout of one Monte-Carlo run (a documented contract: the names
// below are exact; analysis/plot/navmc_plot.py and users' scripts read them).
//
//   <group> attributes   navmc_version (str), scenario (str: resolved YAML), trials (int64:
//                        trials in the statistics), seed (uint64), created (str: ISO-8601
//                        UTC), complete (int64 1/0), trials_requested (int64), plus the
//                        RunMetadata::attributes (str)
//   time                 (K) seconds since start of the output epochs
//   errors/<q>/mean      (K x m) ensemble mean error, estimated minus true
//   errors/<q>/std       (K x m) sample standard deviation (N - 1)
//   errors/<q>/rms       (K x m) root mean square
//   errors/<q>/sigma     (K x m) sqrt(mean over trials of the filter's variance)
//                        each dataset and the group carry `units` (str); the group
//                        carries `axes` (str array) when the layout names them
//   consistency/<block>  (K) ANEES per block (nees_position, nees_velocity,
//                        nees_attitude, nees ...), attributes dof (int64), lower95,
//                        upper95 (double: anees_interval for `trials`), confidence
//   consistency/nis      (M) average NIS per GNSS update slot, same attributes
//   consistency/nis_time (M) seconds since start
//   summary              group; attributes = RunSummary (see write_summary)
//   diverged             (D x 2) int64: trial index, epoch index (D may be 0)
//   outages              (P x 2) outage windows [start, end], seconds since start
//   gnss/                group, only when the receiver uses satellites (gnss.solution:
//                        least_squares); geometry of the truth, the same in every trial;
//                        attributes min_satellites (int64), max_pdop (double; inf when
//                        an epoch outside the outages has fewer than 4 satellites)
//   gnss/time            (M) GNSS epochs [s]
//   gnss/satellites      (M) int64 visible satellites
//   gnss/dop             (M x 5) GDOP, PDOP, HDOP, VDOP, TDOP (attribute columns); NaN below 4
//   gnss/satellite_ids   (S) int64 every satellite of the constellation
//   gnss/azimuth, gnss/elevation (M x S) [rad] at the true antenna, NaN where not visible
//   events/counts        (K x E) int64, only when the layout counts events (the
//                        land-vehicle aids: odometer, nonholonomic, zero_velocity,
//                        zero_angular_rate): accepted updates in the interval up to
//                        each epoch, summed over the trials in the statistics;
//                        attributes columns (str array), trials (int64)
//   trials/<q>           (N x K x m) per-trial errors, chunked + deflate (TrialWriter)
//   trials/trial         (N) int64 trial index of each row; trials/status (N) int64 0 ok, 1 diverged
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/io/h5.hpp"
#include "analysis/metrics/ensemble.hpp"

namespace navmc::analysis::h5 {

/// The sky of a run (/gnss above), as plain arrays (row-major matrices).
struct GnssSkyData {
  std::vector<double> time;                // (M) [s]
  std::vector<std::int64_t> satellites;    // (M)
  std::vector<double> dop;                 // (M x 5)
  std::vector<std::int64_t> ids;           // (S)
  std::vector<double> azimuth, elevation;  // (M x S) [rad], NaN where not visible
  std::int64_t min_satellites = 0;
  double max_pdop = 0.0;
};

/// Writes /gnss (GnssSkyData) into `group`.
void write_gnss_sky(Group& group, const GnssSkyData& sky);

/// Plain description of a run, written with its statistics.
struct RunMetadata {
  std::string version;                  ///< navmc version string
  std::string scenario_yaml;            ///< the resolved scenario, as YAML text
  std::uint64_t seed = 0;               ///< master seed
  std::string created;                  ///< ISO-8601 UTC; empty: the time of writing
  std::int64_t trials_requested = 0;    ///< trials asked for
  /// complete = 1/0; unset: trials added (ok + diverged) == trials_requested.
  std::optional<bool> complete;
  std::map<std::string, std::string> attributes;  ///< extra root string attributes
  std::vector<std::array<double, 2>> outages;     ///< GNSS outage windows [start, end] [s]
  std::optional<GnssSkyData> gnss;                ///< the sky (/gnss), when the receiver uses satellites
};

/// Current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string iso8601_utc_now();

/// Writes the run layout above into `group` (usually the file root; a sweep writes
/// each point into /points/NNN). Does not touch `trials/` (see TrialWriter).
void write_run(Group& group, const EnsembleAccumulator& acc, const RunSummary& summary,
               const RunMetadata& meta);

/// Writes the RunSummary as attributes of `group` (names: trials, diverged_trials,
/// final_horizontal_rms, final_vertical_rms, time_rms_horizontal, time_rms_vertical,
/// cep50, cep95 [m]; <block>_inside_share per NEES block; mean_nis, mean_nis_lower95,
/// mean_nis_upper95, nis_inside_share; rejected_updates, saturated_samples (int64);
/// run_time [s], trials_per_second).
void write_summary(Group& group, const RunSummary& summary);

/// Reads back what write_summary wrote (for resuming sweeps and for tests).
RunSummary read_summary(const Group& group);

/// Streams per-trial errors into trials/<q> (N x K x m), one trial at a time, in the
/// order of append() calls (call it in trial order). Chunked one trial per chunk and
/// deflate-compressed (level 4) by default.
class TrialWriter {
 public:
  TrialWriter(Group& parent, const EnsembleLayout& layout, int deflate = 4);
  /// Appends the record's errors (NaN where not available), its trial index and status.
  void append(const TrialRecord& record);
  [[nodiscard]] std::uint64_t rows() const { return rows_; }

 private:
  EnsembleLayout layout_;
  std::vector<AppendableDataset> groups_;
  std::optional<AppendableDataset> trial_;
  std::optional<AppendableDataset> status_;
  std::uint64_t rows_ = 0;
};

}  // namespace navmc::analysis::h5
