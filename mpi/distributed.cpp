// See distributed.hpp for the protocol. Messages (tag: payload, int64 words
// then length-prefixed strings):
//   kJob        0 -> w  job id, first trial, trial count, threads, heartbeat [ms], resolved scenario YAML, scenario file
//   kRequest    w -> 0  job id, block size wanted (sent once after loading the job)
//   kAssign     0 -> w  job id, block start (relative to the first trial), block length (0: no more)
//   kResult     w -> 0  job id, block start, block length, the encoded records; asks for the next block
//   kPartial    w -> 0  job id, block start, block length, one finished flag per trial, the finished records
//                       (the answer to kStop: the trials of the current block that finished before it)
//   kTask       0 -> w  job id, task index, heartbeat [ms], payload (a sweep point)
//   kTaskResult w -> 0  job id, task index, finished (0: stopped), result bytes
//   kHeartbeat  w -> 0  job id, trials (or tasks) this rank finished in the job
//   kStop       0 -> w  job id: stop now and send what is finished
//   kError      w -> 0  job id, message (the rank then waits for the next job or the end)
//   kQuit       0 -> w  exit status
// Threads: MPI_THREAD_SERIALIZED. Every MPI call goes through g_mpi (one
// call, or a probe and its receive, at a time): on a worker, the main thread
// and its pulse thread (heartbeats, kStop); on rank 0, the main thread outside
// a run and its coordinator thread during it.
#include "mpi/distributed.hpp"

#include <mpi.h>
#include <omp.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "engine/trial.hpp"
#include "mpi/record_codec.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::mpi {
namespace {

using engine::Scenario;
using engine::TrialContext;
using Clock = std::chrono::steady_clock;

enum Tag : int {
  kJob = 101, kRequest, kAssign, kResult, kError, kQuit, kHeartbeat, kStop, kPartial, kTask, kTaskResult
};

constexpr std::size_t kBlockBytes = std::size_t{256} << 20;   // largest block message [bytes]
constexpr std::size_t kWindowBytes = std::size_t{256} << 20;  // rank 0's buffer of early records [bytes]
// After a stop, how long rank 0 waits for the other ranks' finished work
// before writing. Open MPI kills a rank 1 s after its SIGTERM by default
// (odls_base_sigkill_timeout); the ranks answer within milliseconds.
constexpr std::chrono::milliseconds kDrain{300};
constexpr std::chrono::milliseconds kPulseTick{20};  // a pulse thread's poll of kStop and the stop flag

// The line rank 0's signal handler writes (write(2) is async-signal-safe):
// mpirun may stop relaying a rank's output soon after it is stopped.
constexpr char kStoppingLine[] =
    "navmc: stop signal under MPI: gathering the work finished on every rank\n";

struct World {
  int rank = 0;
  int size = 1;
  bool dirty = false;       // a distributed run ended abnormally: workers may be mid-block or lost
  bool stop_answered = false;  // after a stop, every worker at work answered it (the job can end cleanly)
  bool quit_received = false;  // a worker got kQuit
  bool coordinator_stuck = false;  // rank 0's coordinator is inside an MPI call that may never return
  std::int64_t last_job = 0;
  std::vector<std::string> hosts;  // processor name of each rank
};
World g_world;
ProcessHooks g_hooks;
double g_rank_timeout = kDefaultRankTimeout;
std::mutex g_mpi;  // serializes MPI calls (see the top of the file)
std::mutex g_reported_mutex;
std::string g_reported;  // an error line this layer printed itself

std::atomic<bool>& stop_flag() { return *g_hooks.stop; }

// A failed MPI call: on rank 0 during a run, most often a rank that died (its
// shared-memory or network peer is gone).
struct MpiFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw MpiFailure(std::string("MPI: ") + what + " failed: " + std::string(text, static_cast<std::size_t>(len)));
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
  void skip(std::size_t n) {
    need(n);
    pos_ += n;
  }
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
  const std::lock_guard<std::mutex> lk(g_mpi);
  check(MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
}

// A message from `source` with `tag` (MPI_ANY_*: any), if one is waiting: the
// probe and its receive under one lock, so no other thread takes it between.
bool try_receive(int source, int tag, std::vector<std::byte>& out, MPI_Status& st) {
  const std::lock_guard<std::mutex> lk(g_mpi);
  int flag = 0;
  check(MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
  if (!flag) return false;
  int n = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  out.resize(static_cast<std::size_t>(n));
  check(MPI_Recv(out.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return true;
}

// Waits for a message by polling (Open MPI's blocking receive spins a core; a
// waiting rank should not take one from the OpenMP threads). False when
// `stop` is set first.
bool wait_message(int source, std::vector<std::byte>& out, MPI_Status& st, const std::atomic<bool>* stop) {
  int pause_us = 20;
  for (;;) {
    if (try_receive(source, MPI_ANY_TAG, out, st)) return true;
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

// Heartbeat period: a tenth of the rank timeout, at most 1 s.
std::int64_t heartbeat_ms() {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(g_rank_timeout * 100.0), 10, 1000);
}

std::string host_of(int rank) {
  return rank >= 0 && static_cast<std::size_t>(rank) < g_world.hosts.size() ? g_world.hosts[static_cast<std::size_t>(rank)]
                                                                           : std::string("?");
}

// Prints an error line now (rank 0's threads), remembering it so that the
// command line's error_line does not print it a second time.
void report_now(const std::string& message) {
  {
    const std::lock_guard<std::mutex> lk(g_reported_mutex);
    g_reported = message;
  }
  std::fprintf(stderr, "navmc: error: %s\n", message.c_str());
  std::fflush(stderr);
}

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

// ------------------------------------------------------------------ workers

struct WorkerStopped {};

// Test hook (tests/mpi): NAVMC_TEST_HANG_RANK=r makes rank r stop responding
// (no heartbeat, no work) after NAVMC_TEST_HANG_AFTER blocks or tasks
// (default 1), as a rank on a frozen node would.
bool hang_now(std::int64_t units_done) {
  static const int rank = [] {
    const char* v = std::getenv("NAVMC_TEST_HANG_RANK");
    return v ? std::atoi(v) : -1;
  }();
  static const long after = [] {
    const char* v = std::getenv("NAVMC_TEST_HANG_AFTER");
    return v ? std::atol(v) : 1L;
  }();
  return rank == g_world.rank && units_done >= after;
}

// A worker's companion thread during a job: a heartbeat to rank 0 every
// period, and the job's stop flag raised by kStop or by this process's signal.
class Pulse {
 public:
  Pulse(std::int64_t job, std::int64_t period_ms) : job_(job), period_(period_ms), thread_([this] { loop(); }) {}
  Pulse(const Pulse&) = delete;
  Pulse& operator=(const Pulse&) = delete;
  ~Pulse() {
    quit_.store(true);
    thread_.join();
  }
  [[nodiscard]] std::atomic<bool>& stop() { return stop_; }
  void count(std::int64_t n) { done_.fetch_add(n); }
  void silence() { silent_.store(true); }  // test hook: the rank stops responding

 private:
  void loop() {
    auto last = Clock::now() - period_;  // the first heartbeat at once
    std::vector<std::byte> msg;
    while (!quit_.load()) {
      if (stop_flag().load()) stop_.store(true);
      if (!silent_.load()) {
        try {
          MPI_Status st;
          if (try_receive(0, kStop, msg, st) && In(msg).i64() == job_) stop_.store(true);
          if (Clock::now() - last >= period_) {
            Out hb;
            hb.i64(job_).i64(done_.load());
            send(hb.bytes(), 0, kHeartbeat);
            last = Clock::now();
          }
        } catch (const std::exception&) {
          stop_.store(true);  // MPI failed: rank 0 is gone
        }
      }
      std::this_thread::sleep_for(kPulseTick);
    }
  }
  const std::int64_t job_;
  const std::chrono::milliseconds period_;
  std::atomic<bool> stop_{false}, quit_{false}, silent_{false};
  std::atomic<std::int64_t> done_{0};
  std::thread thread_;  // last: starts once the members above exist
};

std::int64_t g_units_done = 0;  // blocks and tasks this worker finished (hang_now)

// Stops responding for good (hang_now); only a signal ends it.
[[noreturn]] void hang(Pulse& pulse) {
  pulse.silence();
  while (!stop_flag().load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  throw WorkerStopped{};
}

// The answer to kStop: the trials of block [b0, b0 + n) that finished (n = 0: none).
void send_partial(std::int64_t job, std::int64_t b0, std::int64_t n, const std::vector<analysis::TrialRecord>& recs,
                  const std::vector<std::string>& failures, const analysis::EnsembleLayout* layout) {
  Out head;
  head.i64(job).i64(b0).i64(n);
  std::vector<std::int64_t> finished;
  for (std::int64_t i = 0; i < n; ++i) {
    const auto& r = recs[static_cast<std::size_t>(i)];
    const bool ok = failures[static_cast<std::size_t>(i)].empty() &&
                    !(r.status == analysis::TrialStatus::diverged && r.diverged_epoch == engine::kTrialAborted);
    head.i64(ok ? 1 : 0);
    if (ok) finished.push_back(i);
  }
  std::vector<std::byte> out = std::move(head.bytes());
  if (layout != nullptr && !finished.empty()) {
    const std::size_t rb = record_bytes(*layout);
    const std::size_t at = out.size();
    out.resize(at + finished.size() * rb);
    for (std::size_t k = 0; k < finished.size(); ++k)
      encode_record(recs[static_cast<std::size_t>(finished[k])], *layout, out.data() + at + k * rb);
  }
  send(out, 0, kPartial);
}

// Runs the trials rank 0 assigns for one job until it says there are no more
// (or stops the job: the finished trials of the current block go back first).
void serve_job(const std::vector<std::byte>& job_msg, std::optional<sim::Truth>& truth, std::string& truth_of,
               std::int64_t& job) {
  In in(job_msg);
  job = in.i64();
  const std::int64_t first = in.i64();
  (void)in.i64();  // count: rank 0 keeps to it
  const int threads_asked = static_cast<int>(in.i64());
  const std::int64_t period = in.i64();
  const std::string yaml = in.str(), source = in.str();
  Pulse pulse(job, period);
  std::atomic<bool>& stop = pulse.stop();
  const std::vector<analysis::TrialRecord> none;
  const std::vector<std::string> no_failures;
  auto stopped = [&] {  // the job ends here; a signal ends the process too
    if (stop_flag().load()) throw WorkerStopped{};
  };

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
  std::vector<std::byte> msg, result;
  for (;;) {
    MPI_Status st;
    if (!wait_message(0, msg, st, &stop) || st.MPI_TAG == kStop) {
      send_partial(job, 0, 0, none, no_failures, nullptr);
      return stopped();
    }
    if (st.MPI_TAG != kAssign) throw std::runtime_error("MPI: unexpected message " + std::to_string(st.MPI_TAG));
    In a(msg);
    if (a.i64() != job) throw std::runtime_error("MPI: block of another job");
    const std::int64_t b0 = a.i64(), n = a.i64();
    if (n == 0) return;
    if (n < 0 || n > block) throw std::runtime_error("MPI: bad block length " + std::to_string(n));
    if (hang_now(g_units_done)) hang(pulse);
    engine::run_block(ctx, first + b0, n, slots.data(), failures.data(), threads, &stop);
    if (stop.load()) {
      send_partial(job, b0, n, recs, failures, &layout);
      return stopped();
    }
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
    pulse.count(n);
    ++g_units_done;
  }
}

// Runs one task (a sweep point) with the process's run_task hook.
void serve_task(const std::vector<std::byte>& task_msg, std::int64_t& job) {
  In in(task_msg);
  job = in.i64();
  const std::int64_t index = in.i64();
  const std::int64_t period = in.i64();
  const std::string payload = in.str();
  std::string result;
  {
    Pulse pulse(job, period);
    if (hang_now(g_units_done)) hang(pulse);
    result = g_hooks.run_task(payload, &pulse.stop());
    if (pulse.stop().load()) result.clear();  // cut short: the task is not finished
  }
  Out r;
  r.i64(job).i64(index).i64(result.empty() ? 0 : 1).str(result);
  send(r.bytes(), 0, kTaskResult);
  ++g_units_done;
  if (stop_flag().load()) throw WorkerStopped{};
}

// After a stop, a worker waits for rank 0's kQuit: rank 0 may still be
// gathering and writing, and a rank that leaves makes Open MPI kill the others
// at once. SIGKILL (or a minute) ends the wait if rank 0 is gone.
int await_quit() {
  const auto until = Clock::now() + std::chrono::seconds(60);
  std::vector<std::byte> msg;
  while (Clock::now() < until) {
    MPI_Status st;
    try {
      if (try_receive(0, kQuit, msg, st)) {
        g_world.quit_received = true;
        return static_cast<int>(In(msg).i64());
      }
    } catch (const std::exception&) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return g_hooks.exit_interrupted;
}

// A worker rank: jobs and tasks until kQuit.
int serve() {
  std::optional<sim::Truth> truth;
  std::string truth_of;
  std::vector<std::byte> msg;
  for (;;) {
    MPI_Status st;
    if (!wait_message(0, msg, st, &stop_flag())) return await_quit();
    if (st.MPI_TAG == kQuit) {
      In q(msg);
      return static_cast<int>(q.i64());
    }
    if (st.MPI_TAG != kJob && st.MPI_TAG != kTask) continue;  // a kStop after the work it meant was sent
    std::int64_t job = -1;
    try {
      if (st.MPI_TAG == kJob) serve_job(msg, truth, truth_of, job);
      else serve_task(msg, job);
    } catch (const WorkerStopped&) {
      return await_quit();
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
                w, host_of(w).c_str(), silent, g_rank_timeout, static_cast<long long>(p.done), unit);
  return buf;
}

// The first worker silent beyond the rank timeout among `peers` still at work, or 0.
int silent_peer(const std::vector<Peer>& peers, bool (*at_work)(const Peer&), double& silent) {
  const auto now = Clock::now();
  for (std::size_t w = 1; w < peers.size(); ++w) {
    if (peers[w].lost || !at_work(peers[w])) continue;
    silent = std::chrono::duration<double>(now - peers[w].heard).count();
    if (silent > g_rank_timeout) return static_cast<int>(w);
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
          MPI_Status st;
          if (!try_receive(MPI_ANY_SOURCE, MPI_ANY_TAG, msg, st)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
          }
          const int w = st.MPI_SOURCE;
          In in(msg);
          if (in.i64() != job || !awaiting[static_cast<std::size_t>(w)]) continue;
          if (st.MPI_TAG == kResult) take_records(in, w, false);
          if (st.MPI_TAG == kPartial || st.MPI_TAG == kError) {
            if (st.MPI_TAG == kPartial) take_records(in, w, true);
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
      MPI_Status st;
      if (!try_receive(MPI_ANY_SOURCE, MPI_ANY_TAG, msg, st)) {
        for (int w = 1; w < size; ++w)
          if (peers[static_cast<std::size_t>(w)].parked && !peers[static_cast<std::size_t>(w)].lost) try_assign(w);
        std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
        pause_us = std::min(2 * pause_us, 1000);
        continue;
      }
      pause_us = 20;
      const int w = st.MPI_SOURCE;
      Peer& p = peers[static_cast<std::size_t>(w)];
      In in(msg);
      const std::int64_t msg_job = in.i64();
      if (p.lost) continue;  // a lost rank that woke up: its work is already redone
      p.heard = Clock::now();
      if (st.MPI_TAG == kHeartbeat) {
        if (msg_job == job) p.done = in.i64();
        continue;  // a heartbeat of an earlier job is stale
      }
      if (st.MPI_TAG == kError) {
        const std::string text = in.str();
        std::lock_guard<std::mutex> lk(sh.m);
        sh.error = text + " (MPI rank " + std::to_string(w) + " on " + host_of(w) + ")";
        sh.cv.notify_all();
        return;
      }
      if (msg_job != job) throw std::runtime_error("MPI: message of another job from rank " + std::to_string(w));
      if (st.MPI_TAG == kRequest) {
        // A window of at least two blocks per rank keeps every rank busy.
        const std::int64_t asked = in.i64();
        p.want = std::max<std::int64_t>(1, std::min(asked, sh.window / (2 * size)));
        try_assign(w);
      } else if (st.MPI_TAG == kResult) {
        take_records(in, w, false);
        try_assign(w);
      } else {
        throw std::runtime_error("MPI: unexpected message " + std::to_string(st.MPI_TAG) + " from rank " +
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
          MPI_Status st;
          if (!try_receive(MPI_ANY_SOURCE, MPI_ANY_TAG, msg, st)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
          }
          In in(msg);
          if (in.i64() != job) continue;
          if (st.MPI_TAG == kTaskResult) take_result(in, st.MPI_SOURCE);
          if (st.MPI_TAG == kError) peers[static_cast<std::size_t>(st.MPI_SOURCE)].task = -1;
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
      MPI_Status st;
      if (!try_receive(MPI_ANY_SOURCE, MPI_ANY_TAG, msg, st)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      const int w = st.MPI_SOURCE;
      Peer& p = peers[static_cast<std::size_t>(w)];
      In in(msg);
      const std::int64_t msg_job = in.i64();
      if (p.lost || msg_job != job) continue;  // a lost rank that woke up, or a stale heartbeat
      p.heard = Clock::now();
      if (st.MPI_TAG == kHeartbeat) {
        p.done = in.i64();
      } else if (st.MPI_TAG == kError) {
        const std::string text = in.str();
        std::lock_guard<std::mutex> lk(sh.m);
        sh.error = text + " (MPI rank " + std::to_string(w) + " on " + host_of(w) + ")";
        sh.no_more = true;
        sh.cv.notify_all();
        break;
      } else if (st.MPI_TAG == kTaskResult) {
        take_result(in, w);
        assign(w);
      } else {
        throw std::runtime_error("MPI: unexpected message " + std::to_string(st.MPI_TAG) + " from rank " +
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

bool already_reported(const std::string& message) {
  const std::lock_guard<std::mutex> lk(g_reported_mutex);
  return !g_reported.empty() && message == g_reported;
}

const engine::Scheduler* scheduler() { return g_world.size > 1 && g_world.rank == 0 ? &g_scheduler : nullptr; }

const engine::TaskScheduler* task_scheduler() {
  return g_world.size > 1 && g_world.rank == 0 ? &g_task_scheduler : nullptr;
}

void set_rank_timeout(double seconds) { g_rank_timeout = seconds; }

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
  {  // every rank's host, for the lost-rank message
    char name[MPI_MAX_PROCESSOR_NAME] = {};
    int len = 0;
    MPI_Get_processor_name(name, &len);
    std::vector<char> all(static_cast<std::size_t>(g_world.size) * MPI_MAX_PROCESSOR_NAME, '\0');
    MPI_Gather(name, MPI_MAX_PROCESSOR_NAME, MPI_CHAR, all.data(), MPI_MAX_PROCESSOR_NAME, MPI_CHAR, 0, MPI_COMM_WORLD);
    for (int r = 0; r < g_world.size; ++r)
      g_world.hosts.emplace_back(all.data() + static_cast<std::size_t>(r) * MPI_MAX_PROCESSOR_NAME);
  }
  int status = g_hooks.exit_ok;
  if (g_world.rank == 0) {
    status = g_hooks.command_main(argc, argv);
    if (g_world.size > 1) {
      std::fflush(stdout);
      std::fflush(stderr);
      if (stop_flag().load()) {  // stopped: the finished work is written; the workers wait for this
        if (g_world.coordinator_stuck) std::_Exit(status);  // MPI is blocked: leave without it
        for (int w = 1; w < g_world.size; ++w) {
          Out q;
          q.i64(status);
          try {
            send(q.bytes(), w, kQuit);
          } catch (const std::exception&) {  // a dead rank
          }
        }
        // Every rank answered the stop: end the job normally (mpirun then exits
        // at once). Otherwise a rank may be dead: leave without MPI_Finalize.
        if (!g_world.stop_answered) return status;
        MPI_Finalize();
        return status;
      }
      if (g_world.dirty) {  // workers may be mid-block, blocked sending, or lost: end them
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
    if (stop_flag().load() && !g_world.quit_received) return status;
  }
  MPI_Finalize();
  return status;
}

}  // namespace navmc::mpi
