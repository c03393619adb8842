#include "engine/ensemble.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace navmc::engine {

std::int64_t trial_count(const Scenario& s, const RunOptions& opt) {
  return opt.trial_count >= 0 ? opt.trial_count : s.trials;
}

int resolve_threads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

void run_block(const TrialContext& ctx, std::int64_t first, std::int64_t n, analysis::TrialRecord* const* recs,
               std::string* failures, int threads, const std::atomic<bool>* stop) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    // No exception may escape the parallel region: a failure is recorded per slot.
    try {
      failures[i].clear();
      run_trial(ctx, first + i, *recs[i], stop);
    } catch (const std::exception& e) {
      failures[i] = e.what();
    }
  }
}

OrderedReduction::OrderedReduction(const TrialContext& ctx, const RunOptions& opt, RunResult& out)
    : ctx_(ctx), opt_(opt), out_(out), first_(opt.first_trial),
      count_(trial_count(ctx.scenario, opt)) {}

OrderedReduction::Outcome OrderedReduction::add(const analysis::TrialRecord& r, const std::string& failure) {
  const std::int64_t trial = first_ + out_.trials_done;
  if (!failure.empty()) throw std::runtime_error("trial " + std::to_string(trial) + ": " + failure);
  if (r.status == analysis::TrialStatus::diverged && r.diverged_epoch == kTrialAborted) return Outcome::stopped;
  if (r.status == analysis::TrialStatus::diverged && opt_.on_diverged)
    opt_.on_diverged(trial, r.diverged_epoch,
                     r.diverged_epoch >= 0 ? ctx_.layout.time[static_cast<std::size_t>(r.diverged_epoch)] : 0.0);
  out_.stats->add(r);
  if (opt_.on_trial) opt_.on_trial(r);
  ++out_.trials_done;
  if (opt_.on_progress) opt_.on_progress(out_.trials_done);
  return Outcome::added;
}

void LocalScheduler::run(const TrialContext& ctx, int threads_requested, const std::atomic<bool>* stop,
                         OrderedReduction& reduce) const {
  const int threads = resolve_threads(threads_requested);
  const std::int64_t count = reduce.count();
  // Trials run in blocks; each block's records are added in trial order, so
  // the block size (and the thread count) never changes a bit of the result.
  const std::int64_t block = std::max<std::int64_t>(4 * threads, 8);
  std::vector<analysis::TrialRecord> recs(static_cast<std::size_t>(std::min(block, std::max<std::int64_t>(count, 1))));
  std::vector<analysis::TrialRecord*> slots;
  for (auto& r : recs) {
    r.resize(ctx.layout);
    slots.push_back(&r);
  }
  std::vector<std::string> failures(recs.size());
  for (std::int64_t b0 = 0; b0 < count; b0 += block) {
    const std::int64_t n = std::min(block, count - b0);
    run_block(ctx, reduce.first_trial() + b0, n, slots.data(), failures.data(), threads, stop);
    for (std::int64_t i = 0; i < n; ++i)
      if (reduce.add(recs[static_cast<std::size_t>(i)], failures[static_cast<std::size_t>(i)]) ==
          OrderedReduction::Outcome::stopped)
        return;  // interrupted: keep only the trials before it, in order
    if (stop && stop->load()) return;
  }
}

RunResult run_ensemble(const Scenario& s, const sim::Truth& truth, const RunOptions& opt) {
  const TrialContext ctx(s, truth);
  RunResult out;
  out.stats = std::make_unique<analysis::EnsembleAccumulator>(ctx.layout);
  OrderedReduction reduce(ctx, opt, out);
  out.trials_requested = reduce.count();
  const LocalScheduler local;
  const Scheduler& scheduler = opt.scheduler ? *opt.scheduler : local;
  const auto t0 = std::chrono::steady_clock::now();
  scheduler.run(ctx, opt.threads, opt.stop, reduce);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.complete = out.trials_done == out.trials_requested;
  out.summary = analysis::summarize(*out.stats);
  out.summary.run_time = out.seconds;
  out.summary.trials_per_second = out.seconds > 0 ? static_cast<double>(out.trials_done) / out.seconds : 0.0;
  return out;
}

}  // namespace navmc::engine
