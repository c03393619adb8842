// The model lint (config/lint.hpp): a matched filter has nothing to report; the
// default scenario's 15-state filter on the tactical preset reports exactly
// the terms it does not model; a belief below the truth is named with its key.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "config/lint.hpp"
#include "config/scenario.hpp"

using namespace navmc;

namespace {

std::string file(const std::string& f) { return std::string(NAVMC_SOURCE_DIR) + "/" + f; }

// The key path of each line (up to the first ": ").
std::vector<std::string> keys(const std::vector<std::string>& lines) {
  std::vector<std::string> k;
  for (const auto& l : lines) k.push_back(l.substr(0, l.find(": ")));
  return k;
}

bool has(const std::vector<std::string>& lines, const std::string& key, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
    return l.rfind(key + ": ", 0) == 0 && l.find(text) != std::string::npos;
  });
}

}  // namespace

TEST(ModelLint, MatchedFilterHasNothingToReport) {
  // Turn-on biases, random walks and white noise only, all estimated or in Q.
  const auto lines = app::model_mismatches(app::load_scenario(file("tests/app/data/matched_car.yaml")));
  EXPECT_TRUE(lines.empty()) << lines.front();
}

TEST(ModelLint, PlainFilterOnTheDefaultCarNamesTheUnmodelledTerms) {
  const auto lines = app::model_mismatches(app::load_scenario(file("scenarios/mismatch/default-15-random-walk.yaml")));
  // tactical.yaml: scale factors, cross-couplings, G_g, quantization, and the
  // Gauss-Markov instability under filter.bias_model: random_walk; no range
  // (0: unlimited), no GNSS correlated error, the filter's beliefs otherwise matched.
  const std::vector<std::string> expected{
      "imu.accel.bias_instability", "imu.accel.scale_factor", "imu.accel.cross_coupling", "imu.accel.quantization",
      "imu.gyro.bias_instability",  "imu.gyro.scale_factor",  "imu.gyro.cross_coupling",  "imu.gyro.quantization",
      "imu.gyro.g_sensitivity"};
  EXPECT_EQ(keys(lines), expected);
  EXPECT_TRUE(has(lines, "imu.gyro.scale_factor", "1-sigma [400 ppm, 300 ppm, 350 ppm]")) << lines[5];
  EXPECT_TRUE(has(lines, "imu.gyro.scale_factor", "filter.states: biases"));
  EXPECT_TRUE(has(lines, "imu.gyro.bias_instability", "3.5 deg/h, 100 s"));
  // G_g at rest: the largest row norm of |G_g| (row 2: 0.5, 1.9, 1.6 deg/h/g) times g.
  EXPECT_TRUE(has(lines, "imu.gyro.g_sensitivity", "up to 2.534 deg/h")) << lines.back();
}

// The shipped default estimates the biases and their Gauss-Markov
// instability and considers every other eq. (4) term: only the quantization,
// which no filter models, is left.
TEST(ModelLint, ShippedDefaultLeavesOnlyTheQuantization) {
  const auto lines = app::model_mismatches(app::load_scenario(file("scenarios/default.yaml")));
  const std::vector<std::string> expected{"imu.accel.quantization", "imu.gyro.quantization"};
  EXPECT_EQ(keys(lines), expected);
  // Considering a term is enough to leave the list; a consider belief below the truth enters it.
  const auto less = app::model_mismatches(app::load_scenario(
      file("scenarios/default.yaml"), {"filter.model.imu.gyro.g_sensitivity.sigma=0.1 deg/h/g"}));
  EXPECT_TRUE(has(less, "imu.gyro.g_sensitivity", "filter.model.imu.gyro.g_sensitivity: 0.1 deg/h/g against 1.9 deg/h/g"));
}

TEST(ModelLint, EstimatedTermsLeaveTheListAndBeliefsBelowTheTruthEnterIt) {
  const auto lines = app::model_mismatches(app::load_scenario(
      file("scenarios/mismatch/default-15-random-walk.yaml"),
      {"filter.states=cross_couplings", "filter.model.imu.gyro.noise=0.001 deg/sqrt(h)",
       "filter.model.gnss.lever_arm=[0.4 m, 0 m, -1.2 m]", "filter.model.initial_errors.position=1 m"}));
  for (const auto& l : lines) {
    EXPECT_EQ(l.find("scale_factor: in the truth"), std::string::npos) << l;
    EXPECT_EQ(l.find("cross_coupling: in the truth"), std::string::npos) << l;
  }
  EXPECT_TRUE(has(lines, "imu.gyro.noise", "filter.model.imu.gyro.noise: 0.001 deg/sqrt(h) against 0.01 deg/sqrt(h)"));
  EXPECT_TRUE(has(lines, "gnss.lever_arm", "[-0.1 m, 0 m, 0 m]"));
  EXPECT_TRUE(has(lines, "initial_errors.position", "1 m against 2 m"));
}
