// MpiTaskScheduler: independent tasks (a sweep's points, engine/tasks.hpp)
// over the ranks, one at a time to whichever rank is free, rank 0 included;
// each runs a whole point with its threads (ProcessHooks::run_task) and sends
// back its bytes. Rank 0's coordinator thread (TaskCoordinator, on
// coordinator.hpp's loop) hands the tasks out and receives the results; its
// main thread runs tasks too and delivers every result.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/tasks.hpp"
#include "mpi/coordinator.hpp"
#include "mpi/distributed.hpp"
#include "mpi/process.hpp"
#include "mpi/transport.hpp"

namespace navmc::mpi {
namespace {

// The state of a task run shared by rank 0's main thread and its coordinator thread.
struct TaskState final : RunState {
  std::vector<std::string> payloads;
  std::size_t next = 0;                                      // first task not yet handed out
  std::deque<std::pair<std::size_t, std::string>> results;  // finished, not yet delivered

  bool take(std::size_t& i) {  // under m
    if (no_more || next >= payloads.size()) return false;
    i = next++;
    return true;
  }
};

// Rank 0's coordinator of a task run: hands tasks out one at a time and
// receives their results. A worker is at work while it holds a task.
class TaskCoordinator final : public Coordinator {
 public:
  TaskCoordinator(const std::shared_ptr<TaskState>& state, std::int64_t job, const std::atomic<bool>* stop)
      : Coordinator(state, job, stop,
                    {.unit = "points", .kept = "the points the ranks finished", .first_pause_us = 1000,
                     .max_pause_us = 1000, .drop_other_jobs = true}),
        sh_(*state) {}

 private:
  void start() override {
    for (std::size_t w = 1; w < peers_.size(); ++w) assign(static_cast<int>(w));
  }
  bool handle(int w, int tag, In& in) override {
    if (tag != kTaskResult) return false;
    take_result(in, w);
    assign(w);
    return true;
  }
  // A stopped worker answers with its kTaskResult (finished or not) or kError.
  // A finished point is kept whoever sends it, a rank declared lost included.
  bool answer(int w, int tag, In& in, bool /*awaited*/) override {
    if (tag == kTaskResult) {
      take_result(in, w);
      return true;
    }
    return tag == kError;
  }

  void assign(int w);
  void take_result(In& in, int w);

  TaskState& sh_;
};

// Sends worker w the next task, if one is left.
void TaskCoordinator::assign(int w) {
  Peer& p = peers_[static_cast<std::size_t>(w)];
  std::size_t i = 0;
  bool got = false;
  {
    std::lock_guard<std::mutex> lk(sh_.m);
    got = sh_.take(i);
  }
  p.at_work = got;
  if (!got) return;
  p.heard = Clock::now();
  Out t;
  t.i64(job_).i64(static_cast<std::int64_t>(i)).i64(heartbeat_ms()).str(sh_.payloads[i]);
  send(t.bytes(), w, kTask);
}

// Receives a kTaskResult of worker w.
void TaskCoordinator::take_result(In& in, int w) {
  const std::int64_t index = in.i64();
  const bool finished = in.i64() != 0;
  std::string bytes = in.str();
  peers_[static_cast<std::size_t>(w)].at_work = false;
  if (!finished) return;
  std::lock_guard<std::mutex> lk(sh_.m);
  sh_.results.emplace_back(static_cast<std::size_t>(index), std::move(bytes));
  sh_.cv.notify_all();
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
  const std::int64_t job = open_run();
  const auto shared = std::make_shared<TaskState>();
  TaskState& sh = *shared;
  for (std::size_t i = 0; i < count; ++i) sh.payloads.push_back(payload(i));
  CoordinatorThread coordinator(std::make_unique<TaskCoordinator>(shared, job, stop));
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
      if (sh.done.load()) break;
      sh.cv.wait_for(lk, std::chrono::milliseconds(20));
    }
  }
  const bool failed = !sh.error.empty() && !stopped;
  coordinator.join(failed);  // stopped: the coordinator gathers what the other ranks finished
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

const engine::TaskScheduler* task_scheduler() {
  return g_world.size > 1 && g_world.rank == 0 ? &g_task_scheduler : nullptr;
}

}  // namespace navmc::mpi
