// One Monte-Carlo trial: the trial's sensors (its own random streams, fixed
// by (seed, trial, stream) only) corrupt the shared truth, the filter
// estimates, and the trial's record receives, at each statistics epoch, every
// error group of engine/error_groups.hpp (estimated minus true, with the
// filter's variance), the NEES blocks and, at each GNSS update, the NIS.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string_view>
#include <vector>

#include "analysis/metrics/ensemble.hpp"
#include "engine/beliefs.hpp"
#include "engine/gnss_sky.hpp"
#include "engine/step_loop.hpp"
#include "engine/scenario.hpp"
#include "sim/random/rng.hpp"
#include "sim/trajectory/truth.hpp"
#include "sim/vehicle/vehicle_model.hpp"

namespace navmc::engine {

/// The statistics layout of a scenario (error groups, NEES blocks, NIS, epochs).
analysis::EnsembleLayout make_layout(const Scenario& s);

/// What every trial of a run shares: the scenario, its truth, the filter's
/// beliefs and the record layout. Built once per run; read-only afterwards, so
/// any number of threads may run trials of it at once.
struct TrialContext {
  TrialContext(const Scenario& s, const sim::Truth& t);
  const Scenario& scenario;
  const sim::Truth& truth;
  FilterBeliefs beliefs;
  analysis::EnsembleLayout layout;
  Schedule schedule;  // when each event falls (step_loop.hpp)
  GnssSky sky;  // the satellites each GNSS epoch sees (empty unless gnss.solution: least_squares)
  std::vector<sim::StationaryInterval> stationary;  // the truth's stationary periods (ZUPT / ZARU, detection: scenario)
  std::vector<int> full_nees_left_out;  // states the full NEES leaves out: the clock, the degenerate ones
};

/// The filter states that are degenerate for the full NEES: sensor and
/// vehicle states whose term is zero in the truth and in the filter's model
/// (no sigma, no value, no random walk or Gauss-Markov process). Their error
/// stays 0 against a prior at its floor (engine::prior_floor) and would add 0
/// where a chi-square degree of freedom adds 1. Navigation states are never
/// left out. Indices in the filter's layout, ascending.
std::vector<int> degenerate_states(const Scenario& s);

/// The land-vehicle aids, in the order of the per-aid update counts
/// (TrialRecord::events, /aiding in the HDF5 file, the summary).
enum class Aid : int { odometer, nonholonomic, zero_velocity, zero_angular_rate };
inline constexpr int kAidCount = 4;
inline constexpr std::array<std::string_view, kAidCount> kAidNames{"odometer", "nonholonomic", "zero_velocity",
                                                                   "zero_angular_rate"};

/// A trial's initial INS state: truth0 plus value + sigma n per NED axis
/// (C_e_n0 at the true initial position), n from `rng` (the trial's
/// sim::stream::initial_errors stream).
nav::NavState draw_initial_ins(const InitialErrorSpec& ie, const nav::NavState& truth0, const Eigen::Matrix3d& C_e_n0,
                               sim::Rng& rng);

/// The dof of the NIS a tightly coupled trial records per GNSS epoch (the
/// epoch's chi-square(2 x satellites) NIS mapped to the chi-square(2) value of
/// the same tail probability).
inline constexpr int kTightNisDof = 2;

/// diverged_epoch of a trial that saw the stop flag: the record is incomplete
/// and the ensemble discards it.
inline constexpr int kTrialAborted = -2;

/// Runs one trial into a record sized from ctx.layout. The result depends only
/// on (scenario, trial). A set *stop aborts it within 256 IMU steps
/// (rec.diverged_epoch == kTrialAborted).
void run_trial(const TrialContext& ctx, std::int64_t trial, analysis::TrialRecord& rec,
               const std::atomic<bool>* stop = nullptr);

/// The same, for one trial on its own (tests, reruns).
void run_trial(const Scenario& s, const sim::Truth& truth, std::int64_t trial, analysis::TrialRecord& rec,
               const std::atomic<bool>* stop = nullptr);

}  // namespace navmc::engine
