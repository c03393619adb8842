// A small synthetic run written with the real writer, shared by the HDF5 and plot tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <random>

#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/metrics/ensemble.hpp"

namespace test_support {

struct SmallRun {
  navmc::analysis::EnsembleLayout layout;
  navmc::analysis::RunSummary summary;
  int trials_total = 12;
  int trials_ok = 11;
  int diverged_trial = 4;
  int diverged_epoch = 5;
  int nis_slots = 0;
};

/// Box-Muller normal from a seeded mt19937_64 (the standard's normal_distribution is
/// implementation-defined).
inline double normal(std::mt19937_64& rng) {
  auto u = [&rng] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  return std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * std::numbers::pi * u());
}

/// Writes a 12-trial run (one diverged) with K = 40 epochs, five error groups, four NEES
/// blocks, NIS at 1 Hz except in an outage [1, 3] s, and per-trial data.
inline SmallRun write_small_run(const std::filesystem::path& path, int epochs = 40) {
  using namespace navmc::analysis;
  SmallRun run;
  EnsembleLayout& L = run.layout;
  for (int k = 0; k < epochs; ++k) L.time.push_back(0.1 * k);
  L.groups = {{"position_ned", "m", 3, {"N", "E", "D"}},
              {"velocity_ned", "m/s", 3, {"N", "E", "D"}},
              {"attitude_ned", "rad", 3, {"N", "E", "D"}},
              {"accel_bias", "m/s^2", 3, {"x", "y", "z"}},
              {"accel_cross_coupling", "1", 6, {}}};
  L.nees = {{"nees_position", 3}, {"nees_velocity", 3}, {"nees_attitude", 3}, {"nees", 21}};
  L.nis_dof = 3;
  L.nis_capacity = 8;
  const double scale[] = {1.0, 0.1, 1e-3, 1e-3, 1e-4};

  EnsembleAccumulator acc(L);
  h5::AtomicFile file(path);
  h5::TrialWriter writer(file.root(), L);
  TrialRecord r(L);
  for (int t = 0; t < run.trials_total; ++t) {
    std::mt19937_64 rng(1000 + t);
    r.reset();
    r.trial = t;
    for (std::size_t g = 0; g < L.groups.size(); ++g) {
      for (int k = 0; k < epochs; ++k) {
        const double sigma = scale[g] * (1.0 + 0.1 * k);
        for (int i = 0; i < L.groups[g].dim; ++i) {
          r.error[g](k, i) = sigma * normal(rng);
          r.variance[g](k, i) = sigma * sigma;
        }
      }
    }
    for (std::size_t b = 0; b < L.nees.size(); ++b)
      for (int k = 0; k < epochs; ++k) {
        double s = 0;
        for (int j = 0; j < L.nees[b].dof; ++j) s += std::pow(normal(rng), 2);
        r.nees[b][k] = s;
      }
    for (int k = 10; k < epochs; k += 10) {  // updates at 1, 2, 3 s ...; outage [1.5, 2.5] s
      if (L.time[k] > 1.5 && L.time[k] < 2.5) continue;
      double s = 0;
      for (int j = 0; j < 3; ++j) s += std::pow(normal(rng), 2);
      r.add_nis(L.time[k], s);
    }
    if (t == run.diverged_trial) r.mark_diverged(run.diverged_epoch);
    r.rejected_updates = t % 3;
    acc.add(r);
    writer.append(r);
  }
  run.summary = summarize(acc);
  run.summary.run_time = 1.25;
  run.summary.trials_per_second = run.trials_total / 1.25;
  run.nis_slots = acc.nis_epochs();

  h5::RunMetadata meta;
  meta.version = "0.1.0-test";
  meta.scenario_yaml = "name: small test run\nduration: 4 s\n";
  meta.seed = 42;
  meta.trials_requested = run.trials_total;
  meta.attributes["preset"] = "navigation";
  meta.outages = {{1.5, 3.0}};
  h5::write_run(file.root(), acc, run.summary, meta);
  file.commit();
  return run;
}

}  // namespace test_support
