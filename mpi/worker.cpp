// A worker rank: the jobs (blocks of trials) and tasks (sweep points) rank 0
// sends it, each with a Pulse beside it (heartbeats, kStop); after a stop, it
// sends what it finished and waits for rank 0's kQuit.
#include "mpi/worker.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/ensemble.hpp"
#include "engine/trial.hpp"
#include "engine/truth_cache.hpp"
#include "mpi/process.hpp"
#include "mpi/record_codec.hpp"
#include "mpi/transport.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::mpi {
namespace {

using engine::Scenario;
using engine::TrialContext;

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
void serve_job(const std::vector<std::byte>& job_msg, engine::TruthCache& truths, std::int64_t& job) {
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
  const TrialContext ctx(s, truths.truth_for(s));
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
    Envelope from;
    if (!wait_message(0, msg, from, &stop) || from.tag == kStop) {
      send_partial(job, 0, 0, none, no_failures, nullptr);
      return stopped();
    }
    if (from.tag != kAssign) throw std::runtime_error("MPI: unexpected message " + std::to_string(from.tag));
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
    Envelope from;
    try {
      if (try_receive(0, kQuit, msg, from)) {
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

}  // namespace

int serve() {
  engine::TruthCache truths;  // the truth of the last job, for the next with the same trajectory
  std::vector<std::byte> msg;
  for (;;) {
    Envelope from;
    if (!wait_message(0, msg, from, &stop_flag())) return await_quit();
    if (from.tag == kQuit) {
      In q(msg);
      return static_cast<int>(q.i64());
    }
    if (from.tag != kJob && from.tag != kTask) continue;  // a kStop after the work it meant was sent
    std::int64_t job = -1;
    try {
      if (from.tag == kJob) serve_job(msg, truths, job);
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

}  // namespace navmc::mpi
