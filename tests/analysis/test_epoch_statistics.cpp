// Statistics over epochs (analysis/metrics/epoch_statistics.hpp) and the number
// formats of the reports (format.hpp), against independent computations: the
// binomial tail as a direct sum, the effective number of epochs of AR(1) series
// with known correlation, the interval tally against anees_interval itself.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "analysis/metrics/chi_square.hpp"
#include "analysis/metrics/epoch_statistics.hpp"
#include "analysis/metrics/format.hpp"

namespace {

using namespace navmc::analysis;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

// P(X > x_max), X ~ binomial(n, p), as the sum of the terms above x_max, each
// C(n, j) p^j q^(n - j) from lgamma (an independent route: the implementation
// sums the lower terms by a recurrence and takes the complement).
double binomial_tail_by_terms(int n, double p, int x_max) {
  long double sum = 0.0L;
  for (int j = x_max + 1; j <= n; ++j)
    sum += std::exp(static_cast<long double>(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0)) +
                    j * std::log(static_cast<long double>(p)) + (n - j) * std::log1p(static_cast<long double>(-p)));
  return static_cast<double>(sum);
}

TEST(BinomialUpperTail, KnownValueAndEdges) {
  // binomial(10, 0.05): P(X > 1) = 1 - q^10 - 10 p q^9.
  const double q = 0.95;
  EXPECT_NEAR(binomial_upper_tail(10, 0.05, 1), 1.0 - std::pow(q, 10) - 10 * 0.05 * std::pow(q, 9), 1e-15);
  // P(X > 0) = 1 - q^n; P(X > n - 1) = p^n.
  EXPECT_NEAR(binomial_upper_tail(10, 0.05, 0), 1.0 - std::pow(q, 10), 1e-15);
  EXPECT_NEAR(binomial_upper_tail(10, 0.5, 9), std::pow(0.5, 10), 1e-15);
  EXPECT_EQ(binomial_upper_tail(10, 0.05, -1), 1.0);  // X > -1 always
  EXPECT_EQ(binomial_upper_tail(10, 0.05, 10), 0.0);  // X > n never
  EXPECT_EQ(binomial_upper_tail(10, 0.05, 11), 0.0);
}

TEST(BinomialUpperTail, MatchesTheDirectSumOfTheUpperTerms) {
  struct Case {
    int n;
    double p;
  };
  for (const Case c : {Case{1, 0.05}, Case{7, 0.3}, Case{20, 0.05}, Case{30, 0.5}, Case{400, 0.05}})
    for (int x = 0; x < c.n; x += (c.n > 50 ? 7 : 1)) {
      const double direct = binomial_tail_by_terms(c.n, c.p, x);
      if (direct < 1e-9) continue;  // the complement of a CDF near 1 keeps absolute accuracy only
      EXPECT_NEAR(binomial_upper_tail(c.n, c.p, x), direct, 1e-12 * std::max(1.0, 1.0 / direct) * direct)
          << "n " << c.n << ", p " << c.p << ", x_max " << x;
    }
}

// Unit-variance AR(1) series z_k = rho z_(k-1) + sqrt(1 - rho^2) n_k, normals by
// Box-Muller from mt19937_64 (specified exactly by the standard).
std::vector<double> ar1(double rho, int K, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto normal = [&engine]() {
    const double u1 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  };
  std::vector<double> z(static_cast<std::size_t>(K));
  z[0] = normal();
  for (std::size_t k = 1; k < z.size(); ++k) z[k] = rho * z[k - 1] + std::sqrt(1.0 - rho * rho) * normal();
  return z;
}

TEST(EffectiveEpochs, Ar1SeriesGiveKTimesOneMinusRhoOverOnePlusRho) {
  // The sample lag-1 correlation of K values has sd about sqrt((1 - rho^2) / K);
  // K_eff = K (1 - r) / (1 + r) moves by 2 K / (1 + rho)^2 per unit of r. Bounds: 4 sd.
  struct Case {
    double rho;
    int K;
  };
  for (const Case c : {Case{0.5, 20000}, Case{0.9, 20000}, Case{0.95, 4000}}) {
    const double expected = c.K * (1.0 - c.rho) / (1.0 + c.rho);
    const double sd = 2.0 * c.K / std::pow(1.0 + c.rho, 2) * std::sqrt((1.0 - c.rho * c.rho) / c.K);
    EXPECT_NEAR(effective_epochs(ar1(c.rho, c.K, 11)), expected, 4.0 * sd) << "rho " << c.rho << ", K " << c.K;
  }
  // White noise: about K (the sample rho, sd 1/sqrt(K), is clamped at 0 from below).
  const int K = 2000;
  const double white = effective_epochs(ar1(0.0, K, 12));
  const double r4 = 4.0 / std::sqrt(K);
  EXPECT_GE(white, K * (1.0 - r4) / (1.0 + r4));
  EXPECT_LE(white, K);
}

TEST(EffectiveEpochs, DegenerateSeries) {
  EXPECT_EQ(effective_epochs(std::vector<double>{}), 0.0);
  EXPECT_EQ(effective_epochs(std::vector<double>{1.0, 5.0}), 2.0);           // too short to estimate rho
  EXPECT_EQ(effective_epochs(std::vector<double>(50, 3.0)), 50.0);           // no variance
  EXPECT_EQ(effective_epochs(std::vector<double>{1, -1, 1, -1, 1, -1}), 6.0);  // rho < 0 counts as 0
  EXPECT_EQ(effective_epochs(std::vector<double>{1.0, inf, 2.0, 3.0}), 4.0);  // no finite variance
  // A step from 0 to 1 halfway: deviations +-1/2, c0 = K / 4, c1 = (K - 2) / 4 - 1 / 4,
  // so rho = 1 - 3 / K: K = 1000 gives 1000 (0.003 / 1.997); K = 10000 gives
  // rho = 0.9997, clamped to 0.999: 10000 (0.001 / 1.999).
  auto step = [](std::size_t K) {
    std::vector<double> z(K, 0.0);
    for (std::size_t k = K / 2; k < K; ++k) z[k] = 1.0;
    return z;
  };
  EXPECT_NEAR(effective_epochs(step(1000)), 1000 * 0.003 / 1.997, 1e-9);
  EXPECT_NEAR(effective_epochs(step(10000)), 10000 * 0.001 / 1.999, 1e-9);
}

TEST(TallyInside, ClassifiesEachEpochAgainstTheIntervalForItsCount) {
  const int dof = 3;
  const double c = 0.95;
  const Interval b5 = anees_interval(5, dof, c), b20 = anees_interval(20, dof, c);
  // epochs: no data, inside (5), above (5), below (20), inside (20), NaN (20), +inf (5)
  const std::vector<int> count{0, 5, 5, 20, 20, 20, 5};
  const std::vector<double> mean{7.0, 3.0, b5.upper * 1.01, b20.lower * 0.99, 3.0, nan, inf};
  std::vector<std::size_t> visited, outside;
  const InsideTally t = tally_inside(count, mean, dof, c, [&](const EpochOutcome& o) {
    visited.push_back(o.epoch);
    if (!o.inside) outside.push_back(o.epoch);
    const Interval b = o.count == 5 ? b5 : b20;
    EXPECT_EQ(o.bounds.lower, b.lower);
    EXPECT_EQ(o.bounds.upper, b.upper);
    if (!std::isnan(mean[o.epoch])) {
      EXPECT_EQ(o.mean, mean[o.epoch]) << o.epoch;
    }
  });
  EXPECT_EQ(t.checked, 6);
  EXPECT_EQ(t.inside, 2);
  EXPECT_EQ(t.above, 2);  // the infinite one too
  EXPECT_EQ(t.below, 2);  // NaN is not above
  EXPECT_EQ(t.count_min, 5);
  EXPECT_EQ(t.count_max, 20);
  EXPECT_EQ(t.share(), 2.0 / 6.0);
  EXPECT_EQ(visited, (std::vector<std::size_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(outside, (std::vector<std::size_t>{2, 3, 5, 6}));
  EXPECT_EQ(inside_share(count, mean, dof, c), 2.0 / 6.0);

  // A selection (a window): epochs 3 and 4 only.
  const InsideTally w = tally_inside(
      count, mean, dof, c, [](std::size_t k) { return k == 3 || k == 4; }, [](const EpochOutcome&) {});
  EXPECT_EQ(w.checked, 2);
  EXPECT_EQ(w.share(), 0.5);
  EXPECT_EQ(w.count_min, 20);

  // No epoch with data: share NaN, counts 0.
  const InsideTally none = tally_inside(std::vector<int>{0, 0}, std::vector<double>{1.0, 2.0}, dof, c,
                                        [](const EpochOutcome&) { ADD_FAILURE() << "visited"; });
  EXPECT_EQ(none.checked, 0);
  EXPECT_EQ(none.count_max, 0);
  EXPECT_TRUE(std::isnan(none.share()));
  EXPECT_TRUE(std::isnan(inside_share({}, {}, dof, c)));
}

TEST(CountIntervals, EqualsAneesIntervalForEachCount) {
  CountIntervals intervals(6, 0.99);
  for (int n : {1, 7, 100, 7, 1}) {
    const Interval want = anees_interval(n, 6, 0.99);
    EXPECT_EQ(intervals(n).lower, want.lower) << n;
    EXPECT_EQ(intervals(n).upper, want.upper) << n;
  }
  EXPECT_THROW((void)intervals(0), std::domain_error);
}

TEST(Format, NumbersPercentagesAndSeconds) {
  EXPECT_EQ(format_number(2.54321), "2.543");
  EXPECT_EQ(format_number(1.0 / 3.0, 2), "0.33");
  EXPECT_EQ(format_number(123456.0), "1.235e+05");
  EXPECT_EQ(format_number(nan), "nan");
  EXPECT_EQ(format_percent(0.85), "85.0%");
  EXPECT_EQ(format_percent(1.0 / 3.0), "33.3%");
  EXPECT_EQ(format_seconds(300.0), "300 s");
  EXPECT_EQ(format_seconds(0.25), "0.25 s");
  EXPECT_EQ(format_seconds(1234567.0), "1.23457e+06 s");
}

}  // namespace
