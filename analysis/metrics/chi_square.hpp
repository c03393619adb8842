// Chi-square distribution: regularized incomplete gamma function, CDF, quantile,
// and the two-sided consistency intervals used for NEES / NIS tests.
//
// Sources: Numerical Recipes (3rd ed.) sec. 6.2 (series and continued fraction of
// the incomplete gamma function); Loader (2000), "Fast and accurate computation of
// binomial probabilities" (the saddle-point form of x^a e^-x / Gamma(a) that keeps
// full precision for large a); Wilson & Hilferty (1931) for the quantile start;
// Bar-Shalom, Li, Kirubarajan (2001) sec. 5.4.2 for the ANEES interval.
//
// Everything here is pure, thread-safe (no lgamma/signgam), and depends on the
// C++ standard library alone.
#pragma once

namespace navmc::analysis {

/// Closed interval [lower, upper].
struct Interval {
  double lower = 0.0;
  double upper = 0.0;
  /// True when lower <= v <= upper (false for NaN).
  [[nodiscard]] bool contains(double v) const { return v >= lower && v <= upper; }
};

/// Regularized lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a),
/// a > 0, x >= 0. Relative accuracy about 1e-14 for a up to 1e7.
/// Throws std::domain_error for a <= 0, x < 0 or NaN arguments.
[[nodiscard]] double gamma_p(double a, double x);

/// Regularized upper incomplete gamma function Q(a, x) = 1 - P(a, x), computed
/// directly (no cancellation in the upper tail).
[[nodiscard]] double gamma_q(double a, double x);

/// Chi-square CDF with dof degrees of freedom: P(dof/2, x/2). x <= 0 gives 0.
[[nodiscard]] double chi2_cdf(double x, double dof);

/// Chi-square survival function 1 - CDF, accurate in the upper tail.
[[nodiscard]] double chi2_sf(double x, double dof);

/// Chi-square probability density.
[[nodiscard]] double chi2_pdf(double x, double dof);

/// Chi-square quantile: the x with chi2_cdf(x, dof) = p, 0 < p < 1, dof > 0.
/// Relative accuracy better than 1e-12 for dof from 0.1 to 1e7 and
/// p in [1e-300, 1 - 1e-16]. Wilson-Hilferty start, then Newton steps kept
/// inside a bisection bracket. p = 0 gives 0, p = 1 gives +inf.
[[nodiscard]] double chi2_quantile(double p, double dof);

/// Standard normal quantile (Acklam's rational approximation refined by one
/// Halley step on erfc), relative accuracy about 1e-15.
[[nodiscard]] double normal_quantile(double p);

/// Two-sided interval holding a chi-square(dof) variable with the given
/// probability: [quantile((1-c)/2), quantile((1+c)/2)].
[[nodiscard]] Interval chi2_interval(double dof, double confidence = 0.95);

/// Two-sided interval for the average NEES (ANEES) of `trials` independent
/// trials of a `dof`-dimensional block: N * ANEES ~ chi-square(N n), so the
/// interval is [chi2_quantile((1-c)/2, N n) / N, chi2_quantile((1+c)/2, N n) / N].
/// Bar-Shalom et al. (2001) eq. (5.4.2-9). Also used for the average NIS.
[[nodiscard]] Interval anees_interval(int trials, int dof, double confidence = 0.95);

}  // namespace navmc::analysis
