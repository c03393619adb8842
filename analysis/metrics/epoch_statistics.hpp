// Statistics over the epochs of a run: how many epoch averages (ANEES, average
// NIS) lie inside their chi-square interval, how many independent epochs a
// series is worth, and how likely a consistent filter is to miss a share
// threshold. Used by ConsistencyCheck (consistency.hpp), EnsembleAccumulator
// (ensemble.hpp) and the consistency gate (checks.hpp).
//
// Theory (Bar-Shalom, Li, Kirubarajan 2001, sec. 5.4.2): at a consistent filter
// the average of N values of a dof-dimensional block is chi-square(N dof) / N,
// so each epoch's average lies in anees_interval(N_k, dof, c) with probability
// c. The number of epochs inside is then binomial(K_eff, c) over the K_eff
// independent epochs of the run.
#pragma once

#include <algorithm>
#include <cstddef>
#include <map>
#include <span>

#include "analysis/metrics/chi_square.hpp"

namespace navmc::analysis {

/// The interval of an epoch average by the number of values it averages:
/// anees_interval(count, dof, confidence), computed once per distinct count
/// (the counts of a run take few values; each interval costs two quantiles).
class CountIntervals {
 public:
  CountIntervals(int dof, double confidence) : dof_(dof), confidence_(confidence) {}
  /// @throws std::domain_error (from anees_interval) for count < 1 or dof < 1.
  const Interval& operator()(int count);

 private:
  int dof_;
  double confidence_;
  std::map<int, Interval> cache_;
};

/// One epoch's average compared with the interval for its count.
struct EpochOutcome {
  std::size_t epoch = 0;  ///< index in the series
  int count = 0;          ///< values averaged (>= 1)
  double mean = 0.0;      ///< the average
  Interval bounds;        ///< anees_interval(count, dof, confidence)
  bool inside = false;    ///< bounds.contains(mean)
};

/// Where the compared epochs of a series lie relative to their intervals.
struct InsideTally {
  int checked = 0;    ///< epochs compared (those with data that were selected)
  int inside = 0;     ///< inside their interval
  int above = 0;      ///< above it: covariance too small (overconfident); an infinite NEES is above
  int below = 0;      ///< below it (or NaN): covariance too large (pessimistic)
  int count_min = 0;  ///< fewest values averaged at a compared epoch (0: none compared)
  int count_max = 0;  ///< most values averaged at a compared epoch (0: none compared)
  /// inside / checked; NaN when no epoch was compared.
  [[nodiscard]] double share() const;
};

/// Compares, in epoch order, each average mean[k] that has data (count[k] > 0)
/// and that keep(k) selects with anees_interval(count[k], dof, confidence), and
/// calls visit(const EpochOutcome&) for each. `count` and `mean` have the same size.
template <class Keep, class Visit>
InsideTally tally_inside(std::span<const int> count, std::span<const double> mean, int dof, double confidence,
                         Keep&& keep, Visit&& visit) {
  CountIntervals intervals(dof, confidence);
  InsideTally t;
  for (std::size_t k = 0; k < count.size(); ++k) {
    const int n = count[k];
    if (n == 0 || !keep(k)) continue;
    const Interval& bounds = intervals(n);
    const EpochOutcome o{k, n, mean[k], bounds, bounds.contains(mean[k])};
    t.count_min = t.checked == 0 ? n : std::min(t.count_min, n);
    t.count_max = std::max(t.count_max, n);
    ++t.checked;
    if (o.inside) {
      ++t.inside;
    } else {
      (o.mean > o.bounds.upper ? t.above : t.below) += 1;
    }
    visit(o);
  }
  return t;
}

/// tally_inside over every epoch with data.
template <class Visit>
InsideTally tally_inside(std::span<const int> count, std::span<const double> mean, int dof, double confidence,
                         Visit&& visit) {
  return tally_inside(count, mean, dof, confidence, [](std::size_t) { return true; }, visit);
}

/// Share of the epochs with data (count[k] > 0) whose average lies inside the
/// interval for its count; NaN if no epoch has data.
[[nodiscard]] double inside_share(std::span<const int> count, std::span<const double> mean, int dof,
                                  double confidence);

/// How many independent epochs a series of epoch statistics is worth. The
/// averages of neighbouring epochs are correlated (the errors are), and the
/// share of epochs inside the interval varies with the number of independent
/// epochs, not with K. Rough and conservative, as for an AR(1) series: from the
/// lag-1 sample autocorrelation rho (clamped to [0, 0.999]) of the series z
/// (navmc passes standardized averages (m_k - dof) / sqrt(2 dof / n_k)),
/// K_eff = K (1 - rho) / (1 + rho), at least 1. Series shorter than 3, or with
/// no finite positive variance, count their K epochs.
[[nodiscard]] double effective_epochs(std::span<const double> z);

/// P(X > x_max) for X ~ binomial(n, p), 0 < p < 1: the probability that a
/// consistent filter has more than x_max of n independent epochs outside an
/// interval of confidence 1 - p. Summed in the log domain (no lgamma: thread-safe);
/// 1 for x_max < 0, 0 for x_max >= n.
[[nodiscard]] double binomial_upper_tail(int n, double p, int x_max);

}  // namespace navmc::analysis
