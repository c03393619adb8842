// The consistency gate (analysis/metrics/checks.hpp, config/checks_config.hpp,
// app/check_report.hpp): parsing of the `checks:` block (strict keys, units,
// errors with key path and file:line), the default gate, and the
// evaluation of each kind of check on ensembles whose statistics are known by
// construction (deterministic errors and NEES values), plus one statistical
// case (chi-square NEES draws) whose pass/fail follows from binomial bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "analysis/metrics/chi_square.hpp"
#include "analysis/metrics/checks.hpp"
#include "app/check_report.hpp"
#include "config/checks_config.hpp"
#include "config/node.hpp"
#include "engine/error_groups.hpp"
#include "sim/random/rng.hpp"

namespace navmc::app {
namespace {

using analysis::CheckResult;
using analysis::CheckSpec;
using analysis::default_checks;
using analysis::EnsembleAccumulator;
using analysis::EnsembleLayout;
using analysis::evaluate_checks;
using analysis::TrialRecord;
using Kind = CheckSpec::Kind;
using Axis = CheckSpec::Axis;

constexpr double deg = std::numbers::pi / 180.0;

std::vector<CheckSpec> parse(const std::string& yaml) {
  const TreePtr t = parse_yaml_text(yaml, "checks.yaml");
  return parse_checks(Node(t, "").operator[]("checks"));
}

// The message of the ConfigError that parsing `yaml` throws ("" if none).
std::string parse_error(const std::string& yaml) {
  try {
    (void)parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// ------------------------------------------------------------ parsing

TEST(ParseChecks, EveryKindWithUnitsToSi) {
  const auto c = parse(
      "checks:\n"
      "  - {nees: position, inside_share: 0.9}\n"
      "  - {nees: full, inside_share: 80%, confidence: 0.99, window: {start: 10 s}}\n"
      "  - {nis: true, inside_share: 0.9}\n"
      "  - {mean_nis: inside}\n"
      "  - {rms: position_ned, axis: horizontal, below: 5 m, window: {start: 300 s, end: 6 min}}\n"
      "  - {rms: attitude_ned, axis: D, below: 0.5 deg, name: heading after the turns}\n"
      "  - {rms: gyro_bias, below: 2 deg/h}\n"
      "  - {rms_over_sigma: position_ned, within: [0.7, 1.3]}\n"
      "  - {rms_over_sigma: velocity_ned, axis: norm, within: [0.5, 2]}\n");
  ASSERT_EQ(c.size(), 9u);
  EXPECT_EQ(c[0].kind, Kind::nees_share);
  EXPECT_EQ(c[0].quantity, "position");
  EXPECT_DOUBLE_EQ(c[0].min_share, 0.9);
  EXPECT_DOUBLE_EQ(c[0].confidence, 0.95);  // the issue's 95% interval by default
  EXPECT_DOUBLE_EQ(c[0].window_start, 0.0);
  EXPECT_LT(c[0].window_end, 0.0);  // to the end of the run
  EXPECT_EQ(c[1].quantity, "full");
  EXPECT_DOUBLE_EQ(c[1].min_share, 0.8);
  EXPECT_DOUBLE_EQ(c[1].confidence, 0.99);
  EXPECT_DOUBLE_EQ(c[1].window_start, 10.0);
  EXPECT_EQ(c[2].kind, Kind::nis_share);
  EXPECT_EQ(c[3].kind, Kind::mean_nis);
  EXPECT_DOUBLE_EQ(c[3].confidence, 0.999);  // README: the gate's interval on the overall mean
  EXPECT_EQ(c[4].kind, Kind::rms_below);
  EXPECT_EQ(c[4].quantity, "position_ned");
  EXPECT_EQ(c[4].axis_mode, Axis::horizontal);
  EXPECT_DOUBLE_EQ(c[4].limit, 5.0);
  EXPECT_DOUBLE_EQ(c[4].window_start, 300.0);
  EXPECT_DOUBLE_EQ(c[4].window_end, 360.0);
  EXPECT_EQ(c[5].axis_mode, Axis::component);
  EXPECT_EQ(c[5].axis, 2);
  EXPECT_NEAR(c[5].limit, 0.5 * deg, 1e-15);
  EXPECT_EQ(c[5].label, "heading after the turns");
  EXPECT_EQ(c[6].axis_mode, Axis::each);  // default: every component
  EXPECT_NEAR(c[6].limit, 2.0 * deg / 3600.0, 1e-18);
  EXPECT_EQ(c[7].kind, Kind::rms_sigma_ratio);
  EXPECT_DOUBLE_EQ(c[7].ratio_lo, 0.7);
  EXPECT_DOUBLE_EQ(c[7].ratio_hi, 1.3);
  EXPECT_EQ(c[8].axis_mode, Axis::norm);
  for (const CheckSpec& s : c) {
    EXPECT_FALSE(s.label.empty());
    EXPECT_NE(s.where.find("checks.yaml:"), std::string::npos) << s.where;  // file:line of the item
  }
  EXPECT_NE(c[4].label.find("300 s"), std::string::npos) << c[4].label;  // the window is in the label
}

TEST(ParseChecks, ErrorsNameKeyPathAndFileLine) {
  struct Case {
    const char* yaml;
    const char* path;     // key path the message must name
    const char* message;  // part of the message
  };
  const Case cases[] = {
      {"checks:\n  - {nee: position, inside_share: 0.9}\n", "checks[0].nee", "did you mean 'nees'"},
      {"checks:\n  - {nees: position}\n", "checks[0]", "inside_share"},
      {"checks:\n  - {nees: heading, inside_share: 0.9}\n", "checks[0].nees", "position"},
      {"checks:\n  - {nees: position, inside_share: 1.5}\n", "checks[0].inside_share", "out of range"},
      {"checks:\n  - {nees: position, nis: true, inside_share: 0.9}\n", "checks[0]", "exactly one"},
      {"checks:\n  - {nees: position, inside_share: 0.9, below: 3 m}\n", "checks[0].below", "unknown key"},
      {"checks:\n  - {nis: false, inside_share: 0.9}\n", "checks[0].nis", "remove"},
      {"checks:\n  - {mean_nis: outside}\n", "checks[0].mean_nis", "inside"},
      {"checks:\n  - {mean_nis: inside, confidence: 1}\n", "checks[0].confidence", "below 1"},
      {"checks:\n  - {rms: position, below: 5 m}\n", "checks[0].rms", "did you mean 'position_ned'"},
      {"checks:\n  - {rms: position_ned, below: 5 deg}\n", "checks[0].below", ""},
      {"checks:\n  - {rms: position_ned, below: 0 m}\n", "checks[0].below", "out of range"},
      {"checks:\n  - {rms: position_ned}\n", "checks[0]", "below"},
      {"checks:\n  - {rms: gyro_bias, axis: horizontal, below: 1 deg/h}\n", "checks[0].axis", "x, y, z"},
      {"checks:\n  - {rms: position_ned, axis: up, below: 1 m}\n", "checks[0].axis", "horizontal"},
      {"checks:\n  - {rms: position_ned, below: 1 m, window: {start: 60 s, end: 30 s}}\n",
       "checks[0].window.end", "after its start"},
      {"checks:\n  - {rms: position_ned, below: 1 m, window: {begin: 60 s}}\n", "checks[0].window.begin",
       "unknown key 'begin'"},
      {"checks:\n  - {rms_over_sigma: position_ned, within: [1.3, 0.7]}\n", "checks[0].within", "high"},
      {"checks:\n  - {rms_over_sigma: position_ned, within: 1.3}\n", "checks[0].within", "two ratios"},
      {"checks:\n  - {rms_over_sigma: position_ned, within: [0.7, 1.3], below: 1 m}\n", "checks[0].below",
       "unknown key"},
      {"checks:\n  - {name: x}\n", "checks[0]", "needs one of the keys"},
      {"checks:\n  - nees\n", "checks[0]", "a check is a map"},
      {"checks: {nees: position, inside_share: 0.9}\n", "checks", "a list"},
      {"checks: []\n", "checks", "empty"},
  };
  for (const Case& c : cases) {
    const std::string msg = parse_error(c.yaml);
    SCOPED_TRACE(c.yaml);
    ASSERT_FALSE(msg.empty()) << "no error";
    EXPECT_NE(msg.find(std::string(": ") + c.path + ": "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("checks.yaml:", 0), 0u) << msg;  // starts with file:line
    EXPECT_NE(msg.find_first_of("0123456789"), std::string::npos) << msg;
  }
}

// Every error group of engine/error_groups.hpp is accepted, with its components
// as axes; the groups that not every filter estimates name the filter.states
// that do (shown when a run lacks the group).
TEST(ParseChecks, GroupsAxesAndRequiredStatesComeFromTheErrorGroupTable) {
  for (const engine::ErrorGroupInfo& g : engine::kErrorGroups) {
    const std::string last_axis(engine::axis_labels(g.axes)[static_cast<std::size_t>(g.dim - 1)]);
    const auto c = parse("checks:\n  - {rms: " + std::string(g.name) + ", axis: " + last_axis + ", below: 1}\n");
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].quantity, g.name);
    EXPECT_EQ(c[0].axis_mode, Axis::component);
    EXPECT_EQ(c[0].axis, g.dim - 1) << g.name;
  }
  const auto c = parse(
      "checks:\n"
      "  - {rms: accel_scale_factor, below: 100 ppm}\n"
      "  - {rms_over_sigma: gyro_cross_coupling, axis: zy, within: [0.5, 2]}\n"
      "  - {rms: velocity_ned, axis: vertical, below: 1 m/s}\n"
      "  - {nees: position, inside_share: 0.9}\n");
  EXPECT_EQ(c[0].absent_hint,
            "estimated only with filter.states: scale_factors or cross_couplings or g_sensitivity, or considered "
            "with filter.consider: [scale_factors]");
  EXPECT_NEAR(c[0].limit, 1e-4, 1e-18);
  EXPECT_EQ(c[1].absent_hint,
            "estimated only with filter.states: cross_couplings or g_sensitivity, or considered with "
            "filter.consider: [cross_couplings]");
  EXPECT_EQ(c[1].axis, 5);
  EXPECT_EQ(c[2].absent_hint, "");  // every filter estimates velocity
  EXPECT_EQ(c[2].axis_mode, Axis::vertical);
  EXPECT_EQ(c[3].absent_hint, "");
}

TEST(DefaultChecks, IssueDefinition) {
  const auto with_gnss = default_checks(true);
  ASSERT_EQ(with_gnss.size(), 4u);
  const char* blocks[] = {"position", "velocity", "attitude"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(with_gnss[static_cast<std::size_t>(i)].kind, Kind::nees_share);
    EXPECT_EQ(with_gnss[static_cast<std::size_t>(i)].quantity, blocks[i]);
    EXPECT_DOUBLE_EQ(with_gnss[static_cast<std::size_t>(i)].min_share, 0.85);
    EXPECT_DOUBLE_EQ(with_gnss[static_cast<std::size_t>(i)].confidence, 0.95);
  }
  EXPECT_EQ(with_gnss[3].kind, Kind::mean_nis);
  EXPECT_DOUBLE_EQ(with_gnss[3].confidence, 0.999);
  EXPECT_EQ(default_checks(false).size(), 3u);  // no GNSS, no NIS
}

// ------------------------------------------------------------ evaluation

// A layout like the runner's (15-state filter): K epochs at 1 Hz, NIS of dof 6
// at every epoch but the first.
EnsembleLayout layout(int epochs, bool gnss = true) {
  EnsembleLayout L;
  for (int k = 0; k < epochs; ++k) L.time.push_back(k);
  const std::vector<std::string> ned{"N", "E", "D"}, xyz{"x", "y", "z"};
  L.groups = {{"position_ned", "m", 3, ned},   {"velocity_ned", "m/s", 3, ned}, {"attitude_ned", "rad", 3, ned},
              {"accel_bias", "m/s^2", 3, xyz}, {"gyro_bias", "rad/s", 3, xyz}};
  L.nees = {{"nees_position", 3}, {"nees_velocity", 3}, {"nees_attitude", 3}, {"nees", 15}};
  if (gnss) {
    L.nis_dof = 6;
    L.nis_capacity = epochs - 1;
  }
  return L;
}

// Trials whose every NEES is `value` (the ANEES is then exactly `value`), whose
// errors are +a / -a in alternate trials (RMS exactly a) with predicted sigma
// `sigma`, and whose NIS is `nis`.
struct Synthetic {
  int trials = 100;
  double nees = 3.0;
  double a = 1.0, sigma = 1.0;
  double nis = 6.0;
};

// `edit(record, trial)` may change a record before it is added.
template <class Edit>
EnsembleAccumulator ensemble(const EnsembleLayout& L, const Synthetic& s, Edit edit) {
  EnsembleAccumulator acc(L);
  TrialRecord r(L);
  for (int i = 0; i < s.trials; ++i) {
    r.reset();
    r.trial = i;
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    for (std::size_t g = 0; g < L.groups.size(); ++g) {
      r.error[g].setConstant(sign * s.a);
      r.variance[g].setConstant(s.sigma * s.sigma);
    }
    for (auto& v : r.nees) v.setConstant(s.nees);
    for (int j = 0; j < L.nis_capacity; ++j) r.add_nis(j + 1.0, s.nis);
    edit(r, i);
    acc.add(r);
  }
  return acc;
}
EnsembleAccumulator ensemble(const EnsembleLayout& L, const Synthetic& s) {
  return ensemble(L, s, [](TrialRecord&, int) {});
}

CheckSpec spec(Kind kind, const std::string& quantity) {
  CheckSpec c;
  c.kind = kind;
  c.quantity = quantity;
  c.label = quantity;
  return c;
}

TEST(EvaluateChecks, NeesShareCountsEpochsInsideTheIntervalAndNamesTheFirstFailures) {
  const EnsembleLayout L = layout(100);
  // ANEES 3 at every epoch (inside [2.54, 3.50] for 100 trials x 3 dof), except
  // 10 at epochs 20..39 for the attitude block: 80% inside.
  const EnsembleAccumulator acc = ensemble(L, Synthetic{}, [](TrialRecord& r, int) {
    for (int k = 20; k < 40; ++k) r.nees[2][k] = 10.0;
  });
  CheckSpec att = spec(Kind::nees_share, "attitude");
  att.min_share = 0.85;
  CheckSpec att_low = att;
  att_low.min_share = 0.8;  // exactly the measured share: passes (>=)
  CheckSpec pos = att;
  pos.quantity = "position";
  CheckSpec window = att;
  window.window_start = 40.0;  // epochs 40..99 only
  const auto res = evaluate_checks({att, att_low, pos, window}, acc);
  ASSERT_EQ(res.size(), 4u);
  EXPECT_FALSE(res[0].pass);
  EXPECT_DOUBLE_EQ(res[0].measured, 0.8);
  ASSERT_EQ(res[0].failing_times.size(), 5u);  // the first five failing epochs
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(res[0].failing_times[static_cast<std::size_t>(i)], 20.0 + i);
    EXPECT_DOUBLE_EQ(res[0].failing_values[static_cast<std::size_t>(i)], 10.0);
  }
  EXPECT_NE(res[0].detail.find("20 above"), std::string::npos) << res[0].detail;
  EXPECT_TRUE(res[1].pass);
  EXPECT_TRUE(res[2].pass);
  EXPECT_DOUBLE_EQ(res[2].measured, 1.0);
  EXPECT_TRUE(res[3].pass);
  EXPECT_DOUBLE_EQ(res[3].measured, 1.0);
  EXPECT_NE(res[0].measured_text.find("100 epochs"), std::string::npos);
}

TEST(EvaluateChecks, NeesShareUsesEachEpochsOwnTrialCount) {
  // 20 trials; at epochs 50..99 only 5 of them have a NEES. An ANEES of 4.5 is
  // outside the 95% interval for 20 trials x 3 dof (upper 83.30 / 20 = 4.17) but
  // inside the one for 5 trials x 3 dof (upper 27.49 / 5 = 5.50): the bounds must
  // follow the count.
  const EnsembleLayout L = layout(100);
  const analysis::Interval b20 = analysis::anees_interval(20, 3), b5 = analysis::anees_interval(5, 3);
  ASSERT_FALSE(b20.contains(4.5));
  ASSERT_TRUE(b5.contains(4.5));
  Synthetic s;
  s.trials = 20;
  s.nees = 4.5;
  const EnsembleAccumulator acc = ensemble(L, s, [](TrialRecord& r, int trial) {
    if (trial >= 5)
      for (int k = 50; k < 100; ++k) r.nees[0][k] = std::numeric_limits<double>::quiet_NaN();
  });
  CheckSpec c = spec(Kind::nees_share, "position");
  c.min_share = 0.5;
  const auto res = evaluate_checks({c}, acc);
  EXPECT_DOUBLE_EQ(res[0].measured, 0.5);
  EXPECT_TRUE(res[0].pass);
  EXPECT_DOUBLE_EQ(res[0].failing_times.front(), 0.0);
}

TEST(EvaluateChecks, NisShareAndMeanNis) {
  const EnsembleLayout L = layout(101);  // 100 NIS slots at t = 1..100 s
  Synthetic s;
  const EnsembleAccumulator matched = ensemble(L, s);  // NIS exactly 6 = dof
  CheckSpec share = spec(Kind::nis_share, "nis");
  share.min_share = 0.9;
  CheckSpec mean = spec(Kind::mean_nis, "nis");
  mean.confidence = 0.999;
  auto res = evaluate_checks({share, mean}, matched);
  EXPECT_TRUE(res[0].pass);
  EXPECT_DOUBLE_EQ(res[0].measured, 1.0);
  EXPECT_TRUE(res[1].pass);
  EXPECT_DOUBLE_EQ(res[1].measured, 6.0);
  // The mean of 100 x 100 NIS of 6 dof: chi2(60000)/10000, 99.9% half-width
  // about 3.29 sqrt(2 * 6 / 10000) = 0.114. A mean of 6.3 is outside although
  // every epoch's own (wider, 100-trial, 95%) interval, about 6 +- 1.96 sqrt(12 / 100)
  // = [5.32, 6.68], holds it.
  s.nis = 6.3;
  const EnsembleAccumulator biased = ensemble(L, s);
  res = evaluate_checks({share, mean}, biased);
  EXPECT_TRUE(res[0].pass);
  EXPECT_FALSE(res[1].pass);
  EXPECT_NEAR(res[1].measured, 6.3, 1e-12);
  EXPECT_NE(res[1].detail.find("overconfident"), std::string::npos) << res[1].detail;
  EXPECT_EQ(res[1].bound.rfind("in [", 0), 0u) << res[1].bound;
  // A window over the last 10 updates: 1000 values, the mean is that of the window.
  s.nis = 6.0;
  const EnsembleAccumulator late = ensemble(L, s, [](TrialRecord& r, int) {
    for (int j = 90; j < 100; ++j) r.nis[j] = 9.0;  // slots 90..99 = t 91..100 s
  });
  CheckSpec w = mean;
  w.window_start = 91.0;
  res = evaluate_checks({share, mean, w}, late);
  EXPECT_DOUBLE_EQ(res[0].measured, 0.9);  // 10 of 100 update epochs outside
  EXPECT_TRUE(res[0].pass);
  EXPECT_NEAR(res[1].measured, 6.3, 1e-12);
  EXPECT_FALSE(res[1].pass);
  ASSERT_FALSE(res[1].failing_times.empty());  // names the updates that are outside
  EXPECT_DOUBLE_EQ(res[1].failing_times.front(), 91.0);
  EXPECT_NEAR(res[2].measured, 9.0, 1e-12);
  EXPECT_FALSE(res[2].pass);
}

TEST(EvaluateChecks, RmsBelowPerAxisModeAndWindow) {
  const EnsembleLayout L = layout(61);
  // Errors +-1 m on every axis, 3 m on N in [50, 60] s: RMS 1 m; horizontal
  // sqrt(2); norm sqrt(3); N 3 m in the window.
  const EnsembleAccumulator acc = ensemble(L, Synthetic{}, [](TrialRecord& r, int trial) {
    for (int k = 50; k <= 60; ++k) r.error[0](k, 0) = trial % 2 == 0 ? 3.0 : -3.0;
  });
  auto rms = [](Axis mode, int axis, double limit, double start = 0.0, double end = -1.0) {
    CheckSpec c = spec(Kind::rms_below, "position_ned");
    c.axis_mode = mode;
    c.axis = axis;
    c.limit = limit;
    c.window_start = start;
    c.window_end = end;
    return c;
  };
  const auto res = evaluate_checks(
      {rms(Axis::component, 1, 1.01), rms(Axis::component, 0, 2.0), rms(Axis::component, 0, 2.0, 0.0, 49.0),
       rms(Axis::horizontal, -1, 1.5, 0.0, 49.0), rms(Axis::horizontal, -1, 1.4, 0.0, 49.0),
       rms(Axis::norm, -1, 1.74, 0.0, 49.0), rms(Axis::vertical, -1, 1.01), rms(Axis::each, -1, 2.0),
       rms(Axis::each, -1, 3.01, 50.0, 60.0)},
      acc);
  EXPECT_TRUE(res[0].pass);
  EXPECT_DOUBLE_EQ(res[0].measured, 1.0);
  EXPECT_FALSE(res[1].pass);  // N reaches 3 m at 50 s
  EXPECT_DOUBLE_EQ(res[1].measured, 3.0);
  ASSERT_EQ(res[1].failing_times.size(), 5u);
  EXPECT_DOUBLE_EQ(res[1].failing_times[0], 50.0);
  EXPECT_DOUBLE_EQ(res[1].failing_times[4], 54.0);
  EXPECT_TRUE(res[2].pass);  // before the window of large errors
  EXPECT_TRUE(res[3].pass);
  EXPECT_NEAR(res[3].measured, std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(res[4].pass);  // sqrt(2) > 1.4
  EXPECT_TRUE(res[5].pass);
  EXPECT_NEAR(res[5].measured, std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(res[6].pass);
  EXPECT_FALSE(res[7].pass);  // each: N fails
  EXPECT_TRUE(res[8].pass);
  EXPECT_NE(res[1].bound.find("2 m"), std::string::npos) << res[1].bound;  // the group's unit
}

TEST(EvaluateChecks, RmsOverSigma) {
  const EnsembleLayout L = layout(50);
  Synthetic s;
  s.a = 2.0;
  s.sigma = 2.0;  // honest: ratio exactly 1
  const EnsembleAccumulator honest = ensemble(L, s);
  s.sigma = 1.0;  // overconfident: ratio 2
  const EnsembleAccumulator over = ensemble(L, s);
  // Overconfident in the vertical only: D sigma 1, N, E sigma 2.
  s.sigma = 2.0;
  const EnsembleAccumulator vertical = ensemble(L, s, [](TrialRecord& r, int) { r.variance[1].col(2).setConstant(1.0); });
  CheckSpec each = spec(Kind::rms_sigma_ratio, "velocity_ned");
  each.ratio_lo = 0.7;
  each.ratio_hi = 1.3;
  CheckSpec horizontal = each;
  horizontal.axis_mode = Axis::horizontal;
  CheckSpec norm = each;
  norm.axis_mode = Axis::norm;
  auto res = evaluate_checks({each, horizontal, norm}, honest);
  for (const auto& r : res) {
    EXPECT_TRUE(r.pass) << r.spec.label;
    EXPECT_DOUBLE_EQ(r.measured, 1.0);
  }
  res = evaluate_checks({each}, over);
  EXPECT_FALSE(res[0].pass);
  EXPECT_DOUBLE_EQ(res[0].measured, 2.0);
  EXPECT_DOUBLE_EQ(res[0].failing_times.front(), 0.0);
  res = evaluate_checks({each, horizontal, norm}, vertical);
  EXPECT_FALSE(res[0].pass);  // D: ratio 2
  EXPECT_TRUE(res[1].pass);   // N, E honest
  // norm: sqrt(3 * 4 / (4 + 4 + 1)) = 1.155, inside [0.7, 1.3]: the norm hides it.
  EXPECT_TRUE(res[2].pass);
  EXPECT_NEAR(res[2].measured, std::sqrt(12.0 / 9.0), 1e-12);
}

TEST(EvaluateChecks, WhatCannotBeMeasuredFailsAndIsBadInputBeforeTheRun) {
  const EnsembleLayout L = layout(30, /*gnss=*/false);
  const EnsembleAccumulator acc = ensemble(L, Synthetic{});
  const auto declared = parse(
      "checks:\n"
      "  - {rms: accel_scale_factor, below: 100 ppm}\n"
      "  - {mean_nis: inside}\n"
      "  - {nees: position, inside_share: 0.9, window: {start: 100 s}}\n"
      "  - {nees: position, inside_share: 0.9}\n");
  const auto res = evaluate_checks(declared, acc);
  ASSERT_EQ(res.size(), 4u);
  EXPECT_FALSE(res[0].pass);
  EXPECT_NE(res[0].detail.find("filter.states"), std::string::npos) << res[0].detail;
  EXPECT_FALSE(res[1].pass);
  EXPECT_NE(res[1].detail.find("no GNSS"), std::string::npos) << res[1].detail;
  EXPECT_FALSE(res[2].pass);
  EXPECT_NE(res[2].detail.find("window"), std::string::npos) << res[2].detail;
  EXPECT_TRUE(res[3].pass);
  try {
    validate_checks(declared, L);
    FAIL() << "validate_checks accepted a scale-factor group in a 15-state run";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("checks.yaml:2: checks[0]: ", 0), 0u) << msg;
  }
  EXPECT_NO_THROW(validate_checks({declared[3]}, L));
}

TEST(ReportChecks, OneLinePerCheckWithMeasuredValueBoundAndFirstFailingEpochs) {
  const EnsembleLayout L = layout(100);
  const EnsembleAccumulator acc = ensemble(L, Synthetic{}, [](TrialRecord& r, int) {
    for (int k = 20; k < 100; ++k) r.nees[2][k] = 10.0;
  });
  const auto res = evaluate_checks(default_checks(true), acc);
  std::ostringstream out;
  EXPECT_FALSE(report_checks(res, out));
  const std::string text = out.str();
  EXPECT_NE(text.find("PASS  nees position: 100.0% of 100 epochs inside (required >= 85.0%)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("FAIL  nees attitude: 20.0% of 100 epochs inside (required >= 85.0%)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("first failing epochs: t = 20 s (10), t = 21 s (10)"), std::string::npos) << text;
  EXPECT_NE(text.find("PASS  mean_nis: 6 (required in ["), std::string::npos) << text;
  EXPECT_NE(text.find("1 of 4 checks FAILED"), std::string::npos) << text;
  std::ostringstream ok;
  EXPECT_TRUE(report_checks(evaluate_checks(default_checks(true), ensemble(L, Synthetic{})), ok));
  EXPECT_NE(ok.str().find("all 4 checks passed"), std::string::npos) << ok.str();
}

// Statistical case: NEES_k of each trial drawn as a sum of 3 squared normals
// (chi-square(3), independent across epochs and trials), i.e. a consistent
// filter. Each of the K = 400 epochs is inside its 95% interval with
// probability 0.95: the number outside is binomial(400, 0.05), mean 20, sd 4.4,
// and the default 85% threshold allows 60 (9 sd): a false failure is out of the
// question. The same draws scaled by 1.5 (covariance 1.5x too small) put the
// ANEES near 4.5, above the upper bound 3.50 at essentially every epoch.
TEST(EvaluateChecks, ConsistentChiSquareEnsemblePassesOverconfidentFails) {
  const EnsembleLayout L = layout(400, false);
  auto draw = [&](double scale) {
    EnsembleAccumulator acc(L);
    TrialRecord r(L);
    for (int i = 0; i < 100; ++i) {
      r.reset();
      r.trial = i;
      sim::Rng rng(2024, static_cast<std::uint64_t>(i), sim::stream::user);
      for (auto& v : r.nees)
        for (Eigen::Index k = 0; k < v.size(); ++k) {
          double chi2 = 0.0;
          for (int d = 0; d < 3; ++d) chi2 += std::pow(rng.normal(), 2);
          v[k] = scale * chi2;
        }
      for (auto& e : r.error) e.setZero();
      acc.add(r);
    }
    return acc;
  };
  CheckSpec c = spec(Kind::nees_share, "position");
  c.min_share = 0.85;
  const auto consistent = evaluate_checks({c}, draw(1.0));
  EXPECT_TRUE(consistent[0].pass) << consistent[0].detail;
  // 4.4 sd of the binomial either side of 0.95 (independent epochs).
  EXPECT_NEAR(consistent[0].measured, 0.95, 4.4 * std::sqrt(0.05 * 0.95 / 400));
  const auto over = evaluate_checks({c}, draw(1.5));
  EXPECT_FALSE(over[0].pass);
  EXPECT_LT(over[0].measured, 0.05);
  EXPECT_NE(over[0].detail.find("overconfident"), std::string::npos);
}

// The number of independent epochs in the report (README: a rough, conservative
// AR(1) estimate from the lag-1 autocorrelation of the standardized ANEES).
int independent_epochs(const std::string& detail) {
  const auto at = detail.find(" independent epochs");
  const auto from = detail.rfind("about ", at);
  return std::stoi(detail.substr(from + 6, at - from - 6));
}

TEST(EvaluateChecks, ReportsHowManyIndependentEpochsTheShareRestsOn) {
  // ANEES_k = 3 + sqrt(6 / 100) z_k (every trial equal), z an AR(1) series of unit
  // variance and correlation rho, K epochs: K_eff = K (1 - rho) / (1 + rho). The
  // sample rho has sd about sqrt((1 - rho^2) / K); the bounds below are 4 sd.
  auto run = [&](double rho, int K) {
    const EnsembleLayout L = layout(K, false);
    sim::Rng rng(77, 0, sim::stream::user);
    std::vector<double> z(static_cast<std::size_t>(K));
    z[0] = rng.normal();
    for (std::size_t k = 1; k < z.size(); ++k) z[k] = rho * z[k - 1] + std::sqrt(1.0 - rho * rho) * rng.normal();
    const EnsembleAccumulator acc = ensemble(L, Synthetic{}, [&](TrialRecord& r, int) {
      for (Eigen::Index k = 0; k < K; ++k) r.nees[0][k] = 3.0 + std::sqrt(6.0 / 100.0) * z[static_cast<std::size_t>(k)];
    });
    CheckSpec c = spec(Kind::nees_share, "position");
    c.min_share = 0.85;
    return evaluate_checks({c}, acc).front();
  };
  // rho = 0, K = 2000: sd 0.022, rho_hat <= 0.089, K_eff >= 2000 * 0.911 / 1.089 = 1673.
  const CheckResult white = run(0.0, 2000);
  EXPECT_GE(independent_epochs(white.detail), 1673) << white.detail;
  EXPECT_LE(independent_epochs(white.detail), 2000) << white.detail;
  // rho = 0.9, K = 2000: K_eff = 105; sd 0.0097, rho_hat in [0.861, 0.939]: K_eff in [63, 149].
  const CheckResult correlated = run(0.9, 2000);
  EXPECT_GE(independent_epochs(correlated.detail), 63) << correlated.detail;
  EXPECT_LE(independent_epochs(correlated.detail), 149) << correlated.detail;
  // rho = 0.95, K = 400: K_eff = 10.3; sd 0.0156 and the sample rho's downward bias
  // (1 + 4 rho) / K = 0.012 give rho_hat in [0.926, 0.962], K_eff in [8, 15]. For
  // 8..15 independent epochs, 85% allows 1 or 2 outside, and binomial(K_eff, 0.05)
  // exceeds that with probability 3% to 14%: a pass is flagged as weak, a failure
  // is weighed by its probability under a consistent filter.
  const CheckResult short_run = run(0.95, 400);
  EXPECT_GE(independent_epochs(short_run.detail), 8) << short_run.detail;
  EXPECT_LE(independent_epochs(short_run.detail), 15) << short_run.detail;
  if (short_run.pass) {
    EXPECT_NE(short_run.detail.find("few for this threshold"), std::string::npos) << short_run.detail;
  } else {
    EXPECT_NE(short_run.detail.find("this far outside with probability"), std::string::npos) << short_run.detail;
  }
}

}  // namespace
}  // namespace navmc::app
