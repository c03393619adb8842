// Allan-variance fit of the IEEE Std 952 terms; see allan_fit.hpp for the
// model, the weights and the references [1]-[3].
#include "analysis/allan/allan_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace navmc::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The linear coefficients c = (q^2, N^2, sigma^2, K^2, R^2), in this order.
namespace ix {
constexpr int q = 0, white = 1, gm = 2, rw = 3, ramp = 4, count = 5;
}
using Mask = std::array<bool, ix::count>;
using Coeffs = std::array<double, ix::count>;

// Allan variance of term j with unit coefficient (header: the model).
double basis(int j, double tau, double T) {
  switch (j) {
    case ix::q: return avar_quantization(1.0, tau);  // 1 / (4 tau^2)
    case ix::white: return avar_white(1.0, tau);     // 1 / tau
    case ix::gm: return avar_gauss_markov(1.0, T, tau);
    case ix::rw: return avar_random_walk(1.0, tau);  // tau / 3
    default: return avar_ramp(1.0, tau);             // tau^2 / 2
  }
}

double avar_of(const Coeffs& c, double T, double tau) {
  double v = 0.0;
  for (int j = 0; j < ix::count; ++j)
    if (c[static_cast<std::size_t>(j)] > 0.0) v += c[static_cast<std::size_t>(j)] * basis(j, tau, T);
  return v;
}

// Wilson & Hilferty (1931): chi2_p(nu) ~ nu (1 - 2/(9 nu) + z sqrt(2/(9 nu)))^3.
double chi2_quantile_any(double p, double nu) {
  if (nu <= 1e6) return chi2_quantile(p, nu);
  const double h = 2.0 / (9.0 * nu);
  const double s = 1.0 - h + normal_quantile(p) * std::sqrt(h);
  return nu * s * s * s;
}

// One axis's weighted problem: rows of valid taus, scaled by sqrt(w_i).
struct AxisProblem {
  std::vector<double> tau;  // valid taus [s]
  Eigen::VectorXd sqrt_w;   // sqrt(edf / 2) / AVAR_ref
  Eigen::VectorXd y;        // data AVAR
};

struct AxisSolution {
  Coeffs c{};
  double chi2 = 0.0;
  Eigen::MatrixXd design;   // weighted design of the enabled terms (for the standard errors)
  std::vector<int> columns; // term index of each design column
};

AxisSolution solve_axis(const AxisProblem& p, const Mask& mask, double T) {
  AxisSolution s;
  for (int j = 0; j < ix::count; ++j)
    if (mask[static_cast<std::size_t>(j)] && (j != ix::gm || T > 0.0)) s.columns.push_back(j);
  const auto rows = static_cast<Eigen::Index>(p.tau.size());
  s.design.resize(rows, static_cast<Eigen::Index>(s.columns.size()));
  for (Eigen::Index i = 0; i < rows; ++i)
    for (std::size_t k = 0; k < s.columns.size(); ++k)
      s.design(i, static_cast<Eigen::Index>(k)) = p.sqrt_w(i) * basis(s.columns[k], p.tau[static_cast<std::size_t>(i)], T);
  const Eigen::VectorXd b = p.sqrt_w.cwiseProduct(p.y);
  const Eigen::VectorXd x = s.columns.empty() ? Eigen::VectorXd() : nnls(s.design, b);
  for (std::size_t k = 0; k < s.columns.size(); ++k)
    s.c[static_cast<std::size_t>(s.columns[k])] = x(static_cast<Eigen::Index>(k));
  s.chi2 = s.columns.empty() ? b.squaredNorm() : (s.design * x - b).squaredNorm();
  return s;
}

// Sum over the axes of the minimal chi2 at correlation time T.
double profile(const std::vector<AxisProblem>& p, const std::vector<Mask>& masks, double T) {
  double sum = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) sum += solve_axis(p[a], masks[a], T).chi2;
  return sum;
}

// Golden-section search for the minimum of f on [a, b].
template <class F>
double golden_min(F f, double a, double b, int iterations) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < iterations; ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

// The common T minimizing the profile chi2: a grid in ln T (10 per decade)
// refined by golden-section search between the grid neighbours of the best point.
double search_correlation_time(const std::vector<AxisProblem>& p, const std::vector<Mask>& masks, double T_lo,
                               double T_hi) {
  const double l0 = std::log(T_lo), l1 = std::log(T_hi);
  const int steps = std::max(2, static_cast<int>(std::ceil((l1 - l0) / (std::numbers::ln10 / 10.0))));
  std::vector<double> grid(static_cast<std::size_t>(steps) + 1), chi(grid.size());
  std::size_t best = 0;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    grid[k] = l0 + (l1 - l0) * static_cast<double>(k) / steps;
    chi[k] = profile(p, masks, std::exp(grid[k]));
    if (chi[k] < chi[best]) best = k;
  }
  const double a = grid[best == 0 ? 0 : best - 1];
  const double b = grid[std::min(best + 1, grid.size() - 1)];
  const double l = golden_min([&](double x) { return profile(p, masks, std::exp(x)); }, a, b, 40);
  return profile(p, masks, std::exp(l)) <= chi[best] ? std::exp(l) : std::exp(grid[best]);
}

// Local slope d ln AVAR / d ln tau of the model by a central difference.
double local_slope(const Coeffs& c, double T, double tau) {
  const double h = 0.01;
  const double up = avar_of(c, T, tau * std::exp(h)), dn = avar_of(c, T, tau * std::exp(-h));
  return (up > 0.0 && dn > 0.0) ? (std::log(up) - std::log(dn)) / (2.0 * h) : -1.0;
}

// The taus where each term is the largest, on a grid of 20 per decade.
std::array<TauRange, ix::count> dominance(const Coeffs& c, double T, double tau_first, double tau_last) {
  std::array<TauRange, ix::count> r;
  const double l0 = std::log10(tau_first), l1 = std::log10(tau_last);
  const int steps = std::max(1, static_cast<int>(std::ceil((l1 - l0) * 20.0)));
  for (int k = 0; k <= steps; ++k) {
    const double tau = std::pow(10.0, l0 + (l1 - l0) * k / steps);
    int best = -1;
    double best_v = 0.0;
    for (int j = 0; j < ix::count; ++j) {
      if (!(c[static_cast<std::size_t>(j)] > 0.0)) continue;
      const double v = c[static_cast<std::size_t>(j)] * basis(j, tau, T);
      if (v > best_v) {
        best = j;
        best_v = v;
      }
    }
    if (best < 0) continue;
    TauRange& t = r[static_cast<std::size_t>(best)];
    if (t.empty()) t.lo = tau;
    t.hi = tau;
  }
  return r;
}


// Standard errors of the non-zero coefficients: (A^T A)^-1 of their weighted
// design columns (the weights are inverse variances), then
// se(sqrt c) = se(c) / (2 sqrt c).
void standard_errors(const AxisSolution& s, const Coeffs& c, AxisFit& f) {
  std::vector<Eigen::Index> active;
  for (std::size_t k = 0; k < s.columns.size(); ++k)
    if (c[static_cast<std::size_t>(s.columns[k])] > 0.0) active.push_back(static_cast<Eigen::Index>(k));
  if (active.empty()) return;
  const auto na = static_cast<Eigen::Index>(active.size());
  Eigen::MatrixXd Aa(s.design.rows(), na);
  for (Eigen::Index k = 0; k < na; ++k) Aa.col(k) = s.design.col(active[static_cast<std::size_t>(k)]);
  const Eigen::MatrixXd cov = (Aa.transpose() * Aa).ldlt().solve(Eigen::MatrixXd::Identity(na, na));
  for (Eigen::Index k = 0; k < na; ++k) {
    const int j = s.columns[static_cast<std::size_t>(active[static_cast<std::size_t>(k)])];
    const double se = std::sqrt(std::max(0.0, cov(k, k))) / (2.0 * std::sqrt(c[static_cast<std::size_t>(j)]));
    switch (j) {
      case ix::q: f.quantization_se = se; break;
      case ix::white: f.white_se = se; break;
      case ix::gm: f.gm_sigma_se = se; break;
      case ix::rw: f.random_walk_se = se; break;
      default: f.ramp_se = se; break;
    }
  }
}

// Minimum of the fitted ADEV over [tau_first, tau_last] (grid of 20 per decade).
void minimum_of_fit(AxisFit& f, double tau_first, double tau_last) {
  f.min_adev = std::numeric_limits<double>::infinity();
  const double l0 = std::log10(tau_first), l1 = std::log10(tau_last);
  const int steps = std::max(1, static_cast<int>(std::ceil((l1 - l0) * 20.0)));
  for (int k = 0; k <= steps; ++k) {
    const double tau = std::pow(10.0, l0 + (l1 - l0) * k / steps);
    const double v = model_adev(f, tau);
    if (v < f.min_adev) {
      f.min_adev = v;
      f.tau_at_min_adev = tau;
    }
  }
}

}  // namespace

// ---------------------------------------------------------------- edf, intervals

double oadev_edf(std::int64_t n, std::int64_t m, NoiseType type) {
  if (m < 1 || 2 * m > n) throw std::invalid_argument("oadev_edf: need 1 <= m <= n / 2");
  const double N = static_cast<double>(n) + 1.0;  // phase points [2]
  const double M = static_cast<double>(m);
  double edf = 1.0;
  switch (type) {
    case NoiseType::white_phase:  // [2] Table 5, alpha = 2
      edf = (N + 1.0) * (N - 2.0 * M) / (2.0 * (N - M));
      break;
    case NoiseType::flicker_phase: {  // alpha = 1
      const double a = (N - 1.0) / (2.0 * M), b = (2.0 * M + 1.0) * (N - 1.0) / 4.0;
      if (a > 1.0 && b > 1.0) edf = std::exp(std::sqrt(std::log(a) * std::log(b)));
      break;
    }
    case NoiseType::white_rate:  // alpha = 0
      edf = (3.0 * (N - 1.0) / (2.0 * M) - 2.0 * (N - 2.0) / N) * 4.0 * M * M / (4.0 * M * M + 5.0);
      break;
    case NoiseType::flicker_rate:  // alpha = -1 (the m = 1 form has (N - 2)^2: an edf of order N)
      edf = m == 1 ? 2.0 * (N - 2.0) * (N - 2.0) / (2.3 * N - 4.9) : 5.0 * N * N / (4.0 * M * (N + 3.0 * M));
      break;
    case NoiseType::random_walk_rate:  // alpha = -2
      if (N > 3.0)
        edf = (N - 2.0) / (M * (N - 3.0) * (N - 3.0)) * ((N - 1.0) * (N - 1.0) - 3.0 * M * (N - 1.0) + 4.0 * M * M);
      break;
  }
  return std::max(1.0, edf);
}

double oadev_edf_for_slope(std::int64_t n, std::int64_t m, double mu) {
  static constexpr NoiseType nodes[] = {NoiseType::white_phase, NoiseType::white_rate, NoiseType::flicker_rate,
                                        NoiseType::random_walk_rate};  // mu = -2, -1, 0, +1
  const double x = std::clamp(mu, -2.0, 1.0) + 2.0;                   // 0 .. 3
  const int k = std::min(2, static_cast<int>(std::floor(x)));
  const double f = x - k;
  if (f == 0.0) return oadev_edf(n, m, nodes[k]);
  if (f == 1.0) return oadev_edf(n, m, nodes[k + 1]);
  const double e0 = std::log(oadev_edf(n, m, nodes[k])), e1 = std::log(oadev_edf(n, m, nodes[k + 1]));
  return std::exp(e0 + f * (e1 - e0));
}

Interval adev_interval(double adev, double edf, double confidence) {
  if (!(edf > 0.0) || !(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("adev_interval: need edf > 0 and 0 < confidence < 1");
  const double hi_q = chi2_quantile_any(0.5 * (1.0 + confidence), edf);
  const double lo_q = chi2_quantile_any(0.5 * (1.0 - confidence), edf);
  // edf * AVAR_est / AVAR ~ chi2(edf)  (NIST SP 1065 sec. 5.2.2)
  return {adev * std::sqrt(edf / hi_q), adev * std::sqrt(edf / lo_q)};
}

// ---------------------------------------------------------------- building blocks

double avar_ramp(double R, double tau) { return R * R * tau * tau / 2.0; }

double flicker_floor_factor() { return std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi); }

GaussMarkovPeak gauss_markov_peak(double sigma, double T) {
  if (!(T > 0.0)) return {};
  // The peak lies near x = tau / T = 1.89 (tests/sim/test_allan.cpp); search x in [0.5, 8].
  const double x = golden_min([](double v) { return -avar_gauss_markov(1.0, 1.0, v); }, 0.5, 8.0, 80);
  return {x * T, std::abs(sigma) * std::sqrt(avar_gauss_markov(1.0, 1.0, x))};
}

Eigen::VectorXd nnls(const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b) {
  const Eigen::Index n = A_in.cols();
  if (A_in.rows() != b.size()) throw std::invalid_argument("nnls: A and b disagree in rows");
  Eigen::VectorXd scale(n);
  Eigen::MatrixXd A = A_in;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double s = A.col(j).norm();
    scale(j) = s > 0.0 ? s : 0.0;
    if (s > 0.0) A.col(j) /= s;
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  // dual-vector tolerance, relative to |b| (the columns have unit norm)
  const double tol = 1e-12 * b.norm() * static_cast<double>(std::max<Eigen::Index>(n, 1));
  // Least squares on the passive set, zero elsewhere.
  auto solve_passive = [&]() {
    std::vector<Eigen::Index> P;
    for (Eigen::Index j = 0; j < n; ++j)
      if (passive[static_cast<std::size_t>(j)]) P.push_back(j);
    Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(P.size()));
    for (std::size_t k = 0; k < P.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(P[k]);
    const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    for (std::size_t k = 0; k < P.size(); ++k) z(P[k]) = zp(static_cast<Eigen::Index>(k));
    return z;
  };
  for (int outer = 0; outer < 3 * static_cast<int>(n) + 3; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);  // [3] step 2: the dual vector
    Eigen::Index t = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[static_cast<std::size_t>(j)] && scale(j) > 0.0 && w(j) > tol && (t < 0 || w(j) > w(t))) t = j;
    if (t < 0) break;  // Kuhn-Tucker conditions hold
    passive[static_cast<std::size_t>(t)] = true;
    for (int inner = 0; inner < 3 * static_cast<int>(n) + 3; ++inner) {
      const Eigen::VectorXd z = solve_passive();
      bool feasible = true;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && z(j) <= 0.0) feasible = false;
      if (feasible) {
        x = z;
        break;
      }
      // [3] steps 8-11: move toward z until a passive coefficient reaches zero;
      // that one (exactly zero now) and any other non-positive one leave the passive set
      double alpha = 1.0;
      Eigen::Index limit = -1;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!passive[static_cast<std::size_t>(j)] || z(j) > 0.0) continue;
        const double a = x(j) / (x(j) - z(j));
        if (limit < 0 || a < alpha) {
          alpha = a;
          limit = j;
        }
      }
      x += alpha * (z - x);
      if (limit >= 0) x(limit) = 0.0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && x(j) <= 0.0) {
          passive[static_cast<std::size_t>(j)] = false;
          x(j) = 0.0;
        }
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) x(j) = scale(j) > 0.0 ? std::max(0.0, x(j)) / scale(j) : 0.0;
  return x;
}

// ---------------------------------------------------------------- the fit

double model_avar(const AxisFit& a, double tau) {
  double v = avar_quantization(a.terms.quantization, tau) + avar_white(a.terms.white, tau) +
             avar_random_walk(a.terms.random_walk, tau) + avar_ramp(a.ramp, tau);
  if (a.terms.gm_sigma > 0.0) v += avar_gauss_markov(a.terms.gm_sigma, a.terms.gm_correlation_time, tau);
  return v;
}

double model_adev(const AxisFit& a, double tau) { return std::sqrt(model_avar(a, tau)); }

namespace {

// The taus of each axis with a positive, finite ADEV and at least 2 clusters,
// and the span of taus over all axes.
struct ValidRows {
  std::vector<std::vector<Eigen::Index>> rows;  // per axis
  double tau_first = 0.0, tau_last = 0.0;
};

ValidRows valid_rows(const AllanCurve& d) {
  const auto K = static_cast<Eigen::Index>(d.tau.size());
  const auto axes = static_cast<std::size_t>(d.adev.cols());
  ValidRows v;
  v.rows.resize(axes);
  for (std::size_t a = 0; a < axes; ++a) {
    std::vector<Eigen::Index>& rows = v.rows[a];
    for (Eigen::Index i = 0; i < K; ++i) {
      const double x = d.adev(i, static_cast<Eigen::Index>(a));
      const std::int64_t m = d.cluster_size[static_cast<std::size_t>(i)];
      if (std::isfinite(x) && x > 0.0 && d.tau[static_cast<std::size_t>(i)] > 0.0 && m >= 1 && 2 * m <= d.samples)
        rows.push_back(i);
    }
    if (rows.size() < 2)
      throw std::invalid_argument("axis " + std::to_string(a) +
                                  " (0-based) has fewer than 2 taus with a positive, finite ADEV (a constant signal?)");
    const double t0 = d.tau[static_cast<std::size_t>(rows.front())], t1 = d.tau[static_cast<std::size_t>(rows.back())];
    v.tau_first = a == 0 ? t0 : std::min(v.tau_first, t0);
    v.tau_last = a == 0 ? t1 : std::max(v.tau_last, t1);
  }
  return v;
}

// The weighted problems and their solution, pass by pass (allan_fit.hpp "The fit").
class TriadFit {
 public:
  TriadFit(const AllanCurve& d, const AllanFitOptions& opt, const ValidRows& v)
      : d_(d), opt_(opt), rows_(v.rows), axes_(v.rows.size()), prob_(axes_), coeffs_(axes_) {
    T_lo_ = opt.min_correlation_time > 0.0 ? opt.min_correlation_time : v.tau_first;
    T_hi_ = opt.max_correlation_time > 0.0 ? opt.max_correlation_time : v.tau_last;
    gm_on_ = opt.gauss_markov && T_lo_ > 0.0 && T_hi_ >= T_lo_;
    Mask base{};
    base[ix::q] = opt.quantization;
    base[ix::white] = opt.white;
    base[ix::gm] = gm_on_;
    base[ix::rw] = opt.random_walk;
    base[ix::ramp] = opt.ramp;
    masks_.assign(axes_, base);
    T_ = gm_on_ ? std::sqrt(T_lo_ * T_hi_) : 0.0;
  }

  void run() {
    for (int pass = 0; pass < opt_.passes; ++pass) {
      set_weights(pass > 0);
      solve_all();
      if (pass > 0 && drop_optional_terms()) solve_all();
    }
  }

  /// 1-sigma of ln T from the curvature of the profile chi2 (Delta chi2 = 1); NaN when not defined.
  double correlation_time_log_se() const {
    const double h = 0.05, l = std::log(T_);
    if (!(l - h > std::log(T_lo_) && l + h < std::log(T_hi_))) return kNaN;
    const double c0 = profile(prob_, masks_, T_), cp = profile(prob_, masks_, std::exp(l + h)),
                 cm = profile(prob_, masks_, std::exp(l - h));
    const double curv = (cp - 2.0 * c0 + cm) / (h * h);
    return curv > 0.0 ? std::sqrt(2.0 / curv) : kNaN;
  }

  double T() const { return T_; }
  const Coeffs& coeffs(std::size_t a) const { return coeffs_[a]; }
  AxisSolution solution(std::size_t a) const { return solve_axis(prob_[a], masks_[a], T_); }

 private:
  void set_weights(bool from_fit) {
    for (std::size_t a = 0; a < axes_; ++a) {
      AxisProblem& p = prob_[a];
      const std::size_t R = rows_[a].size();
      p.tau.resize(R);
      p.sqrt_w.resize(static_cast<Eigen::Index>(R));
      p.y.resize(static_cast<Eigen::Index>(R));
      for (std::size_t r = 0; r < R; ++r) {
        const Eigen::Index i = rows_[a][r];
        const double tau = d_.tau[static_cast<std::size_t>(i)];
        const std::int64_t m = d_.cluster_size[static_cast<std::size_t>(i)];
        const double y = d_.adev(i, static_cast<Eigen::Index>(a)) * d_.adev(i, static_cast<Eigen::Index>(a));
        double ref = y, edf = oadev_edf(d_.samples, m, NoiseType::white_rate);
        if (from_fit) {
          const double v = avar_of(coeffs_[a], T_, tau);
          if (v > 0.0) {
            ref = v;
            edf = oadev_edf_for_slope(d_.samples, m, local_slope(coeffs_[a], T_, tau));
          }
        }
        p.tau[r] = tau;
        p.y(static_cast<Eigen::Index>(r)) = y;
        p.sqrt_w(static_cast<Eigen::Index>(r)) = std::sqrt(edf / 2.0) / ref;  // w = edf / (2 AVAR_ref^2)
      }
    }
  }

  void solve_all() {
    if (gm_on_ && T_hi_ > T_lo_) T_ = search_correlation_time(prob_, masks_, T_lo_, T_hi_);
    for (std::size_t a = 0; a < axes_; ++a) coeffs_[a] = solve_axis(prob_[a], masks_[a], T_).c;
  }

  // Optional terms stay only when they lower chi2 by more than the threshold; true when one was dropped.
  bool drop_optional_terms() {
    bool dropped = false;
    for (std::size_t a = 0; a < axes_; ++a) {
      const double with = solve_axis(prob_[a], masks_[a], T_).chi2;
      for (const int j : {ix::q, ix::ramp}) {
        if (!masks_[a][static_cast<std::size_t>(j)] || !(coeffs_[a][static_cast<std::size_t>(j)] > 0.0)) continue;
        Mask without = masks_[a];
        without[static_cast<std::size_t>(j)] = false;
        if (solve_axis(prob_[a], without, T_).chi2 - with < opt_.keep_threshold) {
          masks_[a] = without;
          dropped = true;
        }
      }
    }
    return dropped;
  }

  const AllanCurve& d_;
  const AllanFitOptions& opt_;
  const std::vector<std::vector<Eigen::Index>>& rows_;
  std::size_t axes_;
  std::vector<AxisProblem> prob_;
  std::vector<Coeffs> coeffs_;
  std::vector<Mask> masks_;
  double T_lo_ = 0.0, T_hi_ = 0.0, T_ = 0.0;
  bool gm_on_ = false;
};

// The terms of axis a from its coefficients: values, standard errors, the taus each dominates,
// the fitted ADEV's minimum.
AxisFit axis_terms(const TriadFit& fit, std::size_t a, const ValidRows& v) {
  const Coeffs& c = fit.coeffs(a);
  const double T = fit.T();
  AxisFit f;
  f.terms.quantization = std::sqrt(c[ix::q]);
  f.terms.white = std::sqrt(c[ix::white]);
  f.terms.gm_sigma = std::sqrt(c[ix::gm]);
  f.terms.gm_correlation_time = f.terms.gm_sigma > 0.0 ? T : 0.0;
  f.terms.random_walk = std::sqrt(c[ix::rw]);
  f.ramp = std::sqrt(c[ix::ramp]);
  f.bias_instability = gauss_markov_peak(f.terms.gm_sigma, f.terms.gm_correlation_time).adev / flicker_floor_factor();

  const AxisSolution s = fit.solution(a);
  f.chi2 = s.chi2;
  standard_errors(s, c, f);
  const auto dom = dominance(c, T, v.tau_first, v.tau_last);
  f.quantization_range = dom[ix::q];
  f.white_range = dom[ix::white];
  f.gauss_markov_range = dom[ix::gm];
  f.random_walk_range = dom[ix::rw];
  f.ramp_range = dom[ix::ramp];

  minimum_of_fit(f, v.tau_first, v.tau_last);
  return f;
}

// The fitted curve of axis a and the intervals of the data, edf from the fitted model's local slope.
void axis_curves(const AllanCurve& d, const AllanFitOptions& opt, const std::vector<Eigen::Index>& rows,
                 const Coeffs& c, double T, std::size_t a, AxisFit& f, AllanFit& out) {
  const auto K = static_cast<Eigen::Index>(d.tau.size());
  for (Eigen::Index i = 0; i < K; ++i) {
    const double tau = d.tau[static_cast<std::size_t>(i)];
    const std::int64_t m = d.cluster_size[static_cast<std::size_t>(i)];
    const double v = d.adev(i, static_cast<Eigen::Index>(a));
    const auto ai = static_cast<Eigen::Index>(a);
    out.fit(i, ai) = model_adev(f, tau);
    const bool valid = std::find(rows.begin(), rows.end(), i) != rows.end();
    if (!valid) {
      out.edf(i, ai) = out.lower(i, ai) = out.upper(i, ai) = kNaN;
      continue;
    }
    out.edf(i, ai) = oadev_edf_for_slope(d.samples, m, local_slope(c, T, tau));
    const Interval ci = adev_interval(v, out.edf(i, ai), opt.confidence);
    out.lower(i, ai) = ci.lower;
    out.upper(i, ai) = ci.upper;
    ++f.taus_used;
    if (ci.contains(out.fit(i, ai))) ++f.taus_inside;
  }
}

}  // namespace

AllanFit fit_allan(const AllanCurve& d, const AllanFitOptions& opt) {
  const auto K = static_cast<Eigen::Index>(d.tau.size());
  if (d.cluster_size.size() != d.tau.size() || d.adev.rows() != K || d.adev.cols() < 1)
    throw std::invalid_argument("fit_allan: tau, cluster_size and adev rows disagree");
  if (opt.passes < 1) throw std::invalid_argument("fit_allan: passes must be >= 1");
  const auto axes = static_cast<std::size_t>(d.adev.cols());
  const ValidRows v = valid_rows(d);
  TriadFit fit(d, opt, v);
  fit.run();

  AllanFit out;
  bool any_gm = false;
  for (std::size_t a = 0; a < axes; ++a) any_gm = any_gm || fit.coeffs(a)[ix::gm] > 0.0;
  out.correlation_time = any_gm ? fit.T() : 0.0;
  if (any_gm) {
    const double se = fit.correlation_time_log_se();
    if (!std::isnan(se)) out.correlation_time_log_se = se;
  }
  out.fit.resize(K, static_cast<Eigen::Index>(axes));
  out.edf.resize(K, static_cast<Eigen::Index>(axes));
  out.lower.resize(K, static_cast<Eigen::Index>(axes));
  out.upper.resize(K, static_cast<Eigen::Index>(axes));
  for (std::size_t a = 0; a < axes; ++a) {
    AxisFit f = axis_terms(fit, a, v);
    axis_curves(d, opt, v.rows[a], fit.coeffs(a), fit.T(), a, f, out);
    out.axes.push_back(f);
  }
  return out;
}

}  // namespace navmc::analysis
