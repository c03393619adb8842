#include "analysis/allan/allan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace navmc::analysis {

std::vector<std::int64_t> octave_cluster_sizes(std::int64_t n) {
  std::vector<std::int64_t> m;
  for (std::int64_t k = 1; n - 2 * k + 1 >= 2; k *= 2) m.push_back(k);
  return m;
}

std::vector<double> octave_taus(double dt, std::int64_t n) {
  std::vector<double> tau;
  for (const std::int64_t m : octave_cluster_sizes(n)) tau.push_back(static_cast<double>(m) * dt);
  return tau;
}

std::int64_t overlapping_terms(std::int64_t n, std::int64_t m, std::int64_t stride) {
  if (m < 1 || stride < 1 || m % stride != 0) return 0;
  const std::int64_t last = n / stride;  // theta index of the last stored sum
  const std::int64_t M = m / stride;
  return std::max<std::int64_t>(0, last - 2 * M + 1);
}

double overlapping_adev(const double* theta, std::int64_t n, double dt, std::int64_t m, std::int64_t stride) {
  const std::int64_t terms = overlapping_terms(n, m, stride);
  if (terms <= 0) return std::numeric_limits<double>::quiet_NaN();
  const std::int64_t M = m / stride;
  double sum = 0.0;
  for (std::int64_t j = 0; j < terms; ++j) {
    const double d2 = theta[j + 2 * M] - 2.0 * theta[j + M] + theta[j];
    sum += d2 * d2;
  }
  const double tau = static_cast<double>(m) * dt;
  return std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(terms)));
}

std::vector<double> cumulative_sum(const std::vector<double>& x) {
  std::vector<double> theta(x.size() + 1);
  theta[0] = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) theta[k + 1] = theta[k] + x[k];
  return theta;
}

// ---------------------------------------------------------------- accumulator

namespace {
constexpr std::int64_t kMinStarts = 64;  // strided levels have at least this many starts per cluster
}

AllanAccumulator::AllanAccumulator(std::int64_t n_samples, int channels, std::vector<std::int64_t> m,
                                   std::int64_t max_stored)
    : n_(n_samples), c_(channels), m_(std::move(m)) {
  if (n_ < 2 || c_ < 1 || max_stored < 2) throw std::invalid_argument("AllanAccumulator: bad sizes");
  while (n_ / d_ + 1 > max_stored) d_ *= 2;
  std::int64_t ring_m = 0;
  streamed_.assign(m_.size(), false);
  for (std::size_t i = 0; i < m_.size(); ++i) {
    if (m_[i] < 1 || 2 * m_[i] > n_)
      throw std::invalid_argument("AllanAccumulator: cluster size " + std::to_string(m_[i]) + " outside [1, n/2]");
    if (d_ > 1 && m_[i] < kMinStarts * d_) {
      streamed_[i] = true;
      ring_m = std::max(ring_m, m_[i]);
    } else if (m_[i] % d_ != 0) {
      m_[i] = std::max<std::int64_t>(d_, (m_[i] + d_ / 2) / d_ * d_);  // round to a multiple of the stride
    }
  }
  theta_.assign(static_cast<std::size_t>(c_), 0.0);
  stored_.assign(static_cast<std::size_t>((n_ / d_ + 1) * c_), 0.0);  // sum 0 is theta_0 = 0
  ring_len_ = ring_m > 0 ? 2 * ring_m + 1 : 0;
  ring_.assign(static_cast<std::size_t>(ring_len_ * c_), 0.0);
  sum_sq_.assign(m_.size() * static_cast<std::size_t>(c_), 0.0);
  count_.assign(m_.size(), 0);
}

void AllanAccumulator::add(const double* x) {
  if (k_ >= n_) throw std::logic_error("AllanAccumulator: more samples than announced");
  ++k_;  // theta_k_ is being formed
  for (int c = 0; c < c_; ++c) theta_[static_cast<std::size_t>(c)] += x[c];
  if (k_ % d_ == 0) {
    double* dst = &stored_[static_cast<std::size_t>((k_ / d_) * c_)];
    for (int c = 0; c < c_; ++c) dst[c] = theta_[static_cast<std::size_t>(c)];
  }
  if (ring_len_ == 0) return;
  // ring slot of theta_j is j mod ring_len_ (theta_0 = 0 is in slot 0 already)
  double* slot = &ring_[static_cast<std::size_t>((k_ % ring_len_) * c_)];
  for (int c = 0; c < c_; ++c) slot[c] = theta_[static_cast<std::size_t>(c)];
  for (std::size_t i = 0; i < m_.size(); ++i) {
    if (!streamed_[i]) continue;
    const std::int64_t m = m_[i];
    if (k_ < 2 * m) continue;
    const double* a = &ring_[static_cast<std::size_t>(((k_ - m) % ring_len_) * c_)];
    const double* b = &ring_[static_cast<std::size_t>(((k_ - 2 * m) % ring_len_) * c_)];
    double* s = &sum_sq_[i * static_cast<std::size_t>(c_)];
    for (int c = 0; c < c_; ++c) {
      const double d2 = slot[c] - 2.0 * a[c] + b[c];
      s[c] += d2 * d2;
    }
    ++count_[i];
  }
}

std::vector<std::int64_t> AllanAccumulator::terms() const {
  std::vector<std::int64_t> t(m_.size());
  for (std::size_t i = 0; i < m_.size(); ++i) t[i] = streamed_[i] ? count_[i] : overlapping_terms(n_, m_[i], d_);
  return t;
}

Eigen::MatrixXd AllanAccumulator::adev(double dt) const {
  if (k_ != n_) throw std::logic_error("AllanAccumulator: adev() before all samples were added");
  const auto rows = static_cast<Eigen::Index>(m_.size());
  Eigen::MatrixXd out(rows, c_);
  const std::int64_t n_stored = n_ / d_ + 1;
  std::vector<double> column(static_cast<std::size_t>(n_stored));
  for (int c = 0; c < c_; ++c) {
    bool have_column = false;
    for (std::size_t i = 0; i < m_.size(); ++i) {
      const double tau = static_cast<double>(m_[i]) * dt;
      if (streamed_[i]) {
        const double s = sum_sq_[i * static_cast<std::size_t>(c_) + static_cast<std::size_t>(c)];
        out(static_cast<Eigen::Index>(i), c) =
            count_[i] > 0 ? std::sqrt(s / (2.0 * tau * tau * static_cast<double>(count_[i])))
                          : std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (!have_column) {
        for (std::int64_t j = 0; j < n_stored; ++j)
          column[static_cast<std::size_t>(j)] = stored_[static_cast<std::size_t>(j * c_ + c)];
        have_column = true;
      }
      out(static_cast<Eigen::Index>(i), c) = overlapping_adev(column.data(), n_, dt, m_[i], d_);
    }
  }
  return out;
}

// ---------------------------------------------------------------- theory

double avar_white(double N, double tau) { return N * N / tau; }

double avar_random_walk(double K, double tau) { return K * K * tau / 3.0; }

double avar_gauss_markov(double sigma, double T, double tau) {
  if (sigma == 0.0) return 0.0;
  const double x = tau / T;
  if (x < 1e-2) {
    // series of the exact form: 2x/3 - x^2/2 + 7x^3/30 - x^4/12 + O(x^5)
    return sigma * sigma * x * (2.0 / 3.0 + x * (-0.5 + x * (7.0 / 30.0 - x / 12.0)));
  }
  // docs/CHECK_VALUES.md: (2 sigma^2 / x) [1 - (3 - 4 e^-x + e^-2x) / (2x)]
  const double e1 = std::exp(-x), e2 = std::exp(-2.0 * x);
  return (2.0 * sigma * sigma / x) * (1.0 - (3.0 - 4.0 * e1 + e2) / (2.0 * x));
}

double avar_quantization(double q, double tau) { return q * q / (4.0 * tau * tau); }

double theoretical_adev(const AllanTerms& t, double tau) {
  double v = avar_white(t.white, tau) + avar_random_walk(t.random_walk, tau) + avar_quantization(t.quantization, tau);
  if (t.gm_sigma > 0.0) v += avar_gauss_markov(t.gm_sigma, t.gm_correlation_time, tau);
  return std::sqrt(v);
}

}  // namespace navmc::analysis
