// `navmc bench`: the cost of a Monte-Carlo trial-epoch (one IMU interval of
// one trial, everything included: sensor corruption, mechanization, filter,
// GNSS updates, error and statistics accumulation), per state size and
// covariance interval, at 1 and 2 threads, and the peak memory of `navmc run`
// for 1,000 and 10,000 trials. Prints a table and writes the same numbers as
// a tidy CSV (one value per row) so later changes can be compared.
#pragma once

#include <string>
#include <vector>

namespace navmc::app {

struct BenchCommand {
  std::string scenario;                   // "" : the installed scenarios/default.yaml
  std::string output = "results/bench.csv";
  std::vector<int> intervals;             // filter.covariance_interval values; empty: 1, 10 and 20
  std::vector<std::string> states;        // filter.states values; empty: biases, scale_factors, cross_couplings
  int trials_per_thread = 8;              // trials of each timing run, per thread
  int repeats = 3;                        // timing runs per point; the best one is reported
  int max_threads = 2;                    // scaling measured from 1 to this many threads
  std::vector<long> rss_trials;           // trial counts of the memory runs; empty: 1000 and 10000
  std::string rss_duration = "1 min";     // scenario duration of the memory runs
  bool no_rss = false;                    // skip the memory runs
  std::vector<std::string> set;           // extra key.path=value overrides for every run
  bool force = true;                      // the CSV is overwritten (results are dated inside)
  // Accuracy mode (instead of timing): the ensemble of each interval in
  // `intervals` against covariance_interval = 1 (the exact path), same trials.
  bool accuracy = false;
  long accuracy_trials = 0;               // 0: the scenario's trials
  // Covariance mode (instead of timing trial-epochs): one covariance analysis
  // (navmc budget without and with the per-source budget) against the
  // scenario's Monte Carlo on one thread, extrapolated to 1000 trials from
  // --trials trials (issue 18's speed targets: 1/50 and 1/10 of it).
  bool covariance = false;
};

int cmd_bench(const BenchCommand& c);

}  // namespace navmc::app
