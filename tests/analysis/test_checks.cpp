// The consistency gate's evaluation on its own (analysis/metrics/checks.hpp,
// linked without app/): what a run's layout cannot measure, the default labels,
// and the failure of every check on statistics without a trial. The evaluation
// of each kind of check is tested in tests/app/test_checks.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/metrics/checks.hpp"

namespace {

using namespace navmc::analysis;

// 11 epochs at 0..10 s, position and accel-bias groups, a position NEES block, no NIS.
EnsembleLayout layout() {
  EnsembleLayout L;
  for (int k = 0; k <= 10; ++k) L.time.push_back(k);
  L.groups = {{"position_ned", "m", 3, {"N", "E", "D"}}, {"accel_bias", "m/s^2", 3, {"x", "y", "z"}}};
  L.nees = {{"nees_position", 3}};
  return L;
}

CheckSpec rms(const std::string& group, CheckSpec::Axis mode = CheckSpec::Axis::each) {
  CheckSpec c;
  c.kind = CheckSpec::Kind::rms_below;
  c.quantity = group;
  c.axis_mode = mode;
  c.limit = 1.0;
  return c;
}

TEST(CheckAvailability, NamesWhatTheRunLacks) {
  const EnsembleLayout L = layout();
  EXPECT_EQ(unavailable_reason(rms("position_ned"), L), "");
  CheckSpec sf = rms("accel_scale_factor");
  EXPECT_EQ(unavailable_reason(sf, L), "this run has no error group accel_scale_factor");
  sf.absent_hint = "estimated only with filter.states: scale_factors or cross_couplings";
  EXPECT_EQ(unavailable_reason(sf, L),
            "this run has no error group accel_scale_factor (estimated only with filter.states: scale_factors or "
            "cross_couplings)");
  CheckSpec full;
  full.quantity = "full";
  EXPECT_EQ(unavailable_reason(full, L), "this run has no NEES block full");
  CheckSpec nis;
  nis.kind = CheckSpec::Kind::mean_nis;
  nis.quantity = "nis";
  EXPECT_EQ(unavailable_reason(nis, L), "this run has no GNSS updates, hence no NIS (gnss disabled)");
  CheckSpec axis = rms("accel_bias", CheckSpec::Axis::component);
  axis.axis = 3;
  EXPECT_EQ(unavailable_reason(axis, L), "axis outside the group");
  CheckSpec late = rms("position_ned");
  late.window_start = 10.5;
  EXPECT_EQ(unavailable_reason(late, L), "the window holds no statistics epoch (the run has epochs from 0 s to 10 s)");
  late.window_start = 10.0;  // the last epoch is inside a window that starts at it
  EXPECT_EQ(unavailable_reason(late, L), "");
}

TEST(CheckLabel, KindQuantityAxisAndWindow) {
  CheckSpec c = rms("position_ned");
  c.axis_name = "horizontal";
  EXPECT_EQ(default_label(c), "rms position_ned horizontal");
  c.window_start = 300.0;
  c.window_end = 360.0;
  EXPECT_EQ(default_label(c), "rms position_ned horizontal in [300 s, 360 s]");
  c.window_end = -1.0;
  c.kind = CheckSpec::Kind::rms_sigma_ratio;
  EXPECT_EQ(default_label(c), "rms_over_sigma position_ned horizontal in [300 s, end]");
  const std::vector<CheckSpec> gate = default_checks(true);
  ASSERT_EQ(gate.size(), 4u);
  EXPECT_EQ(gate[0].label, "nees position");
  EXPECT_EQ(gate[3].label, "mean_nis");
  EXPECT_EQ(gate[3].confidence, kMeanNisConfidence);
}

TEST(CheckEvaluation, EveryCheckFailsWithoutATrial) {
  const EnsembleAccumulator empty(layout());
  CheckSpec share;
  share.quantity = "position";
  share.min_share = 0.5;
  CheckSpec missing = rms("gyro_bias");
  const std::vector<CheckResult> res = evaluate_checks({share, rms("position_ned"), missing}, empty);
  ASSERT_EQ(res.size(), 3u);
  for (const CheckResult& r : res) {
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(r.measured_text, "not evaluated");
    EXPECT_TRUE(std::isnan(r.measured));
  }
  EXPECT_EQ(res[0].detail, "no trial in the statistics (all diverged?)");
  EXPECT_EQ(res[2].detail, "this run has no error group gyro_bias");  // what it lacks comes first
}

}  // namespace
