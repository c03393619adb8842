// Rank 0's side of a distributed run (moved from distributed.cpp as it was):
// its stop handler, the coordinators of a trial run and of a task run, and
// the two schedulers.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/ensemble.hpp"
#include "engine/tasks.hpp"
#include "engine/trial.hpp"
#include "mpi/distributed.hpp"
#include "mpi/process.hpp"
#include "mpi/record_codec.hpp"
#include "mpi/transport.hpp"

namespace navmc::mpi {
namespace {

using engine::Scenario;
using engine::TrialContext;

constexpr std::size_t kWindowBytes = std::size_t{256} << 20;  // rank 0's buffer of early records [bytes]
// After a stop, how long rank 0 waits for the other ranks' finished work
// before writing. Open MPI kills a rank 1 s after its SIGTERM by default
// (odls_base_sigkill_timeout); the ranks answer within milliseconds.
constexpr std::chrono::milliseconds kDrain{300};

// The line rank 0's signal handler writes (write(2) is async-signal-safe):
// mpirun may stop relaying a rank's output soon after it is stopped.
constexpr char kStoppingLine[] =
    "navmc: stop signal under MPI: gathering the work finished on every rank\n";

// ------------------------------------------------------------------ signals

volatile std::sig_atomic_t g_stopping_written = 0;

// Rank 0's handler under MPI. Open MPI stops a job (Ctrl-C on mpirun,
// scancel, a Slurm time limit, a dead rank) by SIGTERM to every rank, SIGKILL
// odls_base_sigkill_timeout (1 s) later: the handler only raises the flag; the
// run then gathers and writes what is finished within kDrain plus the write.
extern "C" void on_stop_signal(int) {
  stop_flag().store(true);  // lock-free atomic: safe in a handler
  if (!g_stopping_written) {
    g_stopping_written = 1;
    const ssize_t ignored = ::write(STDERR_FILENO, kStoppingLine, sizeof kStoppingLine - 1);
    (void)ignored;
  }
}

void arm_stop_handler() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

// ------------------------------------------------------------------ rank 0

// What rank 0's coordinator knows of each worker during a run.
struct Peer {
  Clock::time_point heard;           // last message
  std::int64_t done = 0;             // trials or tasks it reported (heartbeat)
  std::int64_t b0 = 0, n = 0;        // the block it holds (n = 0: none)
  std::int64_t want = 0;             // block size it asked for
  std::int64_t task = -1;            // the task it runs (-1: none)
  bool parked = false, finished = false, lost = false;
};

// The lost-rank message for worker w, silent for `silent` seconds.
std::string lost_message(int w, double silent, const Peer& p, const char* unit) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "MPI rank %d on %s sent nothing for %.0f s (--rank-timeout %g s) after %lld %s: declared lost; "
                "keeping what the other ranks finished",
                w, host_of(w).c_str(), silent, g_world.rank_timeout, static_cast<long long>(p.done), unit);
  return buf;
}

// The first worker silent beyond the rank timeout among `peers` still at work, or 0.
int silent_peer(const std::vector<Peer>& peers, bool (*at_work)(const Peer&), double& silent) {
  const auto now = Clock::now();
  for (std::size_t w = 1; w < peers.size(); ++w) {
    if (peers[w].lost || !at_work(peers[w])) continue;
    silent = std::chrono::duration<double>(now - peers[w].heard).count();
    if (silent > g_world.rank_timeout) return static_cast<int>(w);
  }
  return 0;
}

// Tells worker w to stop job `job` and send what it finished; false when the
// send fails (a dead rank: nothing to gather from it).
bool send_stop(int w, std::int64_t job) {
  try {
    Out s;
    s.i64(job);
    send(s.bytes(), w, kStop);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// A finished trial waiting for its turn (relative trial index -> record).
struct Slot {
  std::unique_ptr<analysis::TrialRecord> rec;
  std::string failure;  // an exception of a trial run on rank 0
};

// State shared by rank 0's main thread (computes, accumulates) and its
// coordinator thread (all MPI during the run).
struct Shared {
  explicit Shared(const analysis::EnsembleLayout& l) : layout(l) {}
  const analysis::EnsembleLayout& layout;
  std::mutex m;
  std::condition_variable cv;
  std::int64_t count = 0;          // trials of the run
  std::int64_t window = 0;         // blocks start before next_expected + window
  std::int64_t next_b0 = 0;        // first trial not yet handed out
  std::int64_t next_expected = 0;  // next trial to add to the statistics
  bool no_more = false;            // a rank was lost: nothing new is handed out
  std::vector<std::pair<std::int64_t, std::int64_t>> refill;  // blocks of a lost rank, for rank 0
  std::map<std::int64_t, Slot> pending;
  std::vector<std::unique_ptr<analysis::TrialRecord>> pool;  // reusable records
  std::string error;               // first failure (ends the run)
  std::string lost;                // a rank was lost (the run ends with what is handed out)
  std::atomic<bool> abort{false};  // main thread gives up: coordinator returns
  std::atomic<bool> done{false};   // the coordinator has returned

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

// Rank 0's coordinator: answers requests, receives results, watches the
// heartbeats, until every worker has been told that no block is left (or is
// lost), the run is stopped (it then gathers the finished trials of every
// rank) or abandoned.
void coordinate(const std::shared_ptr<Shared>& shared, std::int64_t job, std::size_t rb,
                const std::atomic<bool>* stop) {
  Shared& sh = *shared;
  struct Done {
    std::atomic<bool>& flag;
    ~Done() { flag.store(true); }
  } done{sh.done};
  const int size = g_world.size;
  std::vector<Peer> peers(static_cast<std::size_t>(size));
  for (auto& p : peers) p.heard = Clock::now();
  int settled = 0;  // workers finished or lost
  auto try_assign = [&](int w) {
    Peer& p = peers[static_cast<std::size_t>(w)];
    std::int64_t b0 = 0, n = 0;
    {
      std::lock_guard<std::mutex> lk(sh.m);
      if (!sh.next_block(p.want, b0, n)) {
        p.parked = true;
        return;
      }
    }
    p.parked = false;
    p.b0 = b0;
    p.n = n;
    Out a;
    a.i64(job).i64(b0).i64(n);
    send(a.bytes(), w, kAssign);
    if (n == 0) {
      p.finished = true;
      ++settled;
    }
  };
  // Reads the records of a kResult or kPartial message.
  auto take_records = [&](In& in, int w, bool partial) {
    const std::int64_t b0 = in.i64(), n = in.i64();
    std::vector<std::int64_t> which;
    for (std::int64_t i = 0; i < n; ++i)
      if (!partial || in.i64() != 0) which.push_back(i);
    if (n < 0 || in.left() != which.size() * rb)
      throw std::runtime_error("MPI: malformed result from rank " + std::to_string(w));
    for (std::size_t k = 0; k < which.size(); ++k) sh.store(b0 + which[k], in.here() + k * rb);
    peers[static_cast<std::size_t>(w)].n = 0;
    sh.cv.notify_all();
  };
  std::vector<std::byte> msg;
  try {
    int pause_us = 20;
    while (settled < size - 1) {
      if (sh.abort.load()) return;
      if (stop && stop->load()) {
        // Stopped: every worker still at work sends what it finished.
        std::vector<char> awaiting(static_cast<std::size_t>(size), 0);
        int left = 0;
        for (int w = 1; w < size; ++w) {
          const Peer& p = peers[static_cast<std::size_t>(w)];
          if (p.finished || p.lost || !send_stop(w, job)) continue;
          awaiting[static_cast<std::size_t>(w)] = 1;
          ++left;
        }
        const auto deadline = Clock::now() + kDrain;
        while (left > 0 && Clock::now() < deadline) {
          Envelope st;
          if (!try_receive(kAnySource, kAnyTag, msg, st)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
          }
          const int w = st.source;
          In in(msg);
          if (in.i64() != job || !awaiting[static_cast<std::size_t>(w)]) continue;
          if (st.tag == kResult) take_records(in, w, false);
          if (st.tag == kPartial || st.tag == kError) {
            if (st.tag == kPartial) take_records(in, w, true);
            awaiting[static_cast<std::size_t>(w)] = 0;
            --left;
          }
        }
        g_world.stop_answered = left == 0;
        return;
      }
      double silent = 0.0;
      if (const int w = silent_peer(peers, [](const Peer& p) { return !p.finished; }, silent)) {
        Peer& p = peers[static_cast<std::size_t>(w)];
        p.lost = true;
        ++settled;
        const std::string line = lost_message(w, silent, p, "trials");
        report_now(line);
        std::lock_guard<std::mutex> lk(sh.m);
        sh.no_more = true;
        if (p.n > 0) sh.refill.emplace_back(p.b0, p.n);
        if (sh.lost.empty()) sh.lost = line;
        sh.cv.notify_all();
        continue;
      }
      Envelope st;
      if (!try_receive(kAnySource, kAnyTag, msg, st)) {
        for (int w = 1; w < size; ++w)
          if (peers[static_cast<std::size_t>(w)].parked && !peers[static_cast<std::size_t>(w)].lost) try_assign(w);
        std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
        pause_us = std::min(2 * pause_us, 1000);
        continue;
      }
      pause_us = 20;
      const int w = st.source;
      Peer& p = peers[static_cast<std::size_t>(w)];
      In in(msg);
      const std::int64_t msg_job = in.i64();
      if (p.lost) continue;  // a lost rank that woke up: its work is already redone
      p.heard = Clock::now();
      if (st.tag == kHeartbeat) {
        if (msg_job == job) p.done = in.i64();
        continue;  // a heartbeat of an earlier job is stale
      }
      if (st.tag == kError) {
        const std::string text = in.str();
        std::lock_guard<std::mutex> lk(sh.m);
        sh.error = text + " (MPI rank " + std::to_string(w) + " on " + host_of(w) + ")";
        sh.cv.notify_all();
        return;
      }
      if (msg_job != job) throw std::runtime_error("MPI: message of another job from rank " + std::to_string(w));
      if (st.tag == kRequest) {
        // A window of at least two blocks per rank keeps every rank busy.
        const std::int64_t asked = in.i64();
        p.want = std::max<std::int64_t>(1, std::min(asked, sh.window / (2 * size)));
        try_assign(w);
      } else if (st.tag == kResult) {
        take_records(in, w, false);
        try_assign(w);
      } else {
        throw std::runtime_error("MPI: unexpected message " + std::to_string(st.tag) + " from rank " +
                                 std::to_string(w));
      }
    }
  } catch (const MpiFailure& e) {
    // Communication failed (a rank died?): keep what is finished, as for a
    // lost rank, with every block still out run on rank 0.
    const std::string line = std::string(e.what()) + " (a rank died?): keeping what the ranks finished";
    report_now(line);
    std::lock_guard<std::mutex> lk(sh.m);
    sh.no_more = true;
    for (const Peer& p : peers)
      if (p.n > 0 && !p.lost) sh.refill.emplace_back(p.b0, p.n);
    if (sh.lost.empty()) sh.lost = line;
    sh.cv.notify_all();
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lk(sh.m);
    if (sh.error.empty()) sh.error = e.what();
    sh.cv.notify_all();
  }
}

// Joins a coordinator thread on every way out. Abandoned (the run failed or
// stopped), the coordinator returns within kDrain, unless it is inside an MPI
// receive that never completes (a rank died in the middle of sending a
// message): after kDrain + 1 s it is left behind (detached; the process then
// leaves without touching MPI again), so that the finished work is written.
template <class S>
struct Joiner {
  std::shared_ptr<S> sh;
  std::thread& t;
  Joiner(std::shared_ptr<S> s, std::thread& th) : sh(std::move(s)), t(th) {}
  Joiner(const Joiner&) = delete;
  Joiner& operator=(const Joiner&) = delete;
  ~Joiner() { join(true); }
  void join(bool abandon) {
    if (!t.joinable()) return;
    if (abandon) sh->abort.store(true);
    if (!abandon && !(g_hooks.stop && stop_flag().load())) {
      t.join();
      return;
    }
    const auto until = Clock::now() + kDrain + std::chrono::seconds(1);
    while (!sh->done.load() && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (sh->done.load()) {
      t.join();
    } else {
      g_world.coordinator_stuck = true;
      t.detach();  // owns its state (shared_ptr); blocked in MPI until the process ends
    }
  }
};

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
  const analysis::EnsembleLayout& layout = ctx.layout;
  const std::int64_t first = reduce.first_trial();
  const std::int64_t count = reduce.count();
  const int threads = engine::resolve_threads(threads_requested);
  const std::size_t rb = record_bytes(layout);
  const std::int64_t block = block_for(threads, rb);
  const std::int64_t job = ++g_world.last_job;
  g_world.dirty = true;  // until this run ends cleanly
  arm_stop_handler();

  Out jm;
  jm.i64(job).i64(first).i64(count).i64(threads_requested).i64(heartbeat_ms()).str(s.resolved_yaml).str(s.source_file);
  for (int w = 1; w < g_world.size; ++w) send(jm.bytes(), w, kJob);

  const auto shared = std::make_shared<Shared>(layout);
  Shared& sh = *shared;
  sh.count = count;
  // Memory bound of the reorder buffer: kWindowBytes, but room for 4 blocks per rank.
  sh.window = std::max<std::int64_t>(static_cast<std::int64_t>(kWindowBytes / std::max<std::size_t>(rb, 1)),
                                     4 * block * g_world.size);
  std::thread coordinator(coordinate, shared, job, rb, stop);
  Joiner<Shared> joiner(shared, coordinator);

  std::vector<std::unique_ptr<analysis::TrialRecord>> mine(static_cast<std::size_t>(block));
  std::vector<analysis::TrialRecord*> slots(mine.size());
  std::vector<std::string> failures(mine.size());
  bool stopped = false;
  std::string error;
  // Adds the record of next_expected if it is there: false when it is not (or
  // the run ends with it). Under lk.
  auto add_next = [&](std::unique_lock<std::mutex>& lk) {
    auto it = sh.pending.begin();
    if (it == sh.pending.end() || it->first != sh.next_expected) return false;
    Slot slot = std::move(it->second);
    sh.pending.erase(it);
    lk.unlock();
    engine::OrderedReduction::Outcome outcome = engine::OrderedReduction::Outcome::added;
    try {
      outcome = reduce.add(*slot.rec, slot.failure);
    } catch (const std::exception& e) {  // a trial of rank 0 failed
      error = e.what();
    }
    lk.lock();
    if (!error.empty()) return false;
    if (outcome == engine::OrderedReduction::Outcome::stopped) {
      stopped = true;  // a trial of rank 0 saw the stop flag
      return false;
    }
    sh.pool.push_back(std::move(slot.rec));
    ++sh.next_expected;
    return true;
  };
  // Runs block [b0, b0 + n) here and leaves its records in pending. Under lk.
  auto run_here = [&](std::unique_lock<std::mutex>& lk, std::int64_t b0, std::int64_t n) {
    for (std::int64_t i = 0; i < n; ++i) {
      mine[static_cast<std::size_t>(i)] = sh.take();
      slots[static_cast<std::size_t>(i)] = mine[static_cast<std::size_t>(i)].get();
    }
    lk.unlock();
    engine::run_block(ctx, first + b0, n, slots.data(), failures.data(), threads, stop);
    lk.lock();
    for (std::int64_t i = 0; i < n; ++i)
      sh.pending[b0 + i] =
          Slot{std::move(mine[static_cast<std::size_t>(i)]), std::move(failures[static_cast<std::size_t>(i)])};
  };
  {
    std::unique_lock<std::mutex> lk(sh.m);
    while (sh.next_expected < sh.end()) {
      // 1. Add every record whose turn has come, in trial order.
      if (add_next(lk)) continue;
      if (stopped || !error.empty()) break;
      if (!sh.error.empty()) {
        error = sh.error;
        break;
      }
      if (stop && stop->load()) {
        stopped = true;
        break;
      }
      // 2. Otherwise run a block of a lost rank here, or one of the run, or wait for the other ranks.
      if (!sh.refill.empty()) {
        const auto [b0, n] = sh.refill.back();
        sh.refill.pop_back();
        run_here(lk, b0, n);
        continue;
      }
      std::int64_t b0 = 0, n = 0;
      if (sh.next_block(block, b0, n) && n > 0) {
        run_here(lk, b0, n);
        continue;
      }
      sh.cv.wait_for(lk, std::chrono::milliseconds(20));
    }
  }
  if (!stopped && error.empty() && stop && stop->load()) stopped = true;
  if (!error.empty()) {
    joiner.join(true);
    throw std::runtime_error(error);
  }
  joiner.join(false);  // stopped: the coordinator gathers the other ranks' finished trials, then returns
  if (!sh.error.empty() && !stopped) throw std::runtime_error(sh.error);
  if (stopped) {
    // Every trial finished on any rank that continues the run in order.
    std::unique_lock<std::mutex> lk(sh.m);
    stopped = false;
    while (add_next(lk)) {
    }
    if (!error.empty()) throw std::runtime_error(error);
    return;  // incomplete: the run stopped (dirty: workers may still be mid-block)
  }
  if (!sh.lost.empty()) {
    reduce.end_early(sh.lost);  // the lost rank stays dirty: the job is aborted at the end
    return;
  }
  g_world.dirty = false;
}

const MpiScheduler g_scheduler;

// ------------------------------------------------------------------ tasks

struct TaskShared {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::string> payloads;
  std::size_t next = 0;        // first task not yet handed out
  bool no_more = false;        // a rank was lost, or the run stops: nothing new is handed out
  std::deque<std::pair<std::size_t, std::string>> results;  // finished, not yet delivered
  std::string error, lost;
  std::atomic<bool> abort{false};     // main thread gives up: coordinator returns
  std::atomic<bool> halt{false};      // on_result asked to stop
  std::atomic<bool> coordinating{true};
  std::atomic<bool> done{false};      // the coordinator has returned

  bool take(std::size_t& i) {  // under m
    if (no_more || next >= payloads.size()) return false;
    i = next++;
    return true;
  }
};

// Rank 0's coordinator of a task run: hands tasks out one at a time, receives
// their results and watches the heartbeats.
void coordinate_tasks(const std::shared_ptr<TaskShared>& shared, std::int64_t job, const std::atomic<bool>* stop) {
  TaskShared& sh = *shared;
  const int size = g_world.size;
  std::vector<Peer> peers(static_cast<std::size_t>(size));
  for (auto& p : peers) p.heard = Clock::now();
  auto assign = [&](int w) {
    Peer& p = peers[static_cast<std::size_t>(w)];
    std::size_t i = 0;
    bool got = false;
    {
      std::lock_guard<std::mutex> lk(sh.m);
      got = sh.take(i);
    }
    p.task = got ? static_cast<std::int64_t>(i) : -1;
    if (!got) return;
    p.heard = Clock::now();
    Out t;
    t.i64(job).i64(static_cast<std::int64_t>(i)).i64(heartbeat_ms()).str(sh.payloads[i]);
    send(t.bytes(), w, kTask);
  };
  auto busy = [&] {
    for (int w = 1; w < size; ++w)
      if (peers[static_cast<std::size_t>(w)].task >= 0 && !peers[static_cast<std::size_t>(w)].lost) return true;
    return false;
  };
  // Receives a kTaskResult of worker w.
  auto take_result = [&](In& in, int w) {
    const std::int64_t index = in.i64();
    const bool finished = in.i64() != 0;
    std::string bytes = in.str();
    peers[static_cast<std::size_t>(w)].task = -1;
    if (!finished) return;
    std::lock_guard<std::mutex> lk(sh.m);
    sh.results.emplace_back(static_cast<std::size_t>(index), std::move(bytes));
    sh.cv.notify_all();
  };
  std::vector<std::byte> msg;
  try {
    for (int w = 1; w < size; ++w) assign(w);
    while (busy()) {
      if (sh.abort.load()) break;
      if ((stop && stop->load()) || sh.halt.load()) {
        {
          std::lock_guard<std::mutex> lk(sh.m);
          sh.no_more = true;
        }
        for (int w = 1; w < size; ++w) {
          Peer& p = peers[static_cast<std::size_t>(w)];
          if (p.task >= 0 && !p.lost && !send_stop(w, job)) p.task = -1;
        }
        const auto deadline = Clock::now() + kDrain;
        while (busy() && Clock::now() < deadline) {
          Envelope st;
          if (!try_receive(kAnySource, kAnyTag, msg, st)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
          }
          In in(msg);
          if (in.i64() != job) continue;
          if (st.tag == kTaskResult) take_result(in, st.source);
          if (st.tag == kError) peers[static_cast<std::size_t>(st.source)].task = -1;
        }
        g_world.stop_answered = !busy();
        break;
      }
      double silent = 0.0;
      if (const int w = silent_peer(peers, [](const Peer& p) { return p.task >= 0; }, silent)) {
        Peer& p = peers[static_cast<std::size_t>(w)];
        p.lost = true;
        const std::string line = lost_message(w, silent, p, "points");
        report_now(line);
        std::lock_guard<std::mutex> lk(sh.m);
        sh.no_more = true;
        if (sh.lost.empty()) sh.lost = line;
        sh.cv.notify_all();
        continue;
      }
      Envelope st;
      if (!try_receive(kAnySource, kAnyTag, msg, st)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      const int w = st.source;
      Peer& p = peers[static_cast<std::size_t>(w)];
      In in(msg);
      const std::int64_t msg_job = in.i64();
      if (p.lost || msg_job != job) continue;  // a lost rank that woke up, or a stale heartbeat
      p.heard = Clock::now();
      if (st.tag == kHeartbeat) {
        p.done = in.i64();
      } else if (st.tag == kError) {
        const std::string text = in.str();
        std::lock_guard<std::mutex> lk(sh.m);
        sh.error = text + " (MPI rank " + std::to_string(w) + " on " + host_of(w) + ")";
        sh.no_more = true;
        sh.cv.notify_all();
        break;
      } else if (st.tag == kTaskResult) {
        take_result(in, w);
        assign(w);
      } else {
        throw std::runtime_error("MPI: unexpected message " + std::to_string(st.tag) + " from rank " +
                                 std::to_string(w));
      }
    }
  } catch (const MpiFailure& e) {  // a rank died? the points finished are kept
    const std::string line = std::string(e.what()) + " (a rank died?): keeping the points the ranks finished";
    report_now(line);
    std::lock_guard<std::mutex> lk(sh.m);
    if (sh.lost.empty()) sh.lost = line;
    sh.no_more = true;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lk(sh.m);
    if (sh.error.empty()) sh.error = e.what();
    sh.no_more = true;
  }
  sh.coordinating.store(false);
  sh.cv.notify_all();
  sh.done.store(true);
}

class MpiTaskScheduler final : public engine::TaskScheduler {
 public:
  void run(std::size_t count, const std::function<std::string(std::size_t)>& payload,
           const std::function<std::string(std::size_t)>& local,
           const std::function<bool(std::size_t, std::string&&)>& on_result,
           const std::atomic<bool>* stop) const override;
  [[nodiscard]] int processes() const override { return g_world.size; }
};

void MpiTaskScheduler::run(std::size_t count, const std::function<std::string(std::size_t)>& payload,
                           const std::function<std::string(std::size_t)>& local,
                           const std::function<bool(std::size_t, std::string&&)>& on_result,
                           const std::atomic<bool>* stop) const {
  const std::int64_t job = ++g_world.last_job;
  g_world.dirty = true;  // until this run ends cleanly
  arm_stop_handler();
  const auto shared = std::make_shared<TaskShared>();
  TaskShared& sh = *shared;
  for (std::size_t i = 0; i < count; ++i) sh.payloads.push_back(payload(i));
  std::thread coordinator(coordinate_tasks, shared, job, stop);
  Joiner<TaskShared> joiner(shared, coordinator);
  // Delivers the results that arrived, on this thread. Under lk.
  auto deliver = [&](std::unique_lock<std::mutex>& lk) {
    while (!sh.results.empty()) {
      auto r = std::move(sh.results.front());
      sh.results.pop_front();
      lk.unlock();
      if (!on_result(r.first, std::move(r.second))) sh.halt.store(true);
      lk.lock();
    }
  };
  bool stopped = false;
  {
    std::unique_lock<std::mutex> lk(sh.m);
    for (;;) {
      deliver(lk);
      if (!sh.error.empty()) break;
      if ((stop && stop->load()) || sh.halt.load()) {
        stopped = true;
        break;
      }
      std::size_t i = 0;
      if (sh.take(i)) {
        lk.unlock();
        std::string bytes = local(i);
        lk.lock();
        if (!bytes.empty()) sh.results.emplace_back(i, std::move(bytes));
        continue;
      }
      if (!sh.coordinating.load()) break;
      sh.cv.wait_for(lk, std::chrono::milliseconds(20));
    }
  }
  const bool failed = !sh.error.empty() && !stopped;
  joiner.join(failed);  // stopped: the coordinator gathers what the other ranks finished
  {
    std::unique_lock<std::mutex> lk(sh.m);
    deliver(lk);
  }
  if (!sh.error.empty()) throw std::runtime_error(sh.error);
  if (!sh.lost.empty()) throw std::runtime_error(sh.lost);
  if (!stopped) g_world.dirty = false;
}

const MpiTaskScheduler g_task_scheduler;

}  // namespace

const engine::Scheduler* scheduler() { return g_world.size > 1 && g_world.rank == 0 ? &g_scheduler : nullptr; }

const engine::TaskScheduler* task_scheduler() {
  return g_world.size > 1 && g_world.rank == 0 ? &g_task_scheduler : nullptr;
}

}  // namespace navmc::mpi
