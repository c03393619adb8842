// Chi-square distribution against tables and closed forms (never against its own output).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "analysis/metrics/chi_square.hpp"

namespace {

using navmc::analysis::anees_interval;
using navmc::analysis::chi2_cdf;
using navmc::analysis::chi2_interval;
using navmc::analysis::chi2_pdf;
using navmc::analysis::chi2_quantile;
using navmc::analysis::chi2_sf;
using navmc::analysis::gamma_p;
using navmc::analysis::gamma_q;
using navmc::analysis::Interval;
using navmc::analysis::normal_quantile;

// docs/CHECK_VALUES.md "Consistency bounds", tabulated to 4 significant digits. The
// tolerance is one unit of the last tabulated digit: the table's 3.219 (N = 500) is
// 3.21847 rounded twice (3.21847 -> 3.2185 -> 3.219); to 4 digits it is 3.218.
TEST(ChiSquare, AneesIntervalsMatchCheckValues) {
  struct Row {
    int trials, dof;
    double lower, upper;
  };
  const Row rows[] = {{50, 3, 2.360, 3.716},
                      {100, 3, 2.539, 3.499},
                      {500, 3, 2.789, 3.219},
                      {100, 15, 13.946, 16.092},
                      {100, 6, 5.340, 6.698}};
  for (const Row& r : rows) {
    const Interval b = anees_interval(r.trials, r.dof);
    EXPECT_NEAR(b.lower, r.lower, 1e-3) << r.trials << " trials, " << r.dof << " dof";
    EXPECT_NEAR(b.upper, r.upper, 1e-3) << r.trials << " trials, " << r.dof << " dof";
  }
}

// Classic chi-square tables (Abramowitz & Stegun Table 26.8; NIST/SEMATECH e-Handbook
// 1.3.6.7.4), tabulated to 6-7 significant digits.
TEST(ChiSquare, QuantilesMatchClassicTables) {
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841459, 0.5e-6);
  EXPECT_NEAR(chi2_quantile(0.95, 10), 18.307038, 0.5e-6);
  EXPECT_NEAR(chi2_quantile(0.05, 2), 0.102587, 0.5e-6);
  EXPECT_NEAR(chi2_quantile(0.99, 1), 6.634897, 0.5e-6);
  EXPECT_NEAR(chi2_quantile(0.975, 3), 9.348404, 0.5e-6);
  EXPECT_NEAR(chi2_quantile(0.025, 3), 0.215795, 0.5e-6);
  EXPECT_NEAR(chi2_quantile(0.01, 5), 0.554298, 0.5e-6);
  EXPECT_NEAR(chi2_quantile(0.999, 20), 45.3147, 0.5e-4);
  EXPECT_NEAR(chi2_quantile(0.5, 100), 99.334129, 0.5e-6);
}

// 2 dof: CDF = 1 - exp(-x/2), so the quantile is -2 ln(1 - p) exactly.
TEST(ChiSquare, TwoDofClosedFormToMachinePrecision) {
  for (double p : {1e-12, 1e-6, 0.01, 0.025, 0.3, 0.5, 0.9, 0.975, 0.999999}) {
    const double exact = -2.0 * std::log1p(-p);
    EXPECT_NEAR(chi2_quantile(p, 2) / exact, 1.0, 1e-13) << "p = " << p;
  }
  for (double x : {1e-8, 0.1, 1.0, 5.0, 30.0, 200.0}) {
    EXPECT_NEAR(chi2_cdf(x, 2), -std::expm1(-x / 2), 1e-15 * std::max(1.0, 1.0));
    EXPECT_NEAR(chi2_sf(x, 2) / std::exp(-x / 2), 1.0, 1e-13) << "x = " << x;
    EXPECT_NEAR(chi2_pdf(x, 2) / (0.5 * std::exp(-x / 2)), 1.0, 1e-13) << "x = " << x;
  }
}

// 1 dof: CDF = erf(sqrt(x/2)); 4 dof: SF = exp(-x/2) (1 + x/2); a = 1: P = 1 - e^-x.
TEST(ChiSquare, CdfClosedForms) {
  for (double x : {1e-6, 0.01, 0.5, 1.0, 3.84, 10.0, 40.0}) {
    EXPECT_NEAR(chi2_cdf(x, 1), std::erf(std::sqrt(x / 2)), 2e-15) << "x = " << x;
    EXPECT_NEAR(chi2_sf(x, 1) / std::erfc(std::sqrt(x / 2)), 1.0, 1e-13) << "x = " << x;
    EXPECT_NEAR(chi2_sf(x, 4) / (std::exp(-x / 2) * (1 + x / 2)), 1.0, 1e-13) << "x = " << x;
    EXPECT_NEAR(gamma_p(1.0, x), -std::expm1(-x), 2e-15) << "x = " << x;
    EXPECT_NEAR(gamma_p(0.5 * 7, x) + gamma_q(0.5 * 7, x), 1.0, 1e-15);
  }
}

// Large dof: Cornish-Fisher expansion of the chi-square quantile in powers of
// k^-1/2 (Fisher & Cornish 1960; Johnson, Kotz & Balakrishnan, Continuous Univariate
// Distributions vol. 1, sec. 18.8), independent of the series and continued fraction
// used here:
// x = k + z sqrt(2k) + 2(z^2 - 1)/3 + (z^3 - 7z)/(9 sqrt(2k)) - (6z^4 + 14z^2 - 32)/(405 k)
//     + (9z^5 + 256z^3 - 433z)/(4860 sqrt(2) k^3/2) + O(k^-2).
TEST(ChiSquare, LargeDofMatchesCornishFisher) {
  for (double k : {3300.0, 33000.0, 1e6}) {
    for (double p : {0.001, 0.025, 0.5, 0.975, 0.999}) {
      const double z = normal_quantile(p);
      const double r = std::sqrt(2 * k);
      const double z2 = z * z;
      const double cf = k + z * r + 2 * (z2 - 1) / 3 + (z2 * z - 7 * z) / (9 * r) -
                        (6 * z2 * z2 + 14 * z2 - 32) / (405 * k) +
                        (9 * z2 * z2 * z + 256 * z2 * z - 433 * z) /
                            (4860 * std::numbers::sqrt2 * k * std::sqrt(k));
      // Truncation O(k^-2) with a coefficient of a few for |z| <= 3.1, plus rounding.
      EXPECT_NEAR(chi2_quantile(p, k), cf, 10.0 / (k * k) + 1e-14 * k)
          << "k = " << k << ", p = " << p;
    }
  }
}

// CDF(quantile(p)) == p, in the tail that keeps relative precision.
TEST(ChiSquare, QuantileRoundTrips) {
  for (double dof : {0.5, 1.0, 2.0, 3.0, 7.5, 15.0, 33.0, 100.0, 3300.0, 33000.0, 1e6}) {
    for (double p : {1e-12, 1e-6, 0.001, 0.025, 0.2, 0.5, 0.8, 0.975, 0.999, 1 - 1e-9}) {
      const double x = chi2_quantile(p, dof);
      // The series / continued fraction sum O(sqrt(dof)) terms: the CDF itself carries
      // a relative rounding error growing like sqrt(dof) eps.
      const double tol = 1e-12 + 1e-14 * std::sqrt(dof);
      if (p <= 0.5) {
        EXPECT_NEAR(chi2_cdf(x, dof) / p, 1.0, tol) << "dof = " << dof << ", p = " << p;
      } else {
        EXPECT_NEAR(chi2_sf(x, dof) / (1 - p), 1.0, tol) << "dof = " << dof << ", p = " << p;
      }
    }
  }
}

TEST(ChiSquare, QuantileIsMonotonicAndHasEdges) {
  double last = 0.0;
  for (int i = 1; i < 200; ++i) {
    const double x = chi2_quantile(i / 200.0, 6);
    EXPECT_GT(x, last);
    last = x;
  }
  EXPECT_EQ(chi2_quantile(0.0, 3), 0.0);
  EXPECT_TRUE(std::isinf(chi2_quantile(1.0, 3)));
  EXPECT_THROW((void)chi2_quantile(-0.1, 3), std::domain_error);
  EXPECT_THROW((void)chi2_quantile(0.5, 0), std::domain_error);
  EXPECT_THROW((void)anees_interval(0, 3), std::domain_error);
  EXPECT_THROW((void)gamma_p(-1.0, 1.0), std::domain_error);
}

TEST(ChiSquare, NormalQuantileMatchesTables) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(normal_quantile(0.99), 2.326347874040841, 1e-14);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-16);
  EXPECT_NEAR(normal_quantile(1e-6), -4.753424308822899, 1e-13);
}

TEST(ChiSquare, IntervalIsSymmetricInProbability) {
  const Interval b = chi2_interval(3, 0.95);
  EXPECT_NEAR(chi2_cdf(b.lower, 3), 0.025, 1e-15);
  EXPECT_NEAR(chi2_sf(b.upper, 3), 0.025, 1e-15);
  const Interval w = chi2_interval(3, 0.99);
  EXPECT_LT(w.lower, b.lower);
  EXPECT_GT(w.upper, b.upper);
}

// The largest bound the runner needs (1000 trials x 33 dof) is cheap.
TEST(ChiSquare, LargeIntervalIsFast) {
  const auto t0 = std::chrono::steady_clock::now();
  Interval b{};
  for (int i = 0; i < 100; ++i) b = anees_interval(1000, 33);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 10000.0);  // wall clock: wide, for the sanitizer build on a busy machine
  // Normal approximation: 33 +- 1.96 sqrt(2 * 33 / 1000) = [32.50, 33.50].
  EXPECT_NEAR(b.lower, 33 - 1.96 * std::sqrt(0.066), 0.01);
  EXPECT_NEAR(b.upper, 33 + 1.96 * std::sqrt(0.066), 0.01);
}

}  // namespace
