// EnsembleAccumulator against a direct (two-pass) computation written here, and its
// bitwise reproducibility.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "analysis/metrics/consistency.hpp"
#include "analysis/metrics/ensemble.hpp"

namespace {

using namespace navmc::analysis;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

EnsembleLayout small_layout() {
  EnsembleLayout L;
  L.time = {0.0, 1.0, 2.0};
  L.groups = {{"position_ned", "m", 3, {"N", "E", "D"}}, {"clock_bias", "s", 1, {}}};
  L.nees = {{"nees_position", 3}, {"nees", 4}};
  L.nis_dof = 2;
  L.nis_capacity = 2;
  return L;
}

// Hand-made values (no random numbers): error, variance and NEES as simple functions
// of (trial, epoch, component).
double err(int t, int k, int i) { return (t + 1) * (k + 1) * 0.3 - 0.7 * i + 0.11 * t * t - 0.5; }
double var(int t, int k, int i) { return 0.5 + 0.1 * t + k + 0.25 * i; }

void fill_hand_made(TrialRecord& r, int t) {
  r.trial = t;
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 3; ++i) {
      r.error[0](k, i) = err(t, k, i);
      r.variance[0](k, i) = var(t, k, i);
    }
    r.error[1](k, 0) = 1e-3 * err(t, k, 3);
    r.variance[1](k, 0) = 1e-6 * var(t, k, 3);
    r.nees[0][k] = 1.0 + t + 0.5 * k;
    r.nees[1][k] = 2.0 + 0.25 * t * k;
  }
  r.add_nis(0.5, 1.0 + t);
  if (t != 1) r.add_nis(1.5, 3.0 - 0.5 * t);  // trial 1 has no second update
  if (t == 2) r.set_nis(1, 1.5, 2.0);          // same value, placed by slot
  r.rejected_updates = t;
  r.saturated_samples = 2 * t;
  if (t == 1) r.error[0](2, 1) = nan;  // not available: trial 1, last epoch, East
}

struct Direct {
  double mean = nan, std = nan, rms = nan;
  int n = 0;
};
Direct direct(const std::vector<double>& values) {
  Direct d;
  std::vector<double> v;
  for (double x : values)
    if (!std::isnan(x)) v.push_back(x);
  d.n = static_cast<int>(v.size());
  if (v.empty()) return d;
  double s = 0, s2 = 0;
  for (double x : v) {
    s += x;
    s2 += x * x;
  }
  d.mean = s / d.n;
  d.rms = std::sqrt(s2 / d.n);
  if (d.n > 1) {
    double ss = 0;
    for (double x : v) ss += (x - d.mean) * (x - d.mean);
    d.std = std::sqrt(ss / (d.n - 1));
  }
  return d;
}

TEST(Ensemble, ThreeHandMadeTrialsMatchDirectComputation) {
  const EnsembleLayout L = small_layout();
  EnsembleAccumulator acc(L);
  TrialRecord r(L);
  for (int t = 0; t < 3; ++t) {
    r.reset();
    fill_hand_made(r, t);
    acc.add(r);
  }
  // A diverged trial: excluded from the statistics, recorded with its epoch.
  r.reset();
  fill_hand_made(r, 3);
  r.mark_diverged(1);
  acc.add(r);

  EXPECT_EQ(acc.trials(), 3);
  EXPECT_EQ(acc.trials_added(), 4);
  ASSERT_EQ(acc.diverged().size(), 1u);
  EXPECT_EQ(acc.diverged()[0].trial, 3);
  EXPECT_EQ(acc.diverged()[0].epoch, 1);
  EXPECT_EQ(acc.rejected_updates(), 0 + 1 + 2);
  EXPECT_EQ(acc.saturated_samples(), 0 + 2 + 4);

  const RowMatrixXd mean = acc.mean(0), sd = acc.stddev(0), rms = acc.rms(0), sig = acc.sigma(0);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 3; ++i) {
      std::vector<double> e, v;
      for (int t = 0; t < 3; ++t) {
        e.push_back(t == 1 && k == 2 && i == 1 ? nan : err(t, k, i));
        v.push_back(var(t, k, i));
      }
      const Direct d = direct(e);
      const double sigma = std::sqrt((v[0] + v[1] + v[2]) / 3.0);
      const double tol = 1e-14 * (1 + std::abs(d.rms));
      EXPECT_EQ(acc.count(0)(k, i), d.n);
      EXPECT_NEAR(mean(k, i), d.mean, tol) << k << "," << i;
      EXPECT_NEAR(sd(k, i), d.std, tol) << k << "," << i;
      EXPECT_NEAR(rms(k, i), d.rms, tol) << k << "," << i;
      EXPECT_NEAR(sig(k, i), sigma, 1e-14 * sigma) << k << "," << i;
    }
  }
  // The 1-D group.
  for (int k = 0; k < 3; ++k) {
    const Direct d = direct({1e-3 * err(0, k, 3), 1e-3 * err(1, k, 3), 1e-3 * err(2, k, 3)});
    EXPECT_NEAR(acc.mean(1)(k, 0), d.mean, 1e-17);
    EXPECT_NEAR(acc.stddev(1)(k, 0), d.std, 1e-17);
  }
  // ANEES and its bounds for 3 trials.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(acc.anees(0)[k], (1.0 + 2.0 + 3.0) / 3 + 0.5 * k, 1e-14);
    EXPECT_NEAR(acc.anees(1)[k], 2.0 + 0.25 * k, 1e-14);
  }
  const Interval b = acc.nees_bounds(0);
  const Interval ref = anees_interval(3, 3);
  EXPECT_EQ(b.lower, ref.lower);
  EXPECT_EQ(b.upper, ref.upper);
  // ANEES position = 2, 2.5, 3 against [0.72, 5.6] for 3 trials x 3 dof: all inside.
  EXPECT_DOUBLE_EQ(acc.nees_inside_share(0), 1.0);

  // NIS: slot 0 has 3 values, slot 1 two (trial 1 had no second update).
  ASSERT_EQ(acc.nis_epochs(), 2);
  EXPECT_NEAR(acc.mean_nis()[0], (1 + 2 + 3) / 3.0, 1e-15);
  EXPECT_NEAR(acc.mean_nis()[1], (3.0 + 2.0) / 2.0, 1e-15);
  EXPECT_EQ(acc.nis_count()[1], 2);
  EXPECT_DOUBLE_EQ(acc.nis_time()[1], 1.5);
  EXPECT_NEAR(acc.overall_mean_nis(), (6.0 + 5.0) / 5.0, 1e-15);
  const Interval nb = acc.overall_nis_bounds();
  EXPECT_EQ(nb.lower, anees_interval(5, 2).lower);

  // Final horizontal errors (last epoch; trial 1 has a NaN East and is skipped).
  const std::vector<double>& fh = acc.final_horizontal_error();
  ASSERT_EQ(fh.size(), 2u);
  EXPECT_DOUBLE_EQ(fh[0], std::hypot(err(0, 2, 0), err(0, 2, 1)));
  EXPECT_DOUBLE_EQ(fh[1], std::hypot(err(2, 2, 0), err(2, 2, 1)));

  const RunSummary s = summarize(acc);
  EXPECT_EQ(s.trials, 3);
  EXPECT_EQ(s.diverged_trials, 1);
  EXPECT_NEAR(s.final_horizontal_rms, std::hypot(rms(2, 0), rms(2, 1)), 1e-14);
  EXPECT_NEAR(s.final_vertical_rms, rms(2, 2), 1e-14);
  double h2 = 0, v2 = 0;
  for (int k = 0; k < 3; ++k) {
    h2 += rms(k, 0) * rms(k, 0) + rms(k, 1) * rms(k, 1);
    v2 += rms(k, 2) * rms(k, 2);
  }
  EXPECT_NEAR(s.time_rms_horizontal, std::sqrt(h2 / 3), 1e-14);
  EXPECT_NEAR(s.time_rms_vertical, std::sqrt(v2 / 3), 1e-14);
  // Empirical quantile, definition 1: of two values, CEP50 is the smaller, CEP95 the larger.
  EXPECT_DOUBLE_EQ(s.cep50, std::min(fh[0], fh[1]));
  EXPECT_DOUBLE_EQ(s.cep95, std::max(fh[0], fh[1]));
  ASSERT_EQ(s.nees_inside_share.size(), 2u);
  EXPECT_EQ(s.nees_inside_share[0].first, "nees_position");
  EXPECT_NEAR(s.mean_nis, 2.2, 1e-15);
  EXPECT_EQ(s.rejected_updates, 3);
}

TEST(Ensemble, EmpiricalQuantileDefinition) {
  EXPECT_DOUBLE_EQ(cep({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(cep({3.0, 1.0, 2.0}, 0.95), 3.0);
  EXPECT_DOUBLE_EQ(cep({4.0, 1.0, 3.0, 2.0}, 0.5), 2.0);  // k = ceil(2) = 2
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);
  EXPECT_DOUBLE_EQ(cep(hundred, 0.95), 95.0);  // not 96: 0.95 * 100 rounds above 95
  EXPECT_DOUBLE_EQ(cep(hundred, 0.5), 50.0);
  EXPECT_DOUBLE_EQ(cep(hundred, 1.0), 100.0);
  EXPECT_DOUBLE_EQ(cep({nan, 5.0}, 0.5), 5.0);
  EXPECT_TRUE(std::isnan(cep({}, 0.5)));
  EXPECT_THROW((void)cep({1.0}, 0.0), std::domain_error);
}

TEST(Ensemble, RecordResetKeepsStorageAndValidates) {
  const EnsembleLayout L = small_layout();
  TrialRecord r(L);
  const double* p = r.error[0].data();
  r.error[0](0, 0) = 1.0;
  r.add_nis(0.5, 1.0);
  r.mark_diverged(2);
  r.reset();
  EXPECT_EQ(r.error[0].data(), p);
  EXPECT_TRUE(std::isnan(r.error[0](0, 0)));
  EXPECT_EQ(r.nis_count, 0);
  EXPECT_EQ(r.status, TrialStatus::ok);
  r.add_nis(0.5, 1.0);
  r.add_nis(1.5, 1.0);
  EXPECT_THROW(r.add_nis(2.5, 1.0), std::length_error);
  EXPECT_THROW(r.set_nis(2, 2.5, 1.0), std::out_of_range);
  r.reset();
  r.set_nis(1, 1.5, 4.0);  // slot 0 stays NaN (not available)
  EXPECT_EQ(r.nis_count, 2);
  EXPECT_TRUE(std::isnan(r.nis[0]));

  EnsembleAccumulator acc(L);
  TrialRecord wrong;  // not sized
  EXPECT_THROW(acc.add(wrong), std::invalid_argument);
  // A different NIS schedule is an error.
  TrialRecord a(L), b(L);
  a.add_nis(0.5, 1.0);
  b.add_nis(0.7, 1.0);
  acc.add(a);
  EXPECT_THROW(acc.add(b), std::invalid_argument);

  EnsembleLayout bad = L;
  bad.groups.push_back({"position_ned", "m", 3, {}});
  EXPECT_THROW(EnsembleAccumulator{bad}, std::invalid_argument);
}

// ---------------------------------------------------------------- reproducibility

// A value that depends only on (trial, epoch, component, what): the fill order cannot
// change it. splitmix64 (Steele, Lea, Flood 2014) hashed to a uniform in (0, 1).
double hashed(std::uint64_t trial, std::uint64_t k, std::uint64_t i, std::uint64_t what) {
  std::uint64_t z = trial * 0x9E3779B97F4A7C15ull + k * 0xBF58476D1CE4E5B9ull +
                    i * 0x94D049BB133111EBull + what * 0x2545F4914F6CDD1Dull + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

EnsembleLayout big_layout() {
  EnsembleLayout L;
  for (int k = 0; k < 50; ++k) L.time.push_back(0.1 * k);
  L.groups = {{"position_ned", "m", 3, {}}, {"accel_cross_coupling", "1", 6, {}}};
  L.nees = {{"nees_position", 3}};
  L.nis_dof = 3;
  L.nis_capacity = 10;
  return L;
}

// Fill epoch-major or component-major, in either direction.
void fill_random(TrialRecord& r, const EnsembleLayout& L, int t, bool transposed) {
  r.trial = t;
  for (std::size_t g = 0; g < L.groups.size(); ++g) {
    const int K = L.epochs(), m = L.groups[g].dim;
    for (int a = 0; a < (transposed ? m : K); ++a) {
      for (int b = 0; b < (transposed ? K : m); ++b) {
        const int k = transposed ? K - 1 - b : a, i = transposed ? a : b;
        r.error[g](k, i) = 10.0 * (hashed(t, k, i, g) - 0.5) * (1 + k);
        r.variance[g](k, i) = hashed(t, k, i, 100 + g) * (1 + k);
      }
    }
  }
  for (int k = 0; k < L.epochs(); ++k) r.nees[0][k] = -3.0 * std::log(hashed(t, k, 0, 7));
  for (int j = 0; j < 10; ++j) r.add_nis(1.0 + j, -2.0 * std::log(hashed(t, j, 0, 8)));
  if (t % 17 == 5) r.mark_diverged(t % 50);
}

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * a.size()) == 0;
}

TEST(Ensemble, SameTrialOrderGivesIdenticalBits) {
  const EnsembleLayout L = big_layout();
  constexpr int N = 40;

  // Path A: one record, reused (reset) for every trial, added as it is produced.
  EnsembleAccumulator a(L);
  TrialRecord slot(L);
  for (int t = 0; t < N; ++t) {
    slot.reset();
    fill_random(slot, L, t, false);
    a.add(slot);
  }
  // Path B: fresh records produced in reverse trial order with a transposed fill
  // order (as threads would), then added in trial order.
  std::vector<TrialRecord> records;
  for (int t = 0; t < N; ++t) records.emplace_back(L);
  for (int t = N - 1; t >= 0; --t) fill_random(records[static_cast<std::size_t>(t)], L, t, true);
  EnsembleAccumulator b(L);
  for (const TrialRecord& r : records) b.add(r);

  for (int g = 0; g < 2; ++g) {
    EXPECT_TRUE(same_bits(a.mean(g), b.mean(g)));
    EXPECT_TRUE(same_bits(a.stddev(g), b.stddev(g)));
    EXPECT_TRUE(same_bits(a.rms(g), b.rms(g)));
    EXPECT_TRUE(same_bits(a.sigma(g), b.sigma(g)));
  }
  EXPECT_TRUE(same_bits(a.anees(0), b.anees(0)));
  EXPECT_TRUE(same_bits(a.mean_nis(), b.mean_nis()));
  EXPECT_EQ(a.final_horizontal_error(), b.final_horizontal_error());
  EXPECT_EQ(a.diverged().size(), b.diverged().size());
  const RunSummary sa = summarize(a), sb = summarize(b);
  EXPECT_EQ(std::memcmp(&sa.time_rms_horizontal, &sb.time_rms_horizontal, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&sa.cep95, &sb.cep95, sizeof(double)), 0);
  EXPECT_EQ(a.trials(), N - 3);  // trials 5, 22 and 39 diverged
}

}  // namespace
