// Independent tasks spread over the processes of a job: a sweep's points, each
// a whole run (Monte Carlo or covariance analysis) that needs nothing from the
// others. The engine defines the interface; mpi/ implements it across ranks
// (the command line injects it), so nothing here knows of MPI.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

namespace navmc::engine {

class TaskScheduler {
 public:
  TaskScheduler() = default;
  TaskScheduler(const TaskScheduler&) = delete;
  TaskScheduler& operator=(const TaskScheduler&) = delete;
  virtual ~TaskScheduler() = default;

  /// Runs tasks 0 .. count-1. payload(i) is all another process needs to run
  /// task i (it runs it with the job's run_task hook); local(i) runs it in this
  /// process. Either returns the task's result bytes, or "" when `stop` cut it
  /// short. Every finished task's bytes reach on_result(i, bytes), on the
  /// calling thread, one at a time; on_result returning false stops the run as
  /// `stop` does. Returns when every task is done or the run is stopped (the
  /// tasks finished before are delivered). Throws std::runtime_error when a
  /// process fails or is lost, after delivering what the others finished.
  virtual void run(std::size_t count, const std::function<std::string(std::size_t)>& payload,
                   const std::function<std::string(std::size_t)>& local,
                   const std::function<bool(std::size_t, std::string&&)>& on_result,
                   const std::atomic<bool>* stop) const = 0;
  /// Processes that run tasks (rank 0 included).
  [[nodiscard]] virtual int processes() const = 0;
};

}  // namespace navmc::engine
