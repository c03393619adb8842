// Fitting the IEEE Std 952 error terms of an IMU axis to its overlapping
// Allan variance, and the confidence interval of an Allan deviation.
// Eigen only; knows nothing of sim/ or app/.
//
// References
//  [1] IEEE Std 952-1997 (R2008), Annex C (Allan variance of the terms):
//      quantization 3 Q^2 / tau^2 (= q^2 / (4 tau^2) for navmc's increment
//      step q = sqrt(12) Q), angle/velocity random walk N^2 / tau, bias
//      instability (flicker) floor (2 B^2 / pi) ln 2, i.e. ADEV = 0.664 B,
//      rate random walk K^2 tau / 3, rate ramp R^2 tau^2 / 2.
//  [2] D. A. Howe, D. W. Allan, J. A. Barnes, "Properties of signal sources
//      and measurement methods", Proc. 35th Frequency Control Symposium (1981),
//      the simple approximations of the equivalent degrees of freedom (edf) of
//      the overlapping Allan variance, as tabulated in W. J. Riley, Handbook of
//      Frequency Stability Analysis, NIST SP 1065 (2008), sec. 5.2.3 Table 5.
//      N there is the number of phase (here: cumulative increment) points,
//      N = n + 1 for n increments.
//  [3] C. L. Lawson, R. J. Hanson, Solving Least Squares Problems (1974),
//      ch. 23: the active-set algorithm NNLS for min |A x - b| subject to x >= 0.
//
// Confidence interval ([2], NIST SP 1065 sec. 5.2.2): edf * AVAR_est / AVAR is
// chi-square with edf degrees of freedom, so the interval of the true ADEV is
//   [ADEV sqrt(edf / chi2_{(1+c)/2}(edf)), ADEV sqrt(edf / chi2_{(1-c)/2}(edf))].
//
// The fit (fit_allan). The model Allan variance of one axis is linear in the
// coefficients c = (q^2, N^2, sigma^2, K^2, R^2) for a fixed Gauss-Markov
// correlation time T:
//   AVAR(tau) = q^2 / (4 tau^2) + N^2 / tau + sigma^2 g(tau; T) + K^2 tau / 3 + R^2 tau^2 / 2,
// with g the exact first-order Gauss-Markov Allan variance of unit sigma
// (avar_gauss_markov). It minimizes the weighted sum of squares
//   chi2 = sum_i w_i (AVAR_data(tau_i) - AVAR(tau_i))^2,  w_i = edf_i / (2 AVAR_ref(tau_i)^2),
// (the estimator's variance is 2 AVAR^2 / edf) with c >= 0 by NNLS [3] for each
// T, and over T by a grid (10 per decade) refined by golden-section search,
// the axes of a triad sharing one T (chi2 summed over them). The weights
// are iterated (passes): the first pass takes AVAR_ref = the data and the
// white-rate edf; later passes take AVAR_ref = the previous fit and the edf of
// the noise type of its local log-log slope (oadev_edf_for_slope), which avoids
// the downward bias of data-derived weights. The optional terms (quantization,
// rate ramp) are kept only when removing them raises chi2 by more than
// keep_threshold. Standard errors assume independent taus (octave estimates
// are positively correlated, so they are optimistic by a factor of order 1.5).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "analysis/allan/allan.hpp"
#include "analysis/metrics/chi_square.hpp"

namespace navmc::analysis {

// ---------------------------------------------------------------- edf, intervals

/// Power-law noise of the rate y, S_y(f) ~ f^alpha, and the IMU term that produces it.
enum class NoiseType {
  white_phase,       // alpha = +2: white angle / velocity (quantization); AVAR ~ tau^-2
  flicker_phase,     // alpha = +1: flicker angle; AVAR ~ tau^-2 (log factor)
  white_rate,        // alpha =  0: white rate (ARW / VRW); AVAR ~ tau^-1
  flicker_rate,      // alpha = -1: flicker rate (bias instability floor); AVAR ~ tau^0
  random_walk_rate,  // alpha = -2: rate random walk; AVAR ~ tau^+1
};

/// Equivalent degrees of freedom of the overlapping Allan variance at cluster
/// size m of n increments ([2], Table 5; N = n + 1). Requires 1 <= m and
/// 2m <= n; the result is at least 1.
double oadev_edf(std::int64_t n, std::int64_t m, NoiseType type);

/// The edf for a local slope mu = d ln AVAR / d ln tau (a heuristic noise
/// identification for mixtures): ln edf interpolated linearly in mu between
/// white phase (mu = -2), white rate (-1), flicker rate (0) and random-walk
/// rate (+1), clamped outside [-2, +1] (a ramp, mu = +2, takes the random-walk edf).
double oadev_edf_for_slope(std::int64_t n, std::int64_t m, double mu);

/// Two-sided interval of the true ADEV holding it with probability
/// `confidence`, from an estimate `adev` with `edf` degrees of freedom (see
/// the header comment). Chi-square quantiles from chi_square.hpp up to
/// edf = 1e6, Wilson-Hilferty (relative error below 1e-9 there) beyond.
Interval adev_interval(double adev, double edf, double confidence = 0.95);

// ---------------------------------------------------------------- building blocks

/// Rate ramp R [rate/s]: AVAR R^2 tau^2 / 2 ([1]).
double avar_ramp(double R, double tau);

/// IEEE bias-instability floor factor sqrt(2 ln 2 / pi) = 0.6643 ([1]):
/// a flicker floor of Allan deviation F has B = F / 0.6643.
double flicker_floor_factor();

/// Maximum of the Allan deviation of a first-order Gauss-Markov process:
/// at tau = 1.89262 T, sqrt(AVAR) = 0.61736 sigma (found by golden-section search).
struct GaussMarkovPeak {
  double tau = 0.0;   // [s]
  double adev = 0.0;  // [rate]
};
GaussMarkovPeak gauss_markov_peak(double sigma, double correlation_time);

/// Non-negative least squares min |A x - b|, x >= 0 (Lawson-Hanson [3]).
/// Columns are scaled to unit norm internally; an all-zero column gets x = 0.
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

// ---------------------------------------------------------------- the fit

/// Overlapping Allan deviation of one or more axes at common taus.
struct AllanCurve {
  std::vector<double> tau;                 // averaging times [s]
  std::vector<std::int64_t> cluster_size;  // m = tau / dt
  std::int64_t samples = 0;                // n increments behind the estimates
  Eigen::MatrixXd adev;                    // rows = tau, cols = axes [rate]; NaN or <= 0: unused
};

struct AllanFitOptions {
  double confidence = 0.95;           // of the intervals reported
  bool quantization = true;           // terms that may enter the model
  bool white = true;
  bool gauss_markov = true;
  bool random_walk = true;
  bool ramp = true;
  double min_correlation_time = 0.0;  // T search range [s]; 0 = the smallest tau
  double max_correlation_time = 0.0;  // 0 = the largest tau
  double keep_threshold = 10.83;      // chi2 rise needed to keep quantization / ramp (chi2(1) at 0.999)
  int passes = 4;                     // weight iterations (>= 1)
};

/// The taus where one term's Allan variance is the largest of the fitted
/// terms (first and last such tau of a grid of 20 per decade over the data's
/// taus); NaN when the term never dominates.
struct TauRange {
  double lo = std::numeric_limits<double>::quiet_NaN();  // [s]
  double hi = std::numeric_limits<double>::quiet_NaN();  // [s]
  [[nodiscard]] bool empty() const { return !(lo <= hi); }
};

/// The fitted terms of one axis. Units: `rate` is rad/s or m/s^2 (what the
/// ADEV is in).
struct AxisFit {
  AllanTerms terms;                 // q [rate s], N [rate/sqrt(Hz)], GM sigma [rate] and T [s], K [rate sqrt(Hz)]
  double ramp = 0.0;                // rate ramp R [rate/s]
  double bias_instability = 0.0;    // IEEE B = peak ADEV of the GM part / 0.664 [rate]
  double min_adev = 0.0;            // minimum of the fitted ADEV over the data's taus [rate]
  double tau_at_min_adev = 0.0;     // [s]
  // 1-sigma standard errors (independent taus, T fixed; NaN for a term fitted as zero)
  double quantization_se = std::numeric_limits<double>::quiet_NaN();
  double white_se = std::numeric_limits<double>::quiet_NaN();
  double gm_sigma_se = std::numeric_limits<double>::quiet_NaN();
  double random_walk_se = std::numeric_limits<double>::quiet_NaN();
  double ramp_se = std::numeric_limits<double>::quiet_NaN();
  TauRange quantization_range, white_range, gauss_markov_range, random_walk_range, ramp_range;
  double chi2 = 0.0;                // weighted sum of squares at the solution
  int taus_used = 0;                // taus with valid data
  int taus_inside = 0;              // of them, fitted ADEV inside the data's interval
};

struct AllanFit {
  std::vector<AxisFit> axes;
  double correlation_time = 0.0;       // common GM correlation time [s] (0: no GM term fitted)
  double correlation_time_log_se = std::numeric_limits<double>::quiet_NaN();  // 1-sigma of ln T (profile chi2)
  Eigen::MatrixXd fit;                 // fitted ADEV at the data's taus, rows = tau, cols = axes [rate]
  Eigen::MatrixXd edf;                 // edf of each estimate (noise type from the fit's slope)
  Eigen::MatrixXd lower, upper;        // confidence interval of each estimate [rate]
};

/// Allan variance of the fitted model of one axis (the five terms) [rate^2].
double model_avar(const AxisFit& axis, double tau);
double model_adev(const AxisFit& axis, double tau);

/// Fits every column of `data` (the axes of one triad share T). Throws
/// std::invalid_argument for inconsistent sizes or fewer than 2 valid taus.
AllanFit fit_allan(const AllanCurve& data, const AllanFitOptions& options = {});

}  // namespace navmc::analysis
