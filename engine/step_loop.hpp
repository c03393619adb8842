// The ONE step loop of every kind of run: the Monte-Carlo trial
// (trial_impl.hpp), export and replay (replay.cpp) and the covariance
// analysis (covariance.cpp) each describe WHAT they do at an event; the
// schedule of the events (which IMU step is a GNSS epoch, an aid epoch, a
// statistics epoch, when the stop flag is polled, what ends the run) is
// written here once. A new measurement is a new event here and a handler in
// each run that takes it.
//
// At each IMU epoch k = 0 .. steps (time t = t0 + k dt), in this order:
//   1. the GNSS epoch, if k is one (by rate outside the outages, or from a
//      list of recorded epochs);
//   2. the land-vehicle aids due at k (odometer, NHC / ZUPT / ZARU by rate,
//      or an IMU stationarity window closed by the last interval);
//   3. the statistics epoch, if k is an output epoch and fewer than `epochs`
//      were recorded;
//   4. unless k = steps, the IMU interval [t_k, t_k+1].
// The stop flag is polled every 256 IMU steps (well under a millisecond of
// work) and before each statistics epoch.
//
// A Run provides (static dispatch: no virtual call in the per-step loop):
//   bool gnss_epoch(std::int64_t k, double t, int j, bool statistics_epoch);
//        j: index of the GNSS epoch (rate: 0, 1, ... counting outage epochs;
//        list: index into the list); false ends the run as diverged
//   bool aid_epoch(std::int64_t k, int epoch, const AidsDue& due, bool statistics_epoch);
//   bool statistics_epoch(std::int64_t k, int epoch);   false: diverged
//   bool imu_interval(std::int64_t k);   true when the interval closed a
//        stationary window (IMU stationarity detection)
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "engine/scenario.hpp"
#include "sim/gnss/gnss_model.hpp"

namespace navmc::engine {

/// When each event of a run falls, in IMU steps.
struct Schedule {
  double t0 = 0.0;               // time of IMU epoch 0 [s]
  double dt = 0.0;               // IMU interval [s]
  std::int64_t steps = 0;        // IMU intervals: epochs k = 0 .. steps
  std::int64_t output_every = 1; // statistics epochs at k = 0, output_every, ...
  int epochs = 0;                // at most this many statistics epochs
  std::int64_t gnss_every = 0;   // GNSS epochs at k = gnss_every, 2 gnss_every, ... (0: none by rate)
  const sim::GnssSpec* outages = nullptr;  // a rate epoch inside its outages is skipped (nullptr: none)
  std::vector<std::int64_t> gnss_steps;    // GNSS epochs from a list (recorded data), non-decreasing
  std::int64_t odometer_every = 0;         // odometer epochs (0: none)
  std::int64_t aiding_every = 0;           // NHC, and ZUPT / ZARU with scenario detection (0: none)
};

/// The schedule of a scenario's trial (its GNSS rate and outages, aids and
/// output rate): the trial, export and the covariance analysis.
Schedule scenario_schedule(const Scenario& s);

/// The aids due at an IMU epoch.
struct AidsDue {
  bool odometer = false;  // an odometer epoch
  bool aiding = false;    // an NHC / ZUPT / ZARU epoch (scenario detection)
  bool detected = false;  // the last IMU interval closed a stationary window (IMU detection)
};

enum class LoopEnd { completed, diverged, stopped };

struct LoopResult {
  LoopEnd end = LoopEnd::completed;
  int epochs = 0;  // statistics epochs recorded (diverged: the epoch it diverged at)
};

/// Runs the schedule on `run` (see the header comment).
template <class Run>
LoopResult run_schedule(const Schedule& s, Run& run, const std::atomic<bool>* stop) {
  LoopResult out;
  int& epoch = out.epochs;
  int gnss_index = 0;   // j of the next rate GNSS epoch
  std::size_t listed = 0;  // next entry of s.gnss_steps
  // The next event steps (counters: no integer division per IMU step).
  std::int64_t next_gnss = s.gnss_every, next_out = 0, next_odometer = s.odometer_every,
               next_aiding = s.aiding_every;
  bool detected = false;
  auto diverged = [&out] {
    out.end = LoopEnd::diverged;
    return out;
  };
  for (std::int64_t k = 0; k <= s.steps; ++k) {
    if (stop && k % 256 == 0 && stop->load(std::memory_order_relaxed)) {
      out.end = LoopEnd::stopped;
      return out;
    }
    const double t = s.t0 + static_cast<double>(k) * s.dt;
    const bool output_epoch = k == next_out;
    if (output_epoch) next_out += s.output_every;
    const bool statistics = output_epoch && epoch < s.epochs;
    // 1. GNSS.
    if (s.gnss_every > 0 && k == next_gnss) {
      next_gnss += s.gnss_every;
      const int j = gnss_index++;
      if (!(s.outages && s.outages->in_outage(t)) && !run.gnss_epoch(k, t, j, statistics)) return diverged();
    }
    for (; listed < s.gnss_steps.size() && s.gnss_steps[listed] == k; ++listed)
      if (!run.gnss_epoch(k, t, static_cast<int>(listed), statistics)) return diverged();
    // 2. Aids.
    AidsDue due;
    due.odometer = s.odometer_every > 0 && k == next_odometer;
    if (due.odometer) next_odometer += s.odometer_every;
    due.aiding = s.aiding_every > 0 && k == next_aiding;
    if (due.aiding) next_aiding += s.aiding_every;
    due.detected = detected;
    if (due.odometer || due.aiding || due.detected) {
      detected = false;
      if (!run.aid_epoch(k, epoch, due, statistics)) return diverged();
    }
    // 3. Statistics.
    if (statistics) {
      if (stop && stop->load(std::memory_order_relaxed)) {
        out.end = LoopEnd::stopped;
        return out;
      }
      if (!run.statistics_epoch(k, epoch)) return diverged();
      ++epoch;
    }
    if (k == s.steps) break;
    // 4. The IMU interval [t_k, t_k+1].
    detected = run.imu_interval(k);
  }
  return out;
}

}  // namespace navmc::engine
