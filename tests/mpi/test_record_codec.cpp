// What the MPI build (mpi/) relies on, tested in every build: a trial record
// survives encode/decode bit for bit (statistics of decoded records equal those
// of the originals), and a scenario rebuilt on another rank from its resolved
// YAML is the same scenario.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "mpi/record_codec.hpp"
#include "engine/trial.hpp"
#include "config/scenario.hpp"
#include "sim/trajectory/truth.hpp"

using namespace navmc;

namespace {

std::string source(const std::string& f) { return std::string(NAVMC_SOURCE_DIR) + "/" + f; }

bool same_bits(const double* a, const double* b, Eigen::Index n) {
  // An empty block may have no storage (null data()): memcmp needs non-null pointers.
  return n == 0 || std::memcmp(a, b, static_cast<std::size_t>(n) * sizeof(double)) == 0;
}

void expect_same(const analysis::TrialRecord& a, const analysis::TrialRecord& b) {
  EXPECT_EQ(a.trial, b.trial);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.diverged_epoch, b.diverged_epoch);
  EXPECT_EQ(a.nis_count, b.nis_count);
  EXPECT_EQ(a.rejected_updates, b.rejected_updates);
  EXPECT_EQ(a.saturated_samples, b.saturated_samples);
  ASSERT_EQ(a.error.size(), b.error.size());
  for (std::size_t g = 0; g < a.error.size(); ++g) {
    EXPECT_TRUE(same_bits(a.error[g].data(), b.error[g].data(), a.error[g].size())) << "group " << g;
    EXPECT_TRUE(same_bits(a.variance[g].data(), b.variance[g].data(), a.variance[g].size())) << "group " << g;
  }
  for (std::size_t k = 0; k < a.nees.size(); ++k)
    EXPECT_TRUE(same_bits(a.nees[k].data(), b.nees[k].data(), a.nees[k].size()));
  EXPECT_TRUE(same_bits(a.nis.data(), b.nis.data(), a.nis.size()));
  EXPECT_TRUE(same_bits(a.nis_time.data(), b.nis_time.data(), a.nis_time.size()));
  EXPECT_EQ(a.events, b.events);
  EXPECT_TRUE(same_bits(a.event_nis.data(), b.event_nis.data(), a.event_nis.size()));
  EXPECT_EQ(a.event_nis_dof, b.event_nis_dof);
}

}  // namespace

TEST(MpiCodec, RecordsSurviveBitForBit) {
  const app::Scenario s = app::load_scenario(source("tests/mpi/run.yaml"), {"trials=6"});
  const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
  const analysis::EnsembleLayout layout = engine::make_layout(s);
  const std::size_t rb = mpi::record_bytes(layout);
  analysis::EnsembleAccumulator direct(layout), decoded(layout);
  std::vector<std::byte> buf(rb);
  for (int t = 0; t < 6; ++t) {
    analysis::TrialRecord rec(layout), back;  // `back` unsized: decode sizes it
    engine::run_trial(s, truth, t, rec);
    if (t == 4) {  // the marks a diverged trial carries, and a NaN with a payload
      rec.mark_diverged(7);
      rec.error[0](3, 1) = -std::numeric_limits<double>::quiet_NaN();
    }
    mpi::encode_record(rec, layout, buf.data());
    mpi::decode_record(buf.data(), layout, back);
    expect_same(rec, back);
    direct.add(rec);
    decoded.add(back);
  }
  ASSERT_EQ(direct.trials(), 5);
  for (int g = 0; g < static_cast<int>(layout.groups.size()); ++g) {
    const auto a = direct.rms(g), b = decoded.rms(g);
    EXPECT_TRUE(same_bits(a.data(), b.data(), a.size()));
  }
  EXPECT_EQ(direct.diverged().size(), decoded.diverged().size());
}

TEST(MpiCodec, AidedRecordsKeepTheirEventsAndNis) {
  // The land-vehicle aids' counts and NIS sums cross the wire too.
  const app::Scenario s = app::load_scenario(source("tests/app/data/aided_car.yaml"), {"trials=2", "duration=60 s", "gnss.outages=[]"});
  const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
  const analysis::EnsembleLayout layout = engine::make_layout(s);
  ASSERT_FALSE(layout.events.empty());
  std::vector<std::byte> buf(mpi::record_bytes(layout));
  analysis::TrialRecord rec(layout), back;
  engine::run_trial(s, truth, 1, rec);
  ASSERT_GT(rec.event_nis_dof.sum(), 0);
  mpi::encode_record(rec, layout, buf.data());
  mpi::decode_record(buf.data(), layout, back);
  expect_same(rec, back);
}

TEST(MpiCodec, RejectsMalformedInput) {
  const app::Scenario s = app::load_scenario(source("tests/mpi/run.yaml"));
  const analysis::EnsembleLayout layout = engine::make_layout(s);
  std::vector<std::byte> buf(mpi::record_bytes(layout), std::byte{0});
  analysis::TrialRecord rec;
  EXPECT_THROW(mpi::decode_record(buf.data(), layout, rec), std::invalid_argument);
  analysis::TrialRecord wrong;  // not sized from the layout
  EXPECT_THROW(mpi::encode_record(wrong, layout, buf.data()), std::invalid_argument);
}

// A worker rank rebuilds rank 0's scenario from resolved_yaml and the file path;
// it must resolve to the same text again (the worker refuses the job otherwise).
TEST(MpiCodec, ResolvedScenarioRoundTrips) {
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(source("scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    const app::Scenario s = app::load_scenario(e.path().string());
    const app::Scenario again =
        app::scenario_from_tree(app::parse_yaml_text(s.resolved_yaml, s.source_file), s.source_file);
    EXPECT_EQ(again.resolved_yaml, s.resolved_yaml) << e.path();
    EXPECT_EQ(again.seed, s.seed);
    EXPECT_EQ(again.trials, s.trials);
    ++checked;
  }
  EXPECT_GE(checked, 5);
}
