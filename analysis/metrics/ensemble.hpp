// Streaming, deterministic ensemble statistics over Monte-Carlo trials.
//
// Protocol (STYLE.md habit 9, "reduce in trial order"):
//   1. Describe the output once in an EnsembleLayout (epochs, error groups, NEES
//      blocks, NIS).
//   2. Each worker owns a TrialRecord sized once from the layout (the only
//      allocation), calls reset() before a trial and fills it epoch by epoch.
//   3. The records are added to one EnsembleAccumulator serially, strictly in trial
//      order. The statistics depend only on that order, so the bits of the result do
//      not depend on the number of threads.
//
// Conventions: an error is estimated minus true (the sign of the filter's
// inject/difference functions); a variance is the diagonal element of the filter's
// covariance for that component; NaN means "not available at this epoch" and is
// skipped (counts are kept per element).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "analysis/metrics/chi_square.hpp"

namespace navmc::analysis {

/// Row-major dynamic matrix: K x m per group, rows are epochs (HDF5/h5py order).
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXi64 = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One named quantity group, e.g. {"position_ned", "m", 3, {"N", "E", "D"}}.
struct GroupLayout {
  std::string name;               ///< e.g. position_ned, velocity_ned, attitude_ned, accel_bias
  std::string units;              ///< SI unit string: "m", "m/s", "rad", "m/s^2", "rad/s", "1"
  int dim = 3;                    ///< components m
  std::vector<std::string> axes;  ///< optional component labels (size dim), e.g. N, E, D
};

/// One NEES block, e.g. {"nees_position", 3}; the name is the output dataset name.
struct NeesLayout {
  std::string name;
  int dof = 0;
  int left_out = 0;  ///< states of the block not counted (degenerate: zero in the truth and the prior)
};

/// What each trial produces.
struct EnsembleLayout {
  std::vector<double> time;          ///< K output epochs [s since start]
  std::vector<GroupLayout> groups;   ///< error groups
  std::vector<NeesLayout> nees;      ///< NEES blocks
  int nis_dof = 0;                   ///< measurement dimension of the NIS; 0: no NIS
  int nis_capacity = 0;              ///< max NIS values (GNSS update epochs) per trial
  std::string position_group = "position_ned";  ///< group (N, E, D) for horizontal/vertical/CEP
  double confidence = 0.95;          ///< two-sided probability of the NEES/NIS bounds
  /// Counted events (e.g. the accepted updates of each aiding source), per
  /// statistics interval: a trial counts event e between epochs k-1 and k in
  /// events(k, e) (epoch 0: at or before t_0). Empty: none.
  std::vector<std::string> events;

  [[nodiscard]] int epochs() const { return static_cast<int>(time.size()); }
  /// Index of a group / NEES block by name, -1 if absent.
  [[nodiscard]] int group_index(std::string_view name) const;
  [[nodiscard]] int nees_index(std::string_view name) const;
  /// Throws std::invalid_argument naming the first inconsistency (dims, dof, duplicate names).
  void validate() const;
};

enum class TrialStatus : int { ok = 0, diverged = 1 };

/// One trial's output. Sized once from the layout (resize()), then reused through
/// reset(); filling it never allocates.
struct TrialRecord {
  int trial = -1;                      ///< trial index (set by the runner)
  std::vector<RowMatrixXd> error;      ///< per group: K x m, estimated minus true
  std::vector<RowMatrixXd> variance;   ///< per group: K x m, filter's predicted variance
  std::vector<Eigen::VectorXd> nees;   ///< per NEES block: K values
  /// NIS per GNSS update slot: slot j is the j-th scheduled update of the run, the
  /// same for every trial (the accumulator averages slot by slot and checks that the
  /// times agree). A trial that skips a scheduled update (outage, no fix) leaves NaN
  /// at that slot (use set_nis); a rejected update still has its NIS.
  Eigen::VectorXd nis;                 ///< NIS values, first nis_count slots used (capacity M)
  Eigen::VectorXd nis_time;            ///< their times [s since start]
  int nis_count = 0;
  TrialStatus status = TrialStatus::ok;
  int diverged_epoch = -1;             ///< first epoch at which the trial was declared diverged
  std::int64_t rejected_updates = 0;   ///< measurement updates rejected by the gate
  std::int64_t saturated_samples = 0;  ///< IMU samples clipped at the sensor range
  RowMatrixXi64 events;                ///< K x layout.events.size(): events per statistics interval
  /// Per event (layout.events): the sum of the NIS of every update attempted,
  /// accepted or gated out, and the sum of their dimensions: for a consistent filter event_nis(e) is
  /// chi-square with event_nis_dof(e) dof (the land-vehicle aids).
  Eigen::VectorXd event_nis;
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> event_nis_dof;

  TrialRecord() = default;
  explicit TrialRecord(const EnsembleLayout& layout) { resize(layout); }

  /// Allocates the storage for the layout (the only allocation) and calls reset().
  void resize(const EnsembleLayout& layout);
  /// Sets every value to NaN, the counters to zero and the status to ok; keeps storage.
  void reset();
  /// Stores one NIS value in the next slot. @throws std::length_error beyond the capacity.
  void add_nis(double time, double value);
  /// Stores a NIS value (NaN: not available) in a given slot; nis_count grows to slot + 1.
  /// @throws std::out_of_range outside [0, capacity).
  void set_nis(int slot, double time, double value);
  /// Marks the trial diverged at an epoch (the accumulator then skips its statistics).
  void mark_diverged(int epoch) {
    status = TrialStatus::diverged;
    diverged_epoch = epoch;
  }
};

/// A diverged trial: its index and the epoch at which it diverged.
struct Divergence {
  int trial = -1;
  int epoch = -1;
};

/// Ensemble statistics, accumulated one trial at a time (Welford's algorithm for the
/// mean and variance, running means for the mean square and the predicted variance).
class EnsembleAccumulator {
 public:
  explicit EnsembleAccumulator(EnsembleLayout layout);

  /// Adds a trial. Diverged trials are not included in the statistics (nor in the
  /// counters or the final errors); their index and epoch are recorded. A record's trial index of -1 is replaced by the number of
  /// records added so far. @throws std::invalid_argument if the record does not match
  /// the layout, or its NIS times differ from those of earlier trials.
  void add(const TrialRecord& record);

  [[nodiscard]] const EnsembleLayout& layout() const { return layout_; }
  [[nodiscard]] int trials() const { return trials_; }              ///< in the statistics
  [[nodiscard]] int trials_added() const { return trials_added_; }  ///< including diverged
  [[nodiscard]] const std::vector<Divergence>& diverged() const { return diverged_; }
  [[nodiscard]] std::int64_t rejected_updates() const { return rejected_updates_; }
  [[nodiscard]] std::int64_t saturated_samples() const { return saturated_samples_; }
  /// Events per statistics interval summed over the trials in the statistics (K x E).
  [[nodiscard]] const RowMatrixXi64& events() const { return events_; }
  /// Per event: the NIS summed over every update of every trial, and its dof
  /// (TrialRecord::event_nis); summed in the order the trials are added.
  [[nodiscard]] const Eigen::VectorXd& event_nis() const { return event_nis_; }
  [[nodiscard]] const Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>& event_nis_dof() const { return event_nis_dof_; }

  // Per group g, K x m; an element with no sample is NaN (std needs two).
  [[nodiscard]] RowMatrixXd mean(int g) const;   ///< mean error over trials
  [[nodiscard]] RowMatrixXd stddev(int g) const; ///< sample standard deviation (N - 1)
  [[nodiscard]] RowMatrixXd rms(int g) const;    ///< sqrt(mean of error^2)
  [[nodiscard]] RowMatrixXd sigma(int g) const;  ///< sqrt(mean of predicted variance)
  [[nodiscard]] RowMatrixXi64 count(int g) const;  ///< error samples per element

  // NEES block b: ANEES per epoch (K), samples per epoch, bounds.
  [[nodiscard]] Eigen::VectorXd anees(int b) const;
  [[nodiscard]] Eigen::VectorXi nees_count(int b) const;
  /// anees_interval(trials(), dof, confidence): the bounds of a fully populated epoch.
  [[nodiscard]] Interval nees_bounds(int b) const;
  /// Share of the epochs with data whose ANEES is inside the bounds for their count.
  [[nodiscard]] double nees_inside_share(int b) const;

  // NIS: average per GNSS update slot (M = largest nis_count seen).
  [[nodiscard]] int nis_epochs() const { return nis_used_; }
  [[nodiscard]] Eigen::VectorXd mean_nis() const;
  [[nodiscard]] Eigen::VectorXd nis_time() const;
  [[nodiscard]] Eigen::VectorXi nis_count() const;
  [[nodiscard]] Interval nis_bounds() const;  ///< for trials() trials
  [[nodiscard]] double nis_inside_share() const;
  [[nodiscard]] double overall_mean_nis() const;    ///< over all slots and trials
  [[nodiscard]] Interval overall_nis_bounds() const;  ///< chi2(total count * dof) / count

  /// The last-epoch horizontal error sqrt(e_N^2 + e_E^2) of each included trial,
  /// in trial order (for CEP). Empty without a position group.
  [[nodiscard]] const std::vector<double>& final_horizontal_error() const {
    return final_horizontal_;
  }

 private:
  struct GroupSums {
    RowMatrixXi64 n;      // error samples
    RowMatrixXd mean;     // running mean of the error
    RowMatrixXd m2;       // Welford's sum of squared deviations
    RowMatrixXd msq;      // running mean of error^2
    RowMatrixXi64 n_var;  // variance samples
    RowMatrixXd mvar;     // running mean of the predicted variance
  };
  struct MeanSums {
    Eigen::VectorXi n;
    Eigen::VectorXd mean;
  };
  void check_record(const TrialRecord& r) const;
  static Eigen::VectorXd means_of(const MeanSums& s);

  EnsembleLayout layout_;
  int position_group_ = -1;
  int trials_ = 0;
  int trials_added_ = 0;
  std::vector<Divergence> diverged_;
  std::int64_t rejected_updates_ = 0;
  std::int64_t saturated_samples_ = 0;
  RowMatrixXi64 events_;
  Eigen::VectorXd event_nis_;
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> event_nis_dof_;
  std::vector<GroupSums> groups_;
  std::vector<MeanSums> nees_;
  MeanSums nis_;
  Eigen::VectorXd nis_time_;
  int nis_used_ = 0;
  std::vector<double> final_horizontal_;
};

/// Scalars that characterize a run. Units: metres for the position errors, seconds
/// for the run time.
struct RunSummary {
  int trials = 0;                    ///< trials in the statistics
  int diverged_trials = 0;
  double final_horizontal_rms = std::numeric_limits<double>::quiet_NaN();  ///< [m] sqrt(rms_N^2 + rms_E^2) at the last epoch
  double final_vertical_rms = std::numeric_limits<double>::quiet_NaN();    ///< [m] |rms_D| at the last epoch
  double time_rms_horizontal = std::numeric_limits<double>::quiet_NaN();   ///< [m] sqrt(mean_k (rms_N^2 + rms_E^2))
  double time_rms_vertical = std::numeric_limits<double>::quiet_NaN();     ///< [m] sqrt(mean_k rms_D^2)
  double cep50 = std::numeric_limits<double>::quiet_NaN();  ///< [m] empirical_quantile(final horizontal errors, 0.5)
  double cep95 = std::numeric_limits<double>::quiet_NaN();  ///< [m] empirical_quantile(..., 0.95)
  std::vector<std::pair<std::string, double>> nees_inside_share;  ///< per NEES block name
  double mean_nis = std::numeric_limits<double>::quiet_NaN();     ///< over all update epochs and trials
  Interval mean_nis_bounds{std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::quiet_NaN()};
  double nis_inside_share = std::numeric_limits<double>::quiet_NaN();  ///< of the per-epoch average NIS
  std::int64_t rejected_updates = 0;
  std::int64_t saturated_samples = 0;
  std::vector<std::pair<std::string, std::int64_t>> events;  ///< per event name: total over trials and epochs
  /// Per event with updates: its NIS per dof over all updates and trials (1 for a
  /// consistent filter) and the chi-square interval of that mean at the layout's confidence.
  struct EventNis {
    std::string name;
    std::int64_t dof = 0;  ///< summed over the updates
    double nis_per_dof = std::numeric_limits<double>::quiet_NaN();
    Interval bounds{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  };
  std::vector<EventNis> event_nis;
  double run_time = std::numeric_limits<double>::quiet_NaN();           ///< [s] filled by the caller
  double trials_per_second = std::numeric_limits<double>::quiet_NaN();  ///< filled by the caller
};

/// Summary scalars from an accumulator (run_time and trials_per_second stay NaN).
/// Horizontal/vertical errors come from the ensemble RMS of layout().position_group
/// (components N, E, D); epochs where it is NaN are skipped in the time RMS.
[[nodiscard]] RunSummary summarize(const EnsembleAccumulator& acc);

}  // namespace navmc::analysis
