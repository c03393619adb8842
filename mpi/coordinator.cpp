#include "mpi/coordinator.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <utility>

#include "mpi/process.hpp"

namespace navmc::mpi {
namespace {

// After a stop, how long rank 0 waits for the other ranks' finished work
// before writing. Open MPI kills a rank 1 s after its SIGTERM by default
// (odls_base_sigkill_timeout); the ranks answer within milliseconds.
constexpr std::chrono::milliseconds kDrain{300};

// The line rank 0's signal handler writes (write(2) is async-signal-safe):
// mpirun may stop relaying a rank's output soon after it is stopped.
constexpr char kStoppingLine[] =
    "navmc: stop signal under MPI: gathering the work finished on every rank\n";

volatile std::sig_atomic_t g_stopping_written = 0;

// Rank 0's handler under MPI, armed by each run (open_run). Open MPI stops a
// job (Ctrl-C on mpirun, scancel, a Slurm time limit, a dead rank) by SIGTERM
// to every rank, SIGKILL odls_base_sigkill_timeout (1 s) later: the handler
// only raises the flag; the run then gathers and writes what is finished
// within kDrain plus the write.
extern "C" void on_stop_signal(int) {
  stop_flag().store(true);  // lock-free atomic: safe in a handler
  if (!g_stopping_written) {
    g_stopping_written = 1;
    const ssize_t ignored = ::write(STDERR_FILENO, kStoppingLine, sizeof kStoppingLine - 1);
    (void)ignored;
  }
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

}  // namespace

std::int64_t open_run() {
  const std::int64_t job = ++g_world.last_job;
  g_world.dirty = true;  // until the run ends cleanly
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  return job;
}

Coordinator::Coordinator(std::shared_ptr<RunState> state, std::int64_t job, const std::atomic<bool>* stop,
                         const Kind& kind)
    : peers_(static_cast<std::size_t>(g_world.size)),
      job_(job),
      shared_(std::move(state)),
      state_(*shared_),
      stop_(stop),
      kind_(kind) {}

void Coordinator::run() {
  for (auto& p : peers_) p.heard = Clock::now();
  try {
    start();
    int pause_us = kind_.first_pause_us;
    while (working()) {
      if (state_.abort.load()) break;
      if ((stop_ && stop_->load()) || state_.halt.load()) {
        gather();
        break;
      }
      if (watch()) continue;
      Envelope from;
      if (!try_receive(kAnySource, kAnyTag, msg_, from)) {
        idle();
        std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
        pause_us = std::min(2 * pause_us, kind_.max_pause_us);
        continue;
      }
      pause_us = kind_.first_pause_us;
      if (!receive(from)) break;
    }
  } catch (const MpiFailure& e) {
    fail(e);
  } catch (const std::exception& e) {
    const std::lock_guard<std::mutex> lk(state_.m);
    if (state_.error.empty()) state_.error = e.what();
    state_.cv.notify_all();
  }
  state_.done.store(true);
  state_.cv.notify_all();
}

// True while a worker that is not lost holds work of the run.
bool Coordinator::working() const {
  for (std::size_t w = 1; w < peers_.size(); ++w)
    if (peers_[w].at_work && !peers_[w].lost) return true;
  return false;
}

// Stopped: every worker at work is told to stop and, for at most kDrain, sends
// what it finished; g_world.stop_answered when all of them answered.
void Coordinator::gather() {
  std::vector<char> awaiting(peers_.size(), 0);
  int left = 0;
  for (std::size_t w = 1; w < peers_.size(); ++w) {
    const Peer& p = peers_[w];
    if (!p.at_work || p.lost || !send_stop(static_cast<int>(w), job_)) continue;
    awaiting[w] = 1;
    ++left;
  }
  const auto deadline = Clock::now() + kDrain;
  while (left > 0 && Clock::now() < deadline) {
    Envelope from;
    if (!try_receive(kAnySource, kAnyTag, msg_, from)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    In in(msg_);
    if (in.i64() != job_) continue;
    const auto w = static_cast<std::size_t>(from.source);
    const bool awaited = awaiting[w] != 0;
    if (answer(from.source, from.tag, in, awaited) && awaited) {
      awaiting[w] = 0;
      --left;
    }
  }
  g_world.stop_answered = left == 0;
}

// Declares lost the first worker at work silent beyond the rank timeout, if
// any: true when it did.
bool Coordinator::watch() {
  const auto now = Clock::now();
  for (std::size_t w = 1; w < peers_.size(); ++w) {
    Peer& p = peers_[w];
    if (p.lost || !p.at_work) continue;
    const double silent = std::chrono::duration<double>(now - p.heard).count();
    if (silent <= g_world.rank_timeout) continue;
    p.lost = true;
    char line[512];
    std::snprintf(line, sizeof line,
                  "MPI rank %zu on %s sent nothing for %.0f s (--rank-timeout %g s) after %lld %s: declared lost; "
                  "keeping what the other ranks finished",
                  w, host_of(static_cast<int>(w)).c_str(), silent, g_world.rank_timeout,
                  static_cast<long long>(p.done), kind_.unit);
    report_now(line);
    const std::lock_guard<std::mutex> lk(state_.m);
    state_.no_more = true;
    give_back(static_cast<int>(w));
    if (state_.lost.empty()) state_.lost = line;
    state_.cv.notify_all();
    return true;
  }
  return false;
}

// One message during the run: false when it ends the run (a worker's error).
bool Coordinator::receive(const Envelope& from) {
  const int w = from.source;
  Peer& p = peers_[static_cast<std::size_t>(w)];
  In in(msg_);
  const std::int64_t msg_job = in.i64();
  if (p.lost) return true;  // a lost rank that woke up: its work is already redone
  if (msg_job != job_ && kind_.drop_other_jobs) return true;
  p.heard = Clock::now();
  if (from.tag == kHeartbeat) {
    if (msg_job == job_) p.done = in.i64();
    return true;  // a heartbeat of an earlier job is stale
  }
  if (from.tag == kError) {
    const std::string text = in.str();
    const std::lock_guard<std::mutex> lk(state_.m);
    state_.error = text + " (MPI rank " + std::to_string(w) + " on " + host_of(w) + ")";
    state_.cv.notify_all();
    return false;
  }
  if (msg_job != job_) throw std::runtime_error("MPI: message of another job from rank " + std::to_string(w));
  if (!handle(w, from.tag, in))
    throw std::runtime_error("MPI: unexpected message " + std::to_string(from.tag) + " from rank " +
                             std::to_string(w));
  return true;
}

// Communication failed (a rank died?): keep what is finished, as for a lost
// rank, with the work of every worker not lost given back.
void Coordinator::fail(const MpiFailure& e) {
  const std::string line = std::string(e.what()) + " (a rank died?): keeping " + kind_.kept;
  report_now(line);
  const std::lock_guard<std::mutex> lk(state_.m);
  state_.no_more = true;
  for (std::size_t w = 1; w < peers_.size(); ++w)
    if (!peers_[w].lost) give_back(static_cast<int>(w));
  if (state_.lost.empty()) state_.lost = line;
  state_.cv.notify_all();
}

CoordinatorThread::CoordinatorThread(std::unique_ptr<Coordinator> coordinator)
    : state_(coordinator->state()), thread_([c = std::move(coordinator)] { c->run(); }) {}

void CoordinatorThread::join(bool abandon) {
  if (!thread_.joinable()) return;
  if (abandon) state_->abort.store(true);
  if (!abandon && !(g_hooks.stop && stop_flag().load())) {
    thread_.join();
    return;
  }
  const auto until = Clock::now() + kDrain + std::chrono::seconds(1);
  while (!state_->done.load() && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (state_->done.load()) {
    thread_.join();
  } else {
    g_world.coordinator_stuck = true;
    thread_.detach();  // owns its coordinator and state; blocked in MPI until the process ends
  }
}

}  // namespace navmc::mpi
