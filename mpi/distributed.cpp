// See distributed.hpp for the protocol. Messages (tag: payload, int64 words
// then length-prefixed strings):
//   kJob      0 -> w  job id, first trial, trial count, threads, resolved scenario YAML, scenario file
//   kRequest  w -> 0  job id, block size wanted (sent once after loading the job)
//   kAssign   0 -> w  job id, block start (relative to the first trial), block length (0: no more)
//   kResult   w -> 0  job id, block start, block length, the encoded records; asks for the next block
//   kError    w -> 0  job id, message (the rank then waits for the next job or the end)
//   kQuit     0 -> w  exit status
// Threads: only the main thread of a worker calls MPI; on rank 0 the main
// thread calls MPI outside a run and one coordinator thread during it, never
// both at once (MPI_THREAD_SERIALIZED).
#include "mpi/distributed.hpp"

#include <mpi.h>
#include <dirent.h>
#include <omp.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "analysis/io/temp_file.hpp"
#include "engine/trial.hpp"
#include "mpi/record_codec.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::mpi {
namespace {

using engine::Scenario;
using engine::TrialContext;

enum Tag : int { kJob = 101, kRequest, kAssign, kResult, kError, kQuit };

constexpr std::size_t kBlockBytes = std::size_t{256} << 20;   // largest block message [bytes]
constexpr std::size_t kWindowBytes = std::size_t{256} << 20;  // rank 0's buffer of early records [bytes]
// The stop line as rank 0's signal handler writes it (write(2) is
// async-signal-safe), and its message without prefix and newline.
constexpr char kStoppedLine[] =
    "navmc: error: MPI job stopped by a signal (a rank failed, or the job was interrupted or cancelled): "
    "the trials of this run are discarded and nothing is written\n";
constexpr std::string_view kStoppedPrefix = "navmc: error: ";
constexpr std::string_view kStopped(kStoppedLine + kStoppedPrefix.size(), sizeof kStoppedLine - 1 - kStoppedPrefix.size() - 1);

struct World {
  int rank = 0;
  int size = 1;
  bool dirty = false;       // a distributed run ended abnormally: workers may be mid-block
  std::int64_t last_job = 0;
};
World g_world;
ProcessHooks g_hooks;

std::atomic<bool>& stop_flag() { return *g_hooks.stop; }

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(text, static_cast<std::size_t>(len)));
}

// Control messages: int64 words and strings in a byte buffer.
class Out {
 public:
  Out& i64(std::int64_t v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    b_.insert(b_.end(), p, p + sizeof v);
    return *this;
  }
  Out& str(const std::string& s) {
    i64(static_cast<std::int64_t>(s.size()));
    const auto* p = reinterpret_cast<const std::byte*>(s.data());
    b_.insert(b_.end(), p, p + s.size());
    return *this;
  }
  std::vector<std::byte>& bytes() { return b_; }

 private:
  std::vector<std::byte> b_;
};

class In {
 public:
  explicit In(const std::vector<std::byte>& b) : b_(b) {}
  std::int64_t i64() {
    need(sizeof(std::int64_t));
    std::int64_t v = 0;
    std::memcpy(&v, b_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string str() {
    const std::int64_t n = i64();
    if (n < 0) throw std::runtime_error("MPI: malformed message (negative string length)");
    need(static_cast<std::size_t>(n));
    std::string s(reinterpret_cast<const char*>(b_.data() + pos_), static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  const std::byte* here() const { return b_.data() + pos_; }
  std::size_t left() const { return b_.size() - pos_; }

 private:
  void need(std::size_t n) const {
    if (b_.size() - pos_ < n) throw std::runtime_error("MPI: malformed message (truncated)");
  }
  const std::vector<std::byte>& b_;
  std::size_t pos_ = 0;
};

void send(std::vector<std::byte>& b, int dest, int tag) {
  if (b.size() > static_cast<std::size_t>(INT32_MAX)) throw std::runtime_error("MPI: message beyond 2 GiB");
  check(MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
}

// Receives the message a probe found.
std::vector<std::byte> receive(const MPI_Status& probed) {
  int n = 0;
  check(MPI_Get_count(&probed, MPI_BYTE, &n), "MPI_Get_count");
  std::vector<std::byte> b(static_cast<std::size_t>(n));
  check(MPI_Recv(b.data(), n, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return b;
}

// Polls for a message (Open MPI's blocking receive spins a core; a waiting rank
// should not take one from the OpenMP threads). False when `stop` is set first.
bool wait_message(int source, MPI_Status& st, const std::atomic<bool>* stop) {
  int pause_us = 20;
  for (;;) {
    int flag = 0;
    check(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (flag) return true;
    if (stop && stop->load()) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
    pause_us = std::min(2 * pause_us, 2000);
  }
}

// Trials per block: 4 per thread (as the single-process runner), at most kBlockBytes.
std::int64_t block_for(int threads, std::size_t rec_bytes) {
  const auto by_bytes = static_cast<std::int64_t>(kBlockBytes / std::max<std::size_t>(rec_bytes, 1));
  return std::max<std::int64_t>(1, std::min<std::int64_t>(4 * std::max(threads, 1), by_bytes));
}

// The truth a worker needs is regenerated from the scenario (deterministic) and
// kept while consecutive jobs share it (truth_key, scenario.hpp).

// Rank 0's temporary files, removed by the signal handler itself. When Open MPI
// stops a job (a dead rank, Ctrl-C on mpirun, scancel) rank 0 gets SIGTERM and
// may be gone a moment later (SIGKILL after a second; sooner when mpirun exits
// and the rank loses its daemon), too soon to rely on unwinding. The files are
// found as this process's open files ending in analysis::io::temp_suffix(),
// the one naming of every temporary navmc writes (analysis/io/temp_file.hpp).
constexpr int kMaxTemps = 8;
char g_temps[kMaxTemps][4096];
volatile std::sig_atomic_t g_temp_count = 0;

volatile std::sig_atomic_t g_stop_reported = 0;

extern "C" void on_stop_signal(int) {
  stop_flag().store(true);  // lock-free atomic: safe in a handler
  for (int i = 0; i < g_temp_count; ++i) ::unlink(g_temps[i]);  // async-signal-safe
  // The error line now, not after unwinding: mpirun relays a rank's output
  // only while it is still up, and it may kill this rank a moment later.
  if (!g_stop_reported) {
    g_stop_reported = 1;
    const ssize_t ignored = ::write(STDERR_FILENO, kStoppedLine, sizeof kStoppedLine - 1);
    (void)ignored;
  }
}

void arm_temp_removal() {
  g_temp_count = 0;
  const std::string suffix = analysis::io::temp_suffix();
  int n = 0;
  if (DIR* d = ::opendir("/proc/self/fd")) {
    while (const dirent* e = ::readdir(d)) {
      char target[4096];
      const std::string link = std::string("/proc/self/fd/") + e->d_name;
      const ssize_t len = ::readlink(link.c_str(), target, sizeof target - 1);
      if (len <= 0) continue;
      const std::string path(target, static_cast<std::size_t>(len));
      if (path.size() <= suffix.size() || path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0)
        continue;
      bool seen = false;
      for (int i = 0; i < n; ++i) seen = seen || path == g_temps[i];
      if (seen || n == kMaxTemps) continue;
      std::snprintf(g_temps[n], sizeof g_temps[n], "%s", path.c_str());
      ++n;
    }
    ::closedir(d);
  }
  g_temp_count = n;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

struct WorkerStopped {};

// Runs the trials rank 0 assigns for one job until it says there are no more.
void serve_job(const std::vector<std::byte>& job_msg, std::optional<sim::Truth>& truth, std::string& truth_of,
               std::int64_t& job) {
  In in(job_msg);
  job = in.i64();
  const std::int64_t first = in.i64();
  (void)in.i64();  // count: rank 0 keeps to it
  const int threads_asked = static_cast<int>(in.i64());
  const std::string yaml = in.str(), source = in.str();
  const std::atomic<bool>* stop = &stop_flag();

  const Scenario s = g_hooks.load_scenario(yaml, source);
  if (s.resolved_yaml != yaml)
    throw std::runtime_error("the scenario of rank 0 resolves differently here (another navmc version, or different "
                             "preset files at " + source + "?)");
  const std::string key = engine::truth_key(s);
  if (!truth || key != truth_of) {
    truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
    truth_of = key;
  }
  const TrialContext ctx(s, *truth);
  const analysis::EnsembleLayout& layout = ctx.layout;
  const std::size_t rb = record_bytes(layout);
  const int threads = engine::resolve_threads(threads_asked);
  const std::int64_t block = block_for(threads, rb);
  {
    Out req;
    req.i64(job).i64(block);
    send(req.bytes(), 0, kRequest);
  }
  std::vector<analysis::TrialRecord> recs(static_cast<std::size_t>(block));
  std::vector<analysis::TrialRecord*> slots;
  for (auto& r : recs) {
    r.resize(layout);
    slots.push_back(&r);
  }
  std::vector<std::string> failures(recs.size());
  std::vector<std::byte> result;
  for (;;) {
    MPI_Status st;
    if (!wait_message(0, st, stop)) throw WorkerStopped{};
    const std::vector<std::byte> msg = receive(st);
    if (st.MPI_TAG != kAssign) throw std::runtime_error("MPI: unexpected message " + std::to_string(st.MPI_TAG));
    In a(msg);
    if (a.i64() != job) throw std::runtime_error("MPI: block of another job");
    const std::int64_t b0 = a.i64(), n = a.i64();
    if (n == 0) return;
    if (n < 0 || n > block) throw std::runtime_error("MPI: bad block length " + std::to_string(n));
    engine::run_block(ctx, first + b0, n, slots.data(), failures.data(), threads, stop);
    if (stop->load()) throw WorkerStopped{};
    for (std::int64_t i = 0; i < n; ++i)
      if (!failures[static_cast<std::size_t>(i)].empty())
        throw std::runtime_error("trial " + std::to_string(first + b0 + i) + ": " +
                                 failures[static_cast<std::size_t>(i)]);
    Out head;
    head.i64(job).i64(b0).i64(n);
    result = std::move(head.bytes());
    const std::size_t at = result.size();
    result.resize(at + static_cast<std::size_t>(n) * rb);
    for (std::int64_t i = 0; i < n; ++i)
      encode_record(recs[static_cast<std::size_t>(i)], layout, result.data() + at + static_cast<std::size_t>(i) * rb);
    send(result, 0, kResult);
  }
}

// A worker rank: jobs until kQuit.
int serve() {
  std::optional<sim::Truth> truth;
  std::string truth_of;
  for (;;) {
    MPI_Status st;
    if (!wait_message(0, st, &stop_flag())) return g_hooks.exit_interrupted;
    const std::vector<std::byte> msg = receive(st);
    if (st.MPI_TAG == kQuit) {
      In q(msg);
      return static_cast<int>(q.i64());
    }
    if (st.MPI_TAG != kJob) continue;  // cannot happen: rank 0 aborts the job after a failed run
    std::int64_t job = -1;
    try {
      serve_job(msg, truth, truth_of, job);
    } catch (const WorkerStopped&) {
      return g_hooks.exit_interrupted;
    } catch (const std::exception& e) {
      Out err;
      err.i64(job).str(e.what());
      try {
        send(err.bytes(), 0, kError);
      } catch (const std::exception&) {
        return g_hooks.exit_runtime;  // rank 0 is gone; Open MPI ends the job
      }
    }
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
  std::map<std::int64_t, Slot> pending;
  std::vector<std::unique_ptr<analysis::TrialRecord>> pool;  // reusable records
  std::string error;               // first failure (ends the run)
  std::atomic<bool> abort{false};  // main thread gives up: coordinator returns

  std::unique_ptr<analysis::TrialRecord> take() {  // under m
    if (pool.empty()) return std::make_unique<analysis::TrialRecord>(layout);
    auto r = std::move(pool.back());
    pool.pop_back();
    return r;
  }
  // Next block [b0, b0 + n) for a requester wanting `want` trials; n = 0: none
  // left; false: not yet (beyond the window). Under m.
  bool next_block(std::int64_t want, std::int64_t& b0, std::int64_t& n) {
    if (next_b0 >= count) {
      b0 = count;
      n = 0;
      return true;
    }
    n = std::min(want, count - next_b0);
    if (next_b0 + n > next_expected + window) return false;
    b0 = next_b0;
    next_b0 += n;
    return true;
  }
};

// Rank 0's coordinator: answers requests, receives results, until every worker
// has been told that no block is left (or the run is abandoned).
void coordinate(Shared& sh, std::int64_t job, std::size_t rb, const std::atomic<bool>* stop) {
  const int size = g_world.size;
  std::vector<std::int64_t> want(static_cast<std::size_t>(size), 0);
  std::vector<char> parked(static_cast<std::size_t>(size), 0);
  int finished_workers = 0;
  auto try_assign = [&](int w) {
    std::int64_t b0 = 0, n = 0;
    {
      std::lock_guard<std::mutex> lk(sh.m);
      if (!sh.next_block(want[static_cast<std::size_t>(w)], b0, n)) {
        parked[static_cast<std::size_t>(w)] = 1;
        return;
      }
    }
    parked[static_cast<std::size_t>(w)] = 0;
    Out a;
    a.i64(job).i64(b0).i64(n);
    send(a.bytes(), w, kAssign);
    if (n == 0) ++finished_workers;
  };
  try {
    int pause_us = 20;
    while (finished_workers < size - 1) {
      if (sh.abort.load() || (stop && stop->load())) return;
      int flag = 0;
      MPI_Status st;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
      if (!flag) {
        for (int w = 1; w < size; ++w)
          if (parked[static_cast<std::size_t>(w)]) try_assign(w);
        std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
        pause_us = std::min(2 * pause_us, 1000);
        continue;
      }
      pause_us = 20;
      const int w = st.MPI_SOURCE;
      const std::vector<std::byte> msg = receive(st);
      In in(msg);
      const std::int64_t msg_job = in.i64();
      if (st.MPI_TAG == kError) {
        const std::string text = in.str();
        std::lock_guard<std::mutex> lk(sh.m);
        sh.error = text + " (MPI rank " + std::to_string(w) + ")";
        sh.cv.notify_all();
        return;
      }
      if (msg_job != job) throw std::runtime_error("MPI: message of another job from rank " + std::to_string(w));
      if (st.MPI_TAG == kRequest) {
        // A window of at least two blocks per rank keeps every rank busy.
        const std::int64_t asked = in.i64();
        want[static_cast<std::size_t>(w)] = std::max<std::int64_t>(1, std::min(asked, sh.window / (2 * size)));
        try_assign(w);
      } else if (st.MPI_TAG == kResult) {
        const std::int64_t b0 = in.i64(), n = in.i64();
        if (n < 1 || in.left() != static_cast<std::size_t>(n) * rb)
          throw std::runtime_error("MPI: malformed result from rank " + std::to_string(w));
        for (std::int64_t i = 0; i < n; ++i) {
          std::unique_ptr<analysis::TrialRecord> rec;
          {
            std::lock_guard<std::mutex> lk(sh.m);
            rec = sh.take();
          }
          decode_record(in.here() + static_cast<std::size_t>(i) * rb, sh.layout, *rec);
          std::lock_guard<std::mutex> lk(sh.m);
          sh.pending[b0 + i] = Slot{std::move(rec), {}};
        }
        sh.cv.notify_all();
        try_assign(w);
      } else {
        throw std::runtime_error("MPI: unexpected message " + std::to_string(st.MPI_TAG) + " from rank " +
                                 std::to_string(w));
      }
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lk(sh.m);
    if (sh.error.empty()) sh.error = e.what();
    sh.cv.notify_all();
  }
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
  const analysis::EnsembleLayout& layout = ctx.layout;
  const std::int64_t first = reduce.first_trial();
  const std::int64_t count = reduce.count();
  const int threads = engine::resolve_threads(threads_requested);
  const std::size_t rb = record_bytes(layout);
  const std::int64_t block = block_for(threads, rb);
  const std::int64_t job = ++g_world.last_job;
  g_world.dirty = true;  // until this run ends cleanly
  arm_temp_removal();

  Out jm;
  jm.i64(job).i64(first).i64(count).i64(threads_requested).str(s.resolved_yaml).str(s.source_file);
  for (int w = 1; w < g_world.size; ++w) send(jm.bytes(), w, kJob);

  Shared sh(layout);
  sh.count = count;
  // Memory bound of the reorder buffer: kWindowBytes, but room for 4 blocks per rank.
  sh.window = std::max<std::int64_t>(static_cast<std::int64_t>(kWindowBytes / std::max<std::size_t>(rb, 1)),
                                     4 * block * g_world.size);
  std::thread coordinator(coordinate, std::ref(sh), job, rb, stop);
  // Joins the coordinator on every way out; abandoning it only when the run fails
  // (on success it ends by itself once every worker has been told "no more").
  struct Joiner {
    Shared& sh;
    std::thread& t;
    Joiner(Shared& s_, std::thread& t_) : sh(s_), t(t_) {}
    Joiner(const Joiner&) = delete;
    Joiner& operator=(const Joiner&) = delete;
    ~Joiner() { join(true); }
    void join(bool abandon) {
      if (!t.joinable()) return;
      if (abandon) sh.abort.store(true);
      t.join();
    }
  } joiner(sh, coordinator);

  std::vector<std::unique_ptr<analysis::TrialRecord>> mine(static_cast<std::size_t>(block));
  std::vector<analysis::TrialRecord*> slots(mine.size());
  std::vector<std::string> failures(mine.size());
  bool stopped = false;
  std::string error;
  {
    std::unique_lock<std::mutex> lk(sh.m);
    while (sh.next_expected < count) {
      // 1. Add every record whose turn has come, in trial order.
      if (auto it = sh.pending.begin(); it != sh.pending.end() && it->first == sh.next_expected) {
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
        if (!error.empty()) break;
        if (outcome == engine::OrderedReduction::Outcome::stopped) {
          stopped = true;  // a trial of rank 0 saw the stop flag
          break;
        }
        sh.pool.push_back(std::move(slot.rec));
        ++sh.next_expected;
        continue;
      }
      if (!sh.error.empty()) {
        error = sh.error;
        break;
      }
      if (stop && stop->load()) {
        stopped = true;
        break;
      }
      // 2. Otherwise run a block here, or wait for the other ranks.
      std::int64_t b0 = 0, n = 0;
      if (sh.next_block(block, b0, n) && n > 0) {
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
        continue;
      }
      sh.cv.wait_for(lk, std::chrono::milliseconds(20));
    }
  }
  if (!stopped && error.empty() && stop && stop->load()) stopped = true;
  joiner.join(stopped || !error.empty());
  if (stopped || !error.empty())
    throw std::runtime_error(stopped ? std::string(kStopped) : error);  // printed by the handler, if it ran
  if (!sh.error.empty()) throw std::runtime_error(sh.error);
  g_world.dirty = false;
}

const MpiScheduler g_scheduler;

}  // namespace

bool stop_already_reported(const std::string& message) { return g_stop_reported != 0 && message == kStopped; }

const engine::Scheduler* scheduler() { return g_world.size > 1 && g_world.rank == 0 ? &g_scheduler : nullptr; }

int run_process(int argc, char** argv, const ProcessHooks& hooks) {
  g_hooks = hooks;
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "navmc: error: MPI: MPI_Init_thread failed\n");
    return g_hooks.exit_runtime;
  }
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  if (g_world.size > 1 && provided < MPI_THREAD_SERIALIZED) {
    if (g_world.rank == 0)
      std::fprintf(stderr, "navmc: error: MPI: the library does not provide MPI_THREAD_SERIALIZED\n");
    MPI_Abort(MPI_COMM_WORLD, g_hooks.exit_runtime);
    return g_hooks.exit_runtime;
  }
  int status = g_hooks.exit_ok;
  if (g_world.rank == 0) {
    status = g_hooks.command_main(argc, argv);
    if (g_world.size > 1) {
      if (stop_flag().load()) return status;  // Open MPI is tearing the job down: leave at once
      std::fflush(stdout);
      std::fflush(stderr);
      if (g_world.dirty) {  // workers may be mid-block or blocked sending: end them
        MPI_Abort(MPI_COMM_WORLD, status);
        return status;
      }
      for (int w = 1; w < g_world.size; ++w) {
        Out q;
        q.i64(status);
        try {
          send(q.bytes(), w, kQuit);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "navmc: error: %s\n", e.what());
          MPI_Abort(MPI_COMM_WORLD, g_hooks.exit_runtime);
          return g_hooks.exit_runtime;
        }
      }
    }
  } else {
    g_hooks.install_signal_handlers();
    try {
      status = serve();
    } catch (const std::exception& e) {  // MPI failed: rank 0 (or Open MPI) ends the job
      std::fprintf(stderr, "navmc: error: rank %d: %s\n", g_world.rank, e.what());
      return g_hooks.exit_runtime;
    }
    if (stop_flag().load()) return status;
  }
  MPI_Finalize();
  return status;
}

}  // namespace navmc::mpi
