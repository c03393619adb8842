// Random streams: Philox4x32-10 against the Random123 known-answer vectors,
// stream identity and independence, and the ziggurat normal sampler against
// the normal distribution (moments, Kolmogorov-Smirnov, tails, chi-square).
// Tolerances are multiples of the estimators' standard errors; false-alarm
// rates are stated per check.
#include <gtest/gtest.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "nav/core/cpu.hpp"
#include "sim/random/rng.hpp"

namespace navmc::sim {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Upper quantile of chi-square with k dof (Wilson-Hilferty), z = normal quantile.
double chi2_upper(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

TEST(Philox, RandomKnownAnswerVectors) {
  // Random123 tests/kat_vectors, "philox4x32 10" lines (counter, key, output).
  struct Kat {
    std::array<std::uint32_t, 4> ctr;
    std::array<std::uint32_t, 2> key;
    std::array<std::uint32_t, 4> out;
  };
  const Kat kats[] = {
      {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
      {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff},
       {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
      {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0},
       {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
  };
  for (const Kat& k : kats) EXPECT_EQ(philox4x32_10(k.ctr, k.key), k.out);
}

TEST(Rng, StreamIsPhiloxOfSeedTrialStreamAndBlock) {
  // The documented layout: key = seed, counter = [block lo, block hi, trial, stream].
  const std::uint64_t seed = 0x0123456789abcdefULL;
  Rng rng(seed, 37, stream::imu_in_run);
  const std::array<std::uint32_t, 2> key{0x89abcdefu, 0x01234567u};
  for (std::uint32_t block = 0; block < 20; ++block) {
    const auto w = philox4x32_10({block, 0, 37, stream::imu_in_run}, key);
    EXPECT_EQ(rng.next_u64(), (std::uint64_t{w[1]} << 32) | w[0]);
    EXPECT_EQ(rng.next_u64(), (std::uint64_t{w[3]} << 32) | w[2]);
  }
  EXPECT_EQ(rng.words_used(), 40u);
  // A sub-stream puts its number in the top 8 bits of counter word 3.
  Rng sub = Rng(seed, 37, stream::imu_in_run).substream(imu_sub::random_walk);
  const auto w = philox4x32_10({0, 0, 37, stream::imu_in_run | (imu_sub::random_walk << 24)}, key);
  EXPECT_EQ(sub.next_u64(), (std::uint64_t{w[1]} << 32) | w[0]);
}

TEST(Rng, TrialAloneEqualsTrialInsideARun) {
  // Trial 37 rebuilt on its own gives the same numbers as after 0..36 ran.
  std::vector<double> in_run;
  for (std::uint64_t trial = 0; trial <= 37; ++trial) {
    Rng r(2024, trial, stream::imu_turn_on);
    std::vector<double> v(100);
    r.fill_normal(v.data(), 100);
    if (trial == 37) in_run = v;
  }
  Rng alone(2024, 37, stream::imu_turn_on);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(alone.normal(), in_run[static_cast<std::size_t>(i)]);
}

TEST(Rng, FillNormalEqualsSuccessiveDraws) {
  // One long fill, then fills of 1..9 draws (the sensor asks for 6), which
  // cross the refill boundaries at every offset; with the AVX2 and the SSE2
  // refill (nav/core/cpu.hpp). About 1.5% of draws take the slow path.
  for (const nav::cpu::Simd level : {nav::cpu::Simd::avx2, nav::cpu::Simd::baseline}) {
    nav::cpu::limit_simd(level);
    Rng a(5, 1, stream::user), b(5, 1, stream::user);
    std::vector<double> v(1001);
    a.fill_normal(v.data(), 1001);
    for (double x : v) EXPECT_EQ(x, b.normal());
    for (int rep = 0; rep < 3000; ++rep) {
      const int n = 1 + rep % 9;
      a.fill_normal(v.data(), n);
      for (int i = 0; i < n; ++i) ASSERT_EQ(v[static_cast<std::size_t>(i)], b.normal()) << rep << " " << i;
    }
    EXPECT_EQ(a.words_used(), b.words_used());
  }
  nav::cpu::limit_simd(nav::cpu::Simd::avx2);
}

TEST(Rng, RejectsOutOfRangeTrialAndStream) {
  EXPECT_THROW(Rng(1, std::uint64_t{1} << 32, 1), std::invalid_argument);
  EXPECT_THROW(Rng(1, 0, stream::max_id + 1), std::invalid_argument);
  EXPECT_NO_THROW(Rng(1, (std::uint64_t{1} << 32) - 1, stream::max_id));
  const Rng r(1, 0, 1);
  EXPECT_THROW((void)r.substream(0), std::invalid_argument);
  EXPECT_THROW((void)r.substream(256), std::invalid_argument);
  EXPECT_THROW((void)r.substream(1).substream(1), std::invalid_argument);
}

TEST(Rng, UniformMoments) {
  Rng r(11, 0, stream::user);
  const int n = 1000000;
  double s = 0.0, s2 = 0.0, lo = 1.0, hi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    s += u;
    s2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  // se(mean) = sqrt(1/12 / n) = 2.9e-4; se(var) = sqrt((1/80 - 1/144) / n) = 7.5e-5; 5 sigma
  EXPECT_NEAR(mean, 0.5, 5 * 2.9e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 5 * 7.5e-5);
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
}

// One large sample shared by the normal-distribution tests.
const std::vector<double>& normal_sample() {
  static const std::vector<double> v = [] {
    std::vector<double> x(2000000);
    Rng r(42, 3, stream::user);
    r.fill_normal(x.data(), static_cast<int>(x.size()));
    return x;
  }();
  return v;
}

TEST(Ziggurat, Moments) {
  const auto& x = normal_sample();
  const double n = static_cast<double>(x.size());
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  for (double v : x) {
    s1 += v;
    s2 += v * v;
    s3 += v * v * v;
    s4 += v * v * v * v;
  }
  const double m = s1 / n, var = s2 / n, skew = s3 / n, kurt = s4 / n;
  // Standard errors for N(0,1): mean 1/sqrt(n), E x^2 sqrt(2/n), E x^3 sqrt(15/n),
  // E x^4 sqrt(96/n); bounds at 5 sigma (false alarm 6e-7 each).
  EXPECT_NEAR(m, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5 * std::sqrt(2 / n));
  EXPECT_NEAR(skew, 0.0, 5 * std::sqrt(15 / n));
  EXPECT_NEAR(kurt, 3.0, 5 * std::sqrt(96 / n));
}

TEST(Ziggurat, KolmogorovSmirnov) {
  std::vector<double> x = normal_sample();
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double F = normal_cdf(x[i]);
    d = std::max({d, (static_cast<double>(i) + 1) / n - F, F - static_cast<double>(i) / n});
  }
  // Kolmogorov distribution: P(sqrt(n) D > 1.95) = 0.001.
  EXPECT_LT(std::sqrt(n) * d, 1.95) << "D = " << d;
}

TEST(Ziggurat, TailsIncludingBeyondTheBaseStrip) {
  const auto& x = normal_sample();
  const double n = static_cast<double>(x.size());
  const double r = detail::kZigR;  // 3.654: beyond it the exact tail sampler is used
  for (const double c : {1.0, 2.0, 3.0, r, 4.0, 4.5}) {
    std::int64_t hi = 0, lo = 0;
    for (double v : x) {
      hi += v > c;
      lo += v < -c;
    }
    const double p = 1.0 - normal_cdf(c);
    const double sd = std::sqrt(n * p * (1 - p));
    // binomial counts; 5 sigma (plus 1 count for the smallest expectations)
    EXPECT_NEAR(static_cast<double>(hi), n * p, 5 * sd + 1) << "upper tail beyond " << c;
    EXPECT_NEAR(static_cast<double>(lo), n * p, 5 * sd + 1) << "lower tail beyond " << c;
  }
}

TEST(Ziggurat, ChiSquareOnFineBins) {
  // 200 bins of width 0.04 over [-4, 4] plus two tail bins: probes the layer
  // edges (width ~0.01-0.3) and the wedges.
  const auto& x = normal_sample();
  const int bins = 200;
  std::vector<double> count(bins + 2, 0.0);
  for (double v : x) {
    const int b = v < -4.0 ? 0 : (v >= 4.0 ? bins + 1 : std::min(bins, 1 + static_cast<int>((v + 4.0) / 0.04)));
    count[static_cast<std::size_t>(b)] += 1;
  }
  const double n = static_cast<double>(x.size());
  double chi2 = 0.0;
  for (int b = 0; b < bins + 2; ++b) {
    const double a = b == 0 ? -INFINITY : -4.0 + 0.04 * (b - 1);
    const double c = b == bins + 1 ? INFINITY : -4.0 + 0.04 * b;
    const double e = n * (normal_cdf(c) - normal_cdf(a));
    chi2 += (count[static_cast<std::size_t>(b)] - e) * (count[static_cast<std::size_t>(b)] - e) / e;
  }
  // dof = 201; upper 0.001 quantile
  EXPECT_LT(chi2, chi2_upper(201, 3.090)) << "chi2 = " << chi2;
}

TEST(Ziggurat, TablesAreTheLayersOfTheNormal) {
  // Every layer has the same area v, and the top layer closes at the mode.
  using namespace detail;
  auto f = [](double x) { return std::exp(-0.5 * x * x); };
  for (int i = 1; i < 256; ++i) {
    const double area = kZigX[i] * (kZigF[i + 1] - kZigF[i]);
    EXPECT_NEAR(area / kZigV, 1.0, 1e-11) << "layer " << i;
    EXPECT_NEAR(kZigF[i], f(kZigX[i]), 4e-16) << i;
    EXPECT_NEAR(kZigK[i], kZigX[i + 1] / kZigX[i], 4e-16) << i;
  }
  // base strip: rectangle r f(r) plus the tail area sqrt(pi/2) erfc(r/sqrt 2)
  const double r = kZigR;
  EXPECT_NEAR((r * f(r) + std::sqrt(std::numbers::pi / 2) * std::erfc(r / std::sqrt(2.0))) / kZigV, 1.0, 1e-13);
  EXPECT_NEAR(kZigX[0] * f(r) / kZigV, 1.0, 1e-13);
  EXPECT_EQ(kZigX[256], 0.0);
}

TEST(Rng, StreamsAreUncorrelated) {
  // Correlation of paired draws between neighbouring trials, neighbouring
  // stream ids, sub-streams and lag 1; each within 5 / sqrt(n).
  const int n = 400000;
  auto corr = [&](Rng a, Rng b) {
    double s = 0;
    for (int i = 0; i < n; ++i) s += a.normal() * b.normal();
    return s / n;
  };
  const double bound = 5.0 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(corr(Rng(9, 0, 1), Rng(9, 1, 1)), 0.0, bound);
  EXPECT_NEAR(corr(Rng(9, 0, 1), Rng(9, 0, 2)), 0.0, bound);
  EXPECT_NEAR(corr(Rng(9, 0, 1), Rng(10, 0, 1)), 0.0, bound);
  EXPECT_NEAR(corr(Rng(9, 0, 2).substream(1), Rng(9, 0, 2).substream(2)), 0.0, bound);
  Rng r(9, 0, 1);
  double prev = r.normal(), s = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x * prev;
    prev = x;
  }
  EXPECT_NEAR(s / n, 0.0, bound);
}

// Not an assertion, so not run in CI (DISABLED_; run with --gtest_also_run_disabled_tests).
TEST(Rng, DISABLED_SpeedReport) {
  Rng r(1, 0, stream::user);
  const int n = 20000000;
  std::vector<double> buf(1000);
  const std::clock_t c0 = std::clock();  // processor time: the machine may be shared
  double acc = 0;
  for (int i = 0; i < n / 1000; ++i) {
    r.fill_normal(buf.data(), 1000);
    acc += buf[7];
  }
  const double ns = 1e9 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / n;
  std::printf("normal draw: %.2f ns CPU (checksum %g)\n", ns, acc);
  RecordProperty("ns_per_normal", std::to_string(ns));
  SUCCEED();
}

}  // namespace
}  // namespace navmc::sim
