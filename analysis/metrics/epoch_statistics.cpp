// Statistics over the epochs of a run; see epoch_statistics.hpp.
#include "analysis/metrics/epoch_statistics.hpp"

#include <cmath>
#include <limits>

namespace navmc::analysis {

const Interval& CountIntervals::operator()(int count) {
  auto it = cache_.find(count);
  if (it == cache_.end()) it = cache_.emplace(count, anees_interval(count, dof_, confidence_)).first;
  return it->second;
}

double InsideTally::share() const {
  return checked > 0 ? static_cast<double>(inside) / checked : std::numeric_limits<double>::quiet_NaN();
}

double inside_share(std::span<const int> count, std::span<const double> mean, int dof, double confidence) {
  return tally_inside(count, mean, dof, confidence, [](const EpochOutcome&) {}).share();
}

double effective_epochs(std::span<const double> z) {
  const auto K = static_cast<double>(z.size());
  if (z.size() < 3) return K;
  double mean = 0.0;
  for (double v : z) mean += v;
  mean /= K;
  double c0 = 0.0, c1 = 0.0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    c0 += (z[k] - mean) * (z[k] - mean);
    if (k + 1 < z.size()) c1 += (z[k] - mean) * (z[k + 1] - mean);
  }
  if (!(c0 > 0.0) || !std::isfinite(c0)) return K;
  const double rho = std::clamp(c1 / c0, 0.0, 0.999);
  return std::max(1.0, K * (1.0 - rho) / (1.0 + rho));
}

double binomial_upper_tail(int n, double p, int x_max) {
  if (x_max < 0) return 1.0;
  if (x_max >= n) return 0.0;
  const double lp = std::log(p), lq = std::log1p(-p);
  double log_term = n * lq;  // j = 0
  double log_cdf = log_term;
  for (int j = 0; j < x_max; ++j) {
    log_term += std::log(static_cast<double>(n - j) / (j + 1)) + lp - lq;  // log C(n, j+1) p^(j+1) q^(n-j-1)
    const double hi = std::max(log_cdf, log_term), lo = std::min(log_cdf, log_term);
    log_cdf = hi + std::log1p(std::exp(lo - hi));
  }
  return std::clamp(-std::expm1(log_cdf), 0.0, 1.0);
}

}  // namespace navmc::analysis
