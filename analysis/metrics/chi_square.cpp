// Chi-square distribution; see chi_square.hpp for the sources.
#include "analysis/metrics/chi_square.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace navmc::analysis {
namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();
constexpr double inf = std::numeric_limits<double>::infinity();

// Stirling-series remainder: ln Gamma(a) = (a - 1/2) ln a - a + ln(2 pi)/2 + stirlerr(a).
// Valid (to about 1e-16) for a >= 15; the next term, 691/(360360 a^11), is < 2e-16 there.
double stirlerr(double a) {
  constexpr double S0 = 1.0 / 12.0, S1 = 1.0 / 360.0, S2 = 1.0 / 1260.0, S3 = 1.0 / 1680.0,
                   S4 = 1.0 / 1188.0;
  const double a2 = a * a;
  return (S0 - (S1 - (S2 - (S3 - S4 / a2) / a2) / a2) / a2) / a;
}

// bd0(a, x) = a ln(a/x) + x - a >= 0, Loader (2000), evaluated without
// cancellation when x is close to a (series in v = (a-x)/(a+x)).
double bd0(double a, double x) {
  if (std::abs(a - x) < 0.1 * (a + x)) {
    const double v = (a - x) / (a + x);
    const double v2 = v * v;
    double s = (a - x) * v;
    double ej = 2.0 * a * v;
    for (int j = 1; j < 1000; ++j) {
      ej *= v2;
      const double s1 = s + ej / (2 * j + 1);
      if (s1 == s) return s1;
      s = s1;
    }
    return s;
  }
  return a * std::log(a / x) + x - a;
}

// ln( x^a e^-x / Gamma(a) ), the common prefactor of the series and the
// continued fraction (NR 6.2.5, 6.2.7). For large a it uses Loader's saddle-point
// form, which keeps full relative precision where a ln x and ln Gamma(a) are both
// ~1e7 and cancel. Thread-safe: tgamma instead of lgamma (which writes signgam).
double log_prefactor(double a, double x) {
  if (a < 15.0) return a * std::log(x) - x - std::log(std::tgamma(a));
  // a ln x - x - ln Gamma(a) = -bd0(a, x) + ln(a / 2pi)/2 - stirlerr(a)
  return -bd0(a, x) + 0.5 * std::log(a / (2.0 * std::numbers::pi)) - stirlerr(a);
}

int max_iterations(double a) { return 1000 + static_cast<int>(50.0 * std::sqrt(a)); }

// sum_{n>=0} x^n / (a (a+1) ... (a+n)); P(a,x) = prefactor * sum. NR 6.2.5.
double gamma_series(double a, double x) {
  double ap = a;
  double del = 1.0 / a;
  double sum = del;
  const int n_max = max_iterations(a);
  for (int n = 0; n < n_max; ++n) {
    ap += 1.0;
    del *= x / ap;
    sum += del;
    if (std::abs(del) < std::abs(sum) * eps) return sum;
  }
  throw std::runtime_error("gamma_p: series did not converge for a = " + std::to_string(a) +
                           ", x = " + std::to_string(x));
}

// Continued fraction for Q(a,x) / prefactor by the modified Lentz method. NR 6.2.7.
double gamma_continued_fraction(double a, double x) {
  constexpr double tiny = std::numeric_limits<double>::min() / eps;
  double b = x + 1.0 - a;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  const int n_max = max_iterations(a);
  for (int i = 1; i < n_max; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) <= eps) return h;
  }
  throw std::runtime_error("gamma_q: continued fraction did not converge for a = " +
                           std::to_string(a) + ", x = " + std::to_string(x));
}

void check_gamma_args(double a, double x, const char* who) {
  if (!(a > 0.0) || !(x >= 0.0) || std::isinf(a))
    throw std::domain_error(std::string(who) + ": need a > 0 finite and x >= 0, got a = " +
                            std::to_string(a) + ", x = " + std::to_string(x));
}

// Evaluates P and Q together: whichever the method gives directly is exact, the other
// is 1 minus it.
struct GammaPQ {
  double p, q;
};
GammaPQ gamma_pq(double a, double x) {
  if (x == 0.0) return {0.0, 1.0};
  if (std::isinf(x)) return {1.0, 0.0};
  const double f = std::exp(log_prefactor(a, x));
  if (x < a + 1.0) {
    const double p = f * gamma_series(a, x);
    return {p, 1.0 - p};
  }
  const double q = f * gamma_continued_fraction(a, x);
  return {1.0 - q, q};
}

// Solves CDF(x) = p (lower tail, p <= 1/2) or SF(x) = q (upper tail, q < 1/2).
// Lower tail: Newton on ln CDF as a function of ln x (nearly linear: CDF ~ c x^a near 0).
// Upper tail: Newton on ln SF as a function of x (nearly linear: SF ~ x^(a-1) e^(-x/2)).
// Every Newton proposal outside the current bracket [lo, hi] is replaced by a
// bisection (geometric when the bracket spans more than a factor 2).
double quantile_impl(double prob, bool upper, double dof) {
  const double a = 0.5 * dof;
  // Start: Wilson & Hilferty (1931); near zero, CDF ~ (x/2)^a / Gamma(a+1).
  const double z = upper ? -normal_quantile(prob) : normal_quantile(prob);
  const double w = 2.0 / (9.0 * dof);
  const double cube = 1.0 - w + z * std::sqrt(w);
  double x = dof * cube * cube * cube;
  if (!upper && a < 100.0 && (!(x > 0.0) || (dof < 2.0 && prob < 0.1))) {
    const double log_x = std::numbers::ln2 + (std::log(prob) + std::log(std::tgamma(a + 1.0))) / a;
    if (log_x < std::log(std::numeric_limits<double>::min())) return 0.0;  // underflows
    x = std::exp(log_x);
  }
  if (!(x > 0.0) || !std::isfinite(x)) x = dof;

  const double log_target = std::log(prob);
  double lo = 0.0, hi = inf;
  for (int it = 0; it < 400; ++it) {
    const GammaPQ pq = gamma_pq(a, 0.5 * x);
    const double tail = upper ? pq.q : pq.p;
    const double pdf = chi2_pdf(x, dof);
    // h(x) increasing in x in both cases
    const double h = upper ? log_target - std::log(tail) : std::log(tail) - log_target;
    if (h == 0.0) return x;
    if (h < 0.0 || std::isnan(h)) lo = x; else hi = x;
    double x_new = std::numeric_limits<double>::quiet_NaN();
    if (tail > 0.0 && pdf > 0.0 && std::isfinite(h)) {
      if (upper) {
        x_new = x - h / (pdf / tail);  // d(-ln SF)/dx = pdf / SF
      } else {
        x_new = x * std::exp(-h / (x * pdf / tail));  // d(ln CDF)/d(ln x) = x pdf / CDF
      }
    }
    if (!(x_new > lo && x_new < hi)) {
      if (std::isinf(hi)) x_new = 4.0 * std::max(lo, x);
      else if (lo == 0.0) x_new = 0.25 * hi;
      else x_new = hi > 2.0 * lo ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    }
    if (std::abs(x_new - x) <= 4.0 * eps * x_new) return x_new;
    if (std::isfinite(hi) && hi - lo <= 4.0 * eps * hi) return 0.5 * (lo + hi);
    x = x_new;
  }
  throw std::runtime_error("chi2_quantile: no convergence for p = " + std::to_string(prob) +
                           ", dof = " + std::to_string(dof));
}

}  // namespace

double gamma_p(double a, double x) {
  check_gamma_args(a, x, "gamma_p");
  return gamma_pq(a, x).p;
}

double gamma_q(double a, double x) {
  check_gamma_args(a, x, "gamma_q");
  return gamma_pq(a, x).q;
}

double chi2_cdf(double x, double dof) {
  if (std::isnan(x)) return x;
  if (x <= 0.0) return 0.0;
  return gamma_p(0.5 * dof, 0.5 * x);
}

double chi2_sf(double x, double dof) {
  if (std::isnan(x)) return x;
  if (x <= 0.0) return 1.0;
  return gamma_q(0.5 * dof, 0.5 * x);
}

double chi2_pdf(double x, double dof) {
  if (!(dof > 0.0)) throw std::domain_error("chi2_pdf: dof must be > 0");
  if (std::isnan(x)) return x;
  if (x <= 0.0) {
    if (x < 0.0) return 0.0;
    return dof < 2.0 ? inf : (dof == 2.0 ? 0.5 : 0.0);
  }
  if (std::isinf(x)) return 0.0;
  // d/dx P(a, x/2) = (x/2)^(a-1) e^(-x/2) / (2 Gamma(a)) = prefactor(a, x/2) / x
  return std::exp(log_prefactor(0.5 * dof, 0.5 * x)) / x;
}

double chi2_quantile(double p, double dof) {
  if (!(dof > 0.0) || std::isinf(dof))
    throw std::domain_error("chi2_quantile: dof must be > 0 and finite, got " + std::to_string(dof));
  if (!(p >= 0.0 && p <= 1.0))
    throw std::domain_error("chi2_quantile: p must be in [0, 1], got " + std::to_string(p));
  if (p == 0.0) return 0.0;
  if (p == 1.0) return inf;
  if (p <= 0.5) return quantile_impl(p, false, dof);
  return quantile_impl(1.0 - p, true, dof);  // 1 - p is exact for p >= 1/2 (Sterbenz)
}

double normal_quantile(double p) {
  if (!(p >= 0.0 && p <= 1.0))
    throw std::domain_error("normal_quantile: p must be in [0, 1], got " + std::to_string(p));
  if (p == 0.0) return -inf;
  if (p == 1.0) return inf;
  // P. J. Acklam's rational approximation (relative error 1.15e-9).
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p, Phi(x) = erfc(-x/sqrt 2)/2 (on the lower side,
  // the upper side uses the complement to keep relative precision).
  const double sqrt2 = std::numbers::sqrt2;
  const double sqrt2pi = std::sqrt(2.0 * std::numbers::pi);
  double e;
  if (x <= 0.0) {
    e = 0.5 * std::erfc(-x / sqrt2) - p;
  } else {
    e = (1.0 - p) - 0.5 * std::erfc(x / sqrt2);  // Phi(x) - p = (1 - p) - (1 - Phi(x))
  }
  const double u = e * sqrt2pi * std::exp(0.5 * x * x);
  if (std::isfinite(u)) x = x - u / (1.0 + 0.5 * x * u);
  return x;
}

Interval chi2_interval(double dof, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::domain_error("chi2_interval: confidence must be in (0, 1), got " +
                            std::to_string(confidence));
  const double tail = 0.5 * (1.0 - confidence);
  if (!(dof > 0.0) || std::isinf(dof))
    throw std::domain_error("chi2_interval: dof must be > 0 and finite, got " + std::to_string(dof));
  return {quantile_impl(tail, false, dof), quantile_impl(tail, true, dof)};
}

Interval anees_interval(int trials, int dof, double confidence) {
  if (trials < 1 || dof < 1)
    throw std::domain_error("anees_interval: need trials >= 1 and dof >= 1, got " +
                            std::to_string(trials) + ", " + std::to_string(dof));
  const double n_total = static_cast<double>(trials) * static_cast<double>(dof);
  const Interval r = chi2_interval(n_total, confidence);
  return {r.lower / trials, r.upper / trials};
}

}  // namespace navmc::analysis
