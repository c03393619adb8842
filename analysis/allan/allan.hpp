// Allan variance: the overlapping estimator and the theoretical curves of the
// usual sensor-error terms (IEEE Std 952-1997 Annex C; docs/CHECK_VALUES.md).
// Eigen only; knows nothing of sim/.
//
// Data are increments x_k = y_k dt of a rate y (gyro: rad, rate rad/s;
// accelerometer: m/s, rate m/s^2) over n intervals of dt. With the cumulative
// sums theta_0 = 0, theta_k = x_0 + ... + x_{k-1} (n + 1 points), the
// overlapping Allan variance at tau = m dt is
//   AVAR(tau) = sum_{k=0}^{n-2m} (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 tau^2 (n - 2m + 1)),
// the same as averaging clusters of m rate samples and taking half the mean
// square of successive cluster differences, over every start k.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace navmc::analysis {

/// Octave cluster sizes m = 1, 2, 4, ... with n - 2m + 1 >= 2 (at least two
/// second differences), for n samples.
std::vector<std::int64_t> octave_cluster_sizes(std::int64_t n);
/// tau = m dt for the octave cluster sizes [s].
std::vector<double> octave_taus(double dt, std::int64_t n);

/// Overlapping Allan deviation at cluster size m from theta[0..n] (n + 1
/// cumulative sums of n increments), in rate units (theta / dt). With
/// stride s > 1 only starts k that are multiples of s are used, and theta
/// holds every s-th cumulative sum (theta[j] = theta_{j s}, floor(n/s) + 1
/// points; m must be a multiple of s). Returns NaN when no term fits.
double overlapping_adev(const double* theta, std::int64_t n, double dt, std::int64_t m, std::int64_t stride = 1);
/// Number of second differences the estimator averages.
std::int64_t overlapping_terms(std::int64_t n, std::int64_t m, std::int64_t stride = 1);
/// Cumulative sums theta_0 = 0, theta_k (n + 1 values) of n increments.
std::vector<double> cumulative_sum(const std::vector<double>& increments);

/// Streaming overlapping Allan deviation of several channels with bounded
/// memory. Feed n samples with add(); then adev(). While n + 1 <= max_stored
/// every cumulative sum is kept and the estimator is the full overlapping one.
/// Longer series keep every d-th cumulative sum (d the smallest power of two
/// that fits) and evaluate cluster sizes m >= 64 d with starts at multiples of
/// d (at least 64 starts per cluster, which leaves the estimator's variance
/// practically unchanged); cluster sizes m < 64 d are evaluated fully
/// overlapping from a ring buffer of the last 2m + 1 sums. Cluster sizes of
/// the strided part are rounded to multiples of d (see cluster_sizes()).
/// No allocation in add().
class AllanAccumulator {
 public:
  AllanAccumulator(std::int64_t n_samples, int channels, std::vector<std::int64_t> cluster_sizes,
                   std::int64_t max_stored = std::int64_t{1} << 21);
  /// One sample: the increments of all channels (channels() values).
  void add(const double* increments);
  /// Allan deviation, rows = cluster sizes, cols = channels, in increment/dt units.
  /// Requires all n samples to have been added.
  Eigen::MatrixXd adev(double dt) const;
  const std::vector<std::int64_t>& cluster_sizes() const { return m_; }
  /// Number of second differences behind each row of adev().
  std::vector<std::int64_t> terms() const;
  std::int64_t stride() const { return d_; }
  int channels() const { return c_; }
  std::int64_t samples_added() const { return k_; }

 private:
  std::int64_t n_;
  int c_;
  std::vector<std::int64_t> m_;
  std::int64_t d_ = 1;
  std::vector<bool> streamed_;           // per cluster size: ring buffer (true) or stored sums
  std::vector<double> theta_;            // current cumulative sum per channel
  std::vector<double> stored_;           // every d-th cumulative sum, (n/d + 1) x channels
  std::vector<double> ring_;             // last ring_len_ cumulative sums, ring_len_ x channels
  std::int64_t ring_len_ = 0;
  std::vector<double> sum_sq_;           // streamed levels: sum of squared second differences, level x channel
  std::vector<std::int64_t> count_;      // streamed levels: number of terms
  std::int64_t k_ = 0;                   // samples added
};

/// Theoretical Allan variance of single terms [rate^2] at tau [s].
/// White rate noise of root-PSD N (ARW/VRW): N^2 / tau.
double avar_white(double N, double tau);
/// Rate random walk of root-PSD K: K^2 tau / 3.
double avar_random_walk(double K, double tau);
/// First-order Gauss-Markov of stationary sigma and correlation time T, exact
/// (docs/CHECK_VALUES.md; x = tau / T):
///   (2 sigma^2 / x) [1 - (3 - 4 e^-x + e^-2x) / (2x)]   (series for x < 1e-3).
double avar_gauss_markov(double sigma, double T, double tau);
/// Quantization of the increments with step q and the residual carried
/// (angle error = -residual, residuals independent and uniform on
/// [-q/2, q/2)): q^2 / (4 tau^2), i.e. ADEV = q / (2 tau) = sqrt(3) Q / tau
/// with the IEEE coefficient Q = q / sqrt(12).
double avar_quantization(double q, double tau);

/// The terms of one axis.
struct AllanTerms {
  double white = 0.0;                // N, root-PSD of white rate noise [rate/sqrt(Hz)]
  double random_walk = 0.0;          // K [rate sqrt(Hz)]
  double gm_sigma = 0.0;             // Gauss-Markov stationary sigma [rate]
  double gm_correlation_time = 0.0;  // [s]
  double quantization = 0.0;         // increment step q [rate s]
};
/// Root-sum-square of the terms' Allan variances (independent terms add).
double theoretical_adev(const AllanTerms& terms, double tau);

}  // namespace navmc::analysis
