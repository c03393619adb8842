// Rank 0's coordinator thread, one loop for both kinds of distributed run: the
// trial run (trial_scheduler.cpp: blocks of trials, on request) and the task
// run (task_scheduler.cpp: sweep points, one at a time). During a run the
// coordinator thread makes every MPI call of rank 0 while the main thread
// computes; they share a RunState. What both runs do lives here, once:
//   - the table of workers: when each was last heard from, what it reported
//     (heartbeats), whether it holds work;
//   - lost ranks: a worker at work silent beyond the rank timeout is declared
//     lost (one error line, at once), nothing new is handed out, the work it
//     held goes back to the run (give_back: rank 0 runs a lost block; a lost
//     sweep point is left to --resume) and the others finish theirs;
//   - the stop (the stop flag, or the main thread's halt): kStop to every
//     worker at work, then for at most kDrain the answers, with the finished
//     work they carry;
//   - a worker's error, a malformed message, a failed MPI call (a rank that
//     died: every block still out goes back, as for a lost rank);
//   - the thread's start and its join on every way out (CoordinatorThread).
// A run adds only its own messages, through the hooks of Coordinator.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mpi/transport.hpp"

namespace navmc::mpi {

/// State shared by rank 0's main thread and its coordinator thread during a
/// run (a run's own state derives from it).
struct RunState {
  std::mutex m;
  std::condition_variable cv;
  bool no_more = false;  // a rank was lost or MPI failed: nothing new is handed out (under m)
  std::string error;     // first failure: ends the run (under m)
  std::string lost;      // a rank was lost or MPI failed: the run ends with what is finished (under m)
  std::atomic<bool> abort{false};  // main thread gives up: the coordinator returns
  std::atomic<bool> halt{false};   // main thread asks for a stop (a task's on_result said so)
  std::atomic<bool> done{false};   // the coordinator has returned
};

/// Starts a distributed run on rank 0: its job id. The job is dirty until the
/// run ends cleanly (the caller then clears g_world.dirty); rank 0's stop
/// handler is armed.
[[nodiscard]] std::int64_t open_run();

/// What rank 0's coordinator knows of a worker during a run.
struct Peer {
  Clock::time_point heard;  // last message
  std::int64_t done = 0;    // trials or tasks it reported (heartbeat)
  bool at_work = false;     // holds work of this run: watched for silence, told to stop
  bool lost = false;        // declared lost: its messages are ignored from then on
};

/// The coordinator loop of a run: until no worker is at work, the run stops
/// (then it gathers the finished work), is abandoned, or fails.
class Coordinator {
 public:
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;
  virtual ~Coordinator() = default;

  /// The thread's body; never throws (failures go to the RunState).
  void run();
  [[nodiscard]] const std::shared_ptr<RunState>& state() const { return shared_; }

 protected:
  /// How the two runs differ in the shared loop.
  struct Kind {
    const char* unit;  // what a heartbeat counts, in the lost-rank line ("trials", "points")
    const char* kept;  // what a failed MPI call keeps, in its error line
    // The poll when no message waits: from first_pause_us, doubling up to
    // max_pause_us [us]. Trials answer block requests at once (20 us, up to
    // 1 ms); a sweep point takes seconds (1 ms, always).
    int first_pause_us, max_pause_us;
    // Messages of another job: tasks drop them all; trials drop only the
    // heartbeats (one may be in flight when a job ends) and take anything
    // else as a protocol error.
    bool drop_other_jobs;
  };
  Coordinator(std::shared_ptr<RunState> state, std::int64_t job, const std::atomic<bool>* stop, const Kind& kind);

  /// First thing in the thread: marks the workers at work, hands out the first work.
  virtual void start() = 0;
  /// No message waiting (before the pause).
  virtual void idle() {}
  /// A message of this job from worker w, other than a heartbeat or an error:
  /// false when the run expects no such message.
  virtual bool handle(int w, int tag, In& in) = 0;
  /// A message of this job from worker w while stopping (`awaited`: w was told
  /// to stop and has not answered yet): true when it is w's answer.
  virtual bool answer(int w, int tag, In& in, bool awaited) = 0;
  /// Under state().m: the work worker w held is lost (it was declared lost, or MPI failed).
  virtual void give_back(int /*w*/) {}

  std::vector<Peer> peers_;  // by rank (0: rank 0 itself, unused)
  const std::int64_t job_;

 private:
  [[nodiscard]] bool working() const;
  void gather();
  bool watch();
  bool receive(const Envelope& from);
  void fail(const MpiFailure& e);

  const std::shared_ptr<RunState> shared_;
  RunState& state_;
  const std::atomic<bool>* const stop_;
  const Kind kind_;
  std::vector<std::byte> msg_;
};

/// A coordinator's thread, joined on every way out. Abandoned (the run failed
/// or stopped), the coordinator returns within kDrain, unless it is inside an
/// MPI receive that never completes (a rank died in the middle of sending a
/// message): after kDrain + 1 s it is left behind (detached; the process then
/// leaves without touching MPI again), so that the finished work is written.
class CoordinatorThread {
 public:
  explicit CoordinatorThread(std::unique_ptr<Coordinator> coordinator);
  CoordinatorThread(const CoordinatorThread&) = delete;
  CoordinatorThread& operator=(const CoordinatorThread&) = delete;
  ~CoordinatorThread() { join(true); }
  /// abandon: tell the coordinator to return. Without a stop, waits for it.
  void join(bool abandon);

 private:
  std::shared_ptr<RunState> state_;
  std::thread thread_;
};

}  // namespace navmc::mpi
