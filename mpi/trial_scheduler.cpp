// MpiScheduler: a run's trials over the ranks (distributed.hpp: Work). Rank
// 0's main thread computes blocks of its own and adds every record whose turn
// has come, in trial order (LocalTrials); its coordinator thread
// (TrialCoordinator, on coordinator.hpp's loop) hands blocks out on request and
// receives the records of the other ranks.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/ensemble.hpp"
#include "engine/trial.hpp"
#include "mpi/coordinator.hpp"
#include "mpi/distributed.hpp"
#include "mpi/process.hpp"
#include "mpi/record_codec.hpp"
#include "mpi/transport.hpp"

namespace navmc::mpi {
namespace {

using engine::Scenario;
using engine::TrialContext;

constexpr std::size_t kWindowBytes = std::size_t{256} << 20;  // rank 0's buffer of early records [bytes]

// A finished trial waiting for its turn (relative trial index -> record).
struct Slot {
  std::unique_ptr<analysis::TrialRecord> rec;
  std::string failure;  // an exception of a trial run on rank 0
};

// The state of a trial run shared by rank 0's main thread (computes,
// accumulates) and its coordinator thread (all MPI during the run).
struct TrialState final : RunState {
  explicit TrialState(const analysis::EnsembleLayout& l) : layout(l) {}
  const analysis::EnsembleLayout& layout;
  std::int64_t count = 0;          // trials of the run
  std::int64_t window = 0;         // blocks start before next_expected + window
  std::int64_t next_b0 = 0;        // first trial not yet handed out
  std::int64_t next_expected = 0;  // next trial to add to the statistics
  std::vector<std::pair<std::int64_t, std::int64_t>> refill;  // blocks of a lost rank, for rank 0
  std::map<std::int64_t, Slot> pending;
  std::vector<std::unique_ptr<analysis::TrialRecord>> pool;  // reusable records

  std::unique_ptr<analysis::TrialRecord> take() {  // under m
    if (pool.empty()) return std::make_unique<analysis::TrialRecord>(layout);
    auto r = std::move(pool.back());
    pool.pop_back();
    return r;
  }
  // Trials the run ends with: all, or those handed out before a rank was lost. Under m.
  [[nodiscard]] std::int64_t end() const { return no_more ? next_b0 : count; }
  // Next block [b0, b0 + n) for a requester wanting `want` trials; n = 0: none
  // left; false: not yet (beyond the window). Under m.
  bool next_block(std::int64_t want, std::int64_t& b0, std::int64_t& n) {
    if (no_more || next_b0 >= count) {
      b0 = next_b0;
      n = 0;
      return true;
    }
    n = std::min(want, count - next_b0);
    if (next_b0 + n > next_expected + window) return false;
    b0 = next_b0;
    next_b0 += n;
    return true;
  }
  // Stores the encoded record of relative trial `t`.
  void store(std::int64_t t, const std::byte* bytes) {
    std::unique_ptr<analysis::TrialRecord> rec;
    {
      std::lock_guard<std::mutex> lk(m);
      rec = take();
    }
    decode_record(bytes, layout, *rec);
    std::lock_guard<std::mutex> lk(m);
    pending[t] = Slot{std::move(rec), {}};
  }
};

// Rank 0's coordinator of a trial run: answers block requests, receives
// results, until every worker has been told that no block is left (or is
// lost). A worker is at work from the job's start until then.
class TrialCoordinator final : public Coordinator {
 public:
  TrialCoordinator(const std::shared_ptr<TrialState>& state, std::int64_t job, std::size_t rb,
                   const std::atomic<bool>* stop)
      : Coordinator(state, job, stop,
                    {.unit = "trials", .kept = "what the ranks finished", .first_pause_us = 20,
                     .max_pause_us = 1000, .drop_other_jobs = false}),
        sh_(*state),
        rb_(rb),
        held_(peers_.size()) {}

 private:
  // The block a worker holds and the one it waits for.
  struct Held {
    std::int64_t b0 = 0, n = 0;  // the block it holds (n = 0: none)
    std::int64_t want = 0;       // block size it asked for
    bool parked = false;         // asked beyond the window: answered when the window moves
  };

  void start() override {
    for (std::size_t w = 1; w < peers_.size(); ++w) peers_[w].at_work = true;  // every worker got the job
  }
  void idle() override {
    for (std::size_t w = 1; w < peers_.size(); ++w)
      if (held_[w].parked && !peers_[w].lost) try_assign(static_cast<int>(w));
  }
  bool handle(int w, int tag, In& in) override {
    if (tag == kRequest) {
      // A window of at least two blocks per rank keeps every rank busy.
      const std::int64_t asked = in.i64();
      held_[static_cast<std::size_t>(w)].want =
          std::max<std::int64_t>(1, std::min(asked, sh_.window / (2 * static_cast<std::int64_t>(peers_.size()))));
      try_assign(w);
      return true;
    }
    if (tag == kResult) {
      take_records(in, w, false);
      try_assign(w);
      return true;
    }
    return false;
  }
  // A stopped worker answers with kPartial (or kError); a kResult sent before
  // the kStop arrived is taken too.
  bool answer(int w, int tag, In& in, bool awaited) override {
    if (!awaited) return false;
    if (tag == kResult) take_records(in, w, false);
    if (tag == kPartial) take_records(in, w, true);
    return tag == kPartial || tag == kError;
  }
  void give_back(int w) override {  // rank 0 runs the block itself
    const Held& h = held_[static_cast<std::size_t>(w)];
    if (h.n > 0) sh_.refill.emplace_back(h.b0, h.n);
  }

  void try_assign(int w);
  void take_records(In& in, int w, bool partial);

  TrialState& sh_;
  const std::size_t rb_;
  std::vector<Held> held_;  // by rank
};

// Sends worker w its next block, or parks its request (beyond the window);
// a block of length 0 (none left) ends its work.
void TrialCoordinator::try_assign(int w) {
  Held& h = held_[static_cast<std::size_t>(w)];
  std::int64_t b0 = 0, n = 0;
  {
    std::lock_guard<std::mutex> lk(sh_.m);
    if (!sh_.next_block(h.want, b0, n)) {
      h.parked = true;
      return;
    }
  }
  h.parked = false;
  h.b0 = b0;
  h.n = n;
  Out a;
  a.i64(job_).i64(b0).i64(n);
  send(a.bytes(), w, kAssign);
  if (n == 0) peers_[static_cast<std::size_t>(w)].at_work = false;
}

// Reads the records of a kResult or kPartial message of worker w.
void TrialCoordinator::take_records(In& in, int w, bool partial) {
  const std::int64_t b0 = in.i64(), n = in.i64();
  std::vector<std::int64_t> which;
  for (std::int64_t i = 0; i < n; ++i)
    if (!partial || in.i64() != 0) which.push_back(i);
  if (n < 0 || in.left() != which.size() * rb_)
    throw std::runtime_error("MPI: malformed result from rank " + std::to_string(w));
  for (std::size_t k = 0; k < which.size(); ++k) sh_.store(b0 + which[k], in.here() + k * rb_);
  held_[static_cast<std::size_t>(w)].n = 0;
  sh_.cv.notify_all();
}

// Rank 0's main thread in a trial run: computes blocks of its own (and those
// of a lost rank) and adds every record whose turn has come, in trial order.
class LocalTrials {
 public:
  LocalTrials(const TrialContext& ctx, std::int64_t block, int threads, const std::atomic<bool>* stop,
              engine::OrderedReduction& reduce, TrialState& sh)
      : ctx_(ctx),
        threads_(threads),
        stop_(stop),
        reduce_(reduce),
        sh_(sh),
        mine_(static_cast<std::size_t>(block)),
        slots_(mine_.size()),
        failures_(mine_.size()),
        block_(block) {}

  void compute();
  bool add_next(std::unique_lock<std::mutex>& lk);

  bool stopped = false;  // the run stopped (the stop flag, or a trial of rank 0 saw it)
  std::string error;     // a trial of rank 0 failed

 private:
  void run_here(std::unique_lock<std::mutex>& lk, std::int64_t b0, std::int64_t n);

  const TrialContext& ctx_;
  const int threads_;
  const std::atomic<bool>* const stop_;
  engine::OrderedReduction& reduce_;
  TrialState& sh_;
  std::vector<std::unique_ptr<analysis::TrialRecord>> mine_;
  std::vector<analysis::TrialRecord*> slots_;
  std::vector<std::string> failures_;
  const std::int64_t block_;
};

// Until every trial the run ends with is added, the run stops or fails.
void LocalTrials::compute() {
  std::unique_lock<std::mutex> lk(sh_.m);
  while (sh_.next_expected < sh_.end()) {
    // 1. Add every record whose turn has come, in trial order.
    if (add_next(lk)) continue;
    if (stopped || !error.empty()) break;
    if (!sh_.error.empty()) {
      error = sh_.error;
      break;
    }
    if (stop_ && stop_->load()) {
      stopped = true;
      break;
    }
    // 2. Otherwise run a block of a lost rank here, or one of the run, or wait for the other ranks.
    if (!sh_.refill.empty()) {
      const auto [b0, n] = sh_.refill.back();
      sh_.refill.pop_back();
      run_here(lk, b0, n);
      continue;
    }
    std::int64_t b0 = 0, n = 0;
    if (sh_.next_block(block_, b0, n) && n > 0) {
      run_here(lk, b0, n);
      continue;
    }
    sh_.cv.wait_for(lk, std::chrono::milliseconds(20));
  }
}

// Adds the record of next_expected if it is there: false when it is not (or
// the run ends with it). Under lk.
bool LocalTrials::add_next(std::unique_lock<std::mutex>& lk) {
  auto it = sh_.pending.begin();
  if (it == sh_.pending.end() || it->first != sh_.next_expected) return false;
  Slot slot = std::move(it->second);
  sh_.pending.erase(it);
  lk.unlock();
  engine::OrderedReduction::Outcome outcome = engine::OrderedReduction::Outcome::added;
  try {
    outcome = reduce_.add(*slot.rec, slot.failure);
  } catch (const std::exception& e) {  // a trial of rank 0 failed
    error = e.what();
  }
  lk.lock();
  if (!error.empty()) return false;
  if (outcome == engine::OrderedReduction::Outcome::stopped) {
    stopped = true;  // a trial of rank 0 saw the stop flag
    return false;
  }
  sh_.pool.push_back(std::move(slot.rec));
  ++sh_.next_expected;
  return true;
}

// Runs block [b0, b0 + n) here and leaves its records in pending. Under lk.
void LocalTrials::run_here(std::unique_lock<std::mutex>& lk, std::int64_t b0, std::int64_t n) {
  for (std::int64_t i = 0; i < n; ++i) {
    mine_[static_cast<std::size_t>(i)] = sh_.take();
    slots_[static_cast<std::size_t>(i)] = mine_[static_cast<std::size_t>(i)].get();
  }
  lk.unlock();
  engine::run_block(ctx_, reduce_.first_trial() + b0, n, slots_.data(), failures_.data(), threads_, stop_);
  lk.lock();
  for (std::int64_t i = 0; i < n; ++i)
    sh_.pending[b0 + i] =
        Slot{std::move(mine_[static_cast<std::size_t>(i)]), std::move(failures_[static_cast<std::size_t>(i)])};
}

// Rank 0's side of a run: a coordinator thread does all MPI (requests,
// results) while this thread computes blocks of its own and adds every record
// whose turn has come, in trial order.
class MpiScheduler final : public engine::Scheduler {
 public:
  void run(const TrialContext& ctx, int threads_requested, const std::atomic<bool>* stop,
           engine::OrderedReduction& reduce) const override;
  [[nodiscard]] std::string where() const override { return " on " + std::to_string(g_world.size) + " ranks"; }
};

void MpiScheduler::run(const TrialContext& ctx, int threads_requested, const std::atomic<bool>* stop,
                       engine::OrderedReduction& reduce) const {
  const Scenario& s = ctx.scenario;
  const std::int64_t first = reduce.first_trial();
  const std::int64_t count = reduce.count();
  const int threads = engine::resolve_threads(threads_requested);
  const std::size_t rb = record_bytes(ctx.layout);
  const std::int64_t block = block_for(threads, rb);
  const std::int64_t job = open_run();

  Out jm;
  jm.i64(job).i64(first).i64(count).i64(threads_requested).i64(heartbeat_ms()).str(s.resolved_yaml).str(s.source_file);
  for (int w = 1; w < g_world.size; ++w) send(jm.bytes(), w, kJob);

  const auto shared = std::make_shared<TrialState>(ctx.layout);
  TrialState& sh = *shared;
  sh.count = count;
  // Memory bound of the reorder buffer: kWindowBytes, but room for 4 blocks per rank.
  sh.window = std::max<std::int64_t>(static_cast<std::int64_t>(kWindowBytes / std::max<std::size_t>(rb, 1)),
                                     4 * block * g_world.size);
  CoordinatorThread coordinator(std::make_unique<TrialCoordinator>(shared, job, rb, stop));
  LocalTrials here(ctx, block, threads, stop, reduce, sh);
  here.compute();

  if (!here.stopped && here.error.empty() && stop && stop->load()) here.stopped = true;
  if (!here.error.empty()) {
    coordinator.join(true);
    throw std::runtime_error(here.error);
  }
  coordinator.join(false);  // stopped: the coordinator gathers the other ranks' finished trials, then returns
  if (!sh.error.empty() && !here.stopped) throw std::runtime_error(sh.error);
  if (here.stopped) {
    // Every trial finished on any rank that continues the run in order.
    std::unique_lock<std::mutex> lk(sh.m);
    here.stopped = false;
    while (here.add_next(lk)) {
    }
    if (!here.error.empty()) throw std::runtime_error(here.error);
    return;  // incomplete: the run stopped (dirty: workers may still be mid-block)
  }
  if (!sh.lost.empty()) {
    reduce.end_early(sh.lost);  // the lost rank stays dirty: the job is aborted at the end
    return;
  }
  g_world.dirty = false;
}

const MpiScheduler g_scheduler;

}  // namespace

const engine::Scheduler* scheduler() { return g_world.size > 1 && g_world.rank == 0 ? &g_scheduler : nullptr; }

}  // namespace navmc::mpi
