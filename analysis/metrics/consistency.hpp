/// @file consistency.hpp
/// @brief Filter consistency checks for your own tests: NEES, ANEES, NIS, CEP.
///
/// This header is usable on its own: it needs Eigen and `chi_square.hpp` only, not
/// the rest of navmc (link `navmc::analysis`). It answers the question "are my
/// filter's covariances honest?" from a Monte-Carlo run of *your* filter.
///
/// Theory (Bar-Shalom, Li, Kirubarajan 2001, sec. 5.4.2): with the estimation error
/// e_k = x_hat_k - x_k of an n-dimensional state and the filter's covariance P_k,
/// the normalized estimation error squared NEES_k = e_k^T P_k^-1 e_k of a consistent
/// filter is chi-square with n degrees of freedom. Averaged over N independent trials,
/// N * ANEES_k is chi-square(N n), which gives a two-sided 95% interval for ANEES_k
/// (see anees_interval()). The same holds for the normalized innovation squared
/// NIS_k = nu_k^T S_k^-1 nu_k of an m-dimensional measurement.
/// A consistent filter's ANEES lies inside the interval at about 95% of the epochs,
/// never at all of them; an overconfident filter (P too small) lies above it,
/// a pessimistic one below it.
///
/// Example, a GoogleTest asserting that a filter is consistent
/// (tests/analysis/test_consistency_example.cpp is a complete, commented version):
/// @code
/// #include "analysis/metrics/consistency.hpp"
///
/// TEST(MyFilter, IsConsistent) {
///   constexpr int trials = 200, epochs = 100, n = 2, m = 1;
///   navmc::analysis::ConsistencyCheck check(epochs, /*nees_dof=*/n, /*nis_dof=*/m);
///   for (int trial = 0; trial < trials; ++trial) {
///     MyFilter filter(...);  MyTruth truth(seed, trial);   // independent noise per trial
///     for (int k = 0; k < epochs; ++k) {
///       truth.step();  filter.predict();
///       const Eigen::Matrix<double, 1, 1> nu = truth.measure() - filter.predicted_measurement();
///       check.add_innovation(k, nu, filter.innovation_covariance());
///       filter.update(...);
///       const Eigen::Vector2d e = filter.x() - truth.x();   // estimated minus true
///       check.add_error(k, e, filter.P());                   // accumulates NEES_k
///     }
///   }
///   const navmc::analysis::Verdict v = check.verdict();
///   EXPECT_TRUE(v.pass) << v.describe();
/// }
/// @endcode
///
/// Choosing `required_share`: at a consistent filter each epoch is inside with
/// probability `confidence` (0.95); with K epochs the share inside is roughly
/// binomial(K, 0.95)/K, widened by the correlation between neighbouring epochs.
/// The default 0.90 is 2.3 standard deviations below 0.95 for K = 100 independent
/// epochs (3.2 for K = 200); an overconfident filter is typically inside at almost
/// no epoch. What counts is the number of *independent* epochs, not K: the ANEES of
/// neighbouring epochs is correlated as the errors are, and more trials do not
/// help (each epoch is inside with probability 0.95 whatever N). With errors
/// correlated over tau seconds, a run of T seconds holds about T / tau independent
/// epochs; with 10 of them, 90% allows one epoch outside and a consistent filter
/// fails with probability 9%. Sample epochs further apart than tau, or run longer:
/// the binomial(K_eff, 0.05) tail above (1 - required_share) K_eff is the
/// false-failure probability of your test.
///
/// Using it from your own project (after `cmake --install` of navmc):
/// @code{.cmake}
/// find_package(navmc 0.1 REQUIRED)            # CMAKE_PREFIX_PATH = the install prefix
/// target_link_libraries(my_tests PRIVATE navmc::analysis GTest::gtest_main)
/// @endcode
/// navmc::analysis brings Eigen and C++20; include headers by their repository
/// path, e.g. `#include "analysis/metrics/consistency.hpp"`. For per-component
/// ensemble statistics (mean, RMS, predicted sigma, several NEES blocks) see
/// `analysis/metrics/ensemble.hpp` (EnsembleAccumulator), which navmc itself uses.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/metrics/chi_square.hpp"

namespace navmc::analysis {

/// NEES e^T P^-1 e by a Cholesky (LLT) solve, never an inverse: with P = L L^T,
/// NEES = |L^-1 e|^2. Only the lower triangle of P is read. A P that is not
/// positive definite gives +infinity (so it fails every bound); a NaN in e gives NaN.
/// Works for fixed-size (no heap allocation) and dynamic Eigen types.
/// @throws std::invalid_argument if e is not a vector of P's size or P is not square.
template <class DerivedE, class DerivedP>
double nees(const Eigen::MatrixBase<DerivedE>& e, const Eigen::MatrixBase<DerivedP>& P) {
  if (e.cols() != 1 || P.rows() != P.cols() || e.rows() != P.rows())
    throw std::invalid_argument("nees: need an n-vector and an n x n matrix, got " +
                                std::to_string(e.rows()) + "x" + std::to_string(e.cols()) +
                                " and " + std::to_string(P.rows()) + "x" +
                                std::to_string(P.cols()));
  using Matrix = typename DerivedP::PlainObject;
  const Eigen::LLT<Matrix> llt(P.derived());
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const typename DerivedE::PlainObject y = llt.matrixL().solve(e.derived());
  return y.squaredNorm();
}

/// Non-template overload for dynamic vectors and matrices.
double nees(const Eigen::VectorXd& e, const Eigen::MatrixXd& P);

/// Empirical p-quantile of the finite values (NaNs are dropped): the k-th smallest
/// value with k = ceil(p n), i.e. the inverse of the empirical CDF (Hyndman & Fan
/// 1996, definition 1). At least a share p of the values are <= the result and it is
/// always one of the values. NaN if no finite value. @throws std::domain_error unless
/// 0 < p <= 1.
double empirical_quantile(std::vector<double> values, double p);

/// Circular error probable: the radius holding a share p of the horizontal errors
/// (p = 0.5: CEP50, p = 0.95: CEP95), by empirical_quantile().
inline double cep(std::vector<double> horizontal_errors, double p) {
  return empirical_quantile(std::move(horizontal_errors), p);
}

/// The outcome of a consistency check: print describe() when it fails.
struct Verdict {
  bool pass = false;               ///< inside_share >= required_share (and epochs were checked)
  double inside_share = 0.0;       ///< share of the checked epochs inside the bounds
  double required_share = 0.0;     ///< threshold used
  int epochs_checked = 0;          ///< epochs that had at least one trial
  std::vector<int> failing_epochs; ///< the first few epochs outside the bounds
  std::string summary;             ///< human-readable explanation, built with the verdict
  /// A one-paragraph explanation: statistic, bounds, share inside, the first failing
  /// epochs with their values, and whether the filter looks over- or under-confident.
  [[nodiscard]] std::string describe() const { return summary; }
};

/// Per-epoch averaged statistic (ANEES or average NIS) with its chi-square bounds.
/// Streaming: values are added one at a time, in any epoch order; the result depends
/// only on the order of the additions.
class EpochAverage {
 public:
  EpochAverage() = default;
  EpochAverage(int epochs, int dof);

  void add(int epoch, double value);  ///< NaN values are ignored (not available)

  [[nodiscard]] int epochs() const { return static_cast<int>(count_.size()); }
  [[nodiscard]] int dof() const { return dof_; }
  [[nodiscard]] int count(int epoch) const;  ///< values averaged at this epoch
  [[nodiscard]] double mean(int epoch) const;  ///< NaN if count is 0
  /// anees_interval(count(epoch), dof, confidence); {NaN, NaN} if count is 0.
  [[nodiscard]] Interval bounds(int epoch, double confidence = 0.95) const;
  /// Share of the epochs with data whose mean lies inside its bounds (NaN if none).
  [[nodiscard]] double inside_share(double confidence = 0.95) const;
  /// Mean over all values of all epochs, and its interval: the values of a consistent
  /// filter's NIS are independent in time, so sum ~ chi-square(total count * dof).
  /// For NIS only: NEES values of neighbouring epochs are correlated (so are the
  /// estimation errors), and the interval would be far too narrow for them. With
  /// M updates x N trials the interval is very tight (about +-3.3 sqrt(2 dof / (M N))
  /// at 99.9%), so it detects small mismatches; its 95% version fails a consistent
  /// filter 5% of the time by construction: a test should assert a wider one.
  [[nodiscard]] double overall_mean() const;
  [[nodiscard]] int total_count() const;
  [[nodiscard]] Interval overall_bounds(double confidence = 0.95) const;
  /// Verdict over the epochs; `name` labels the statistic in the summary text.
  [[nodiscard]] Verdict verdict(const std::string& name, double required_share,
                                double confidence = 0.95, int max_listed = 10) const;

 private:
  void check_epoch(int epoch) const;
  int dof_ = 0;
  std::vector<int> count_;
  std::vector<double> mean_;  // running means, updated m += (x - m) / n
};

/// Consistency of a filter over Monte-Carlo trials: feed, for every trial and epoch,
/// the estimation error (estimated minus true) with the filter's covariance, and
/// optionally the innovation with its covariance. Then ask for a Verdict.
///
/// The number of trials is counted per epoch, so epochs where only some trials have
/// data (e.g. measurement epochs) get bounds for their own count. Not thread-safe:
/// feed it from one thread, trial after trial, for reproducible bits.
class ConsistencyCheck {
 public:
  struct Options {
    double confidence = 0.95;     ///< two-sided probability of the bounds
    double required_share = 0.90; ///< verdict threshold on the share of epochs inside
    int max_listed = 10;          ///< failing epochs listed in the verdict
  };

  /// @param epochs number of epochs per trial (index 0 .. epochs-1)
  /// @param nees_dof state (error) dimension n; 0 if you only check NIS
  /// @param nis_dof measurement dimension m; 0 if you only check NEES
  ConsistencyCheck(int epochs, int nees_dof, int nis_dof = 0);
  ConsistencyCheck(int epochs, int nees_dof, int nis_dof, Options options);

  /// Adds one trial's error at one epoch; returns its NEES (see nees()).
  template <class DerivedE, class DerivedP>
  double add_error(int epoch, const Eigen::MatrixBase<DerivedE>& error,
                   const Eigen::MatrixBase<DerivedP>& P) {
    check_dim(error.rows(), nees_.dof(), "add_error");
    const double value = nees(error, P);
    nees_.add(epoch, value);
    return value;
  }
  /// Adds a NEES value you computed yourself.
  void add_nees(int epoch, double value) { nees_.add(epoch, value); }

  /// Adds one trial's innovation nu = z - h(x_predicted) with its covariance
  /// S = H P H^T + R at one epoch; returns the NIS.
  template <class DerivedN, class DerivedS>
  double add_innovation(int epoch, const Eigen::MatrixBase<DerivedN>& nu,
                        const Eigen::MatrixBase<DerivedS>& S) {
    check_dim(nu.rows(), nis_.dof(), "add_innovation");
    const double value = nees(nu, S);
    nis_.add(epoch, value);
    return value;
  }
  /// Adds an NIS value you computed yourself.
  void add_nis(int epoch, double value) { nis_.add(epoch, value); }

  [[nodiscard]] int epochs() const { return nees_.epochs(); }
  [[nodiscard]] const Options& options() const { return options_; }

  /// ANEES at an epoch (NaN before any trial) and its bounds for that epoch's count.
  [[nodiscard]] double anees(int epoch) const { return nees_.mean(epoch); }
  [[nodiscard]] Interval anees_bounds(int epoch) const {
    return nees_.bounds(epoch, options_.confidence);
  }
  [[nodiscard]] int trials(int epoch) const { return nees_.count(epoch); }
  [[nodiscard]] double nees_inside_share() const { return nees_.inside_share(options_.confidence); }

  /// Average NIS at an epoch, its bounds, the share of epochs inside, and the mean
  /// over all epochs and trials with its (much tighter) interval.
  [[nodiscard]] double mean_nis(int epoch) const { return nis_.mean(epoch); }
  [[nodiscard]] Interval nis_bounds(int epoch) const { return nis_.bounds(epoch, options_.confidence); }
  [[nodiscard]] double nis_inside_share() const { return nis_.inside_share(options_.confidence); }
  [[nodiscard]] double overall_mean_nis() const { return nis_.overall_mean(); }
  [[nodiscard]] Interval overall_nis_bounds() const { return nis_.overall_bounds(options_.confidence); }

  /// Verdict on the ANEES (share of epochs inside the bounds >= required_share).
  [[nodiscard]] Verdict nees_verdict() const;
  /// Verdict on the average NIS per epoch.
  [[nodiscard]] Verdict nis_verdict() const;
  /// Both: passes when every statistic that received data passes; fails if none did.
  [[nodiscard]] Verdict verdict() const;

  /// The underlying per-epoch averages.
  [[nodiscard]] const EpochAverage& nees_average() const { return nees_; }
  [[nodiscard]] const EpochAverage& nis_average() const { return nis_; }

 private:
  static void check_dim(Eigen::Index got, int dof, const char* who);
  Options options_;
  EpochAverage nees_;
  EpochAverage nis_;
};

}  // namespace navmc::analysis
