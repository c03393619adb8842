// The message layer of mpi/ (see distributed.hpp for the roles): the tags,
// control messages as int64 words and strings, send and receive, the block
// size both sides agree on, and a worker's heartbeat thread. With
// process.cpp, the only code that calls MPI. Messages (tag: payload, int64
// words then length-prefixed strings):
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
// Threads: MPI_THREAD_SERIALIZED. Every MPI call of send and try_receive holds
// one lock (one call, or a probe and its receive, at a time): on a worker, the
// main thread and its pulse thread (heartbeats, kStop); on rank 0, the main
// thread outside a run and its coordinator thread during it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace navmc::mpi {

using Clock = std::chrono::steady_clock;

enum Tag : int {
  kJob = 101, kRequest, kAssign, kResult, kError, kQuit, kHeartbeat, kStop, kPartial, kTask, kTaskResult
};

/// try_receive / wait_message: a message from any rank, of any tag.
inline constexpr int kAnySource = -1;
inline constexpr int kAnyTag = -1;

/// Who sent a received message, and its tag.
struct Envelope {
  int source = -1;
  int tag = -1;
};

/// A failed MPI call: on rank 0 during a run, most often a rank that died (its
/// shared-memory or network peer is gone).
struct MpiFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A control message being written: int64 words and strings in a byte buffer.
class Out {
 public:
  Out& i64(std::int64_t v);
  Out& str(const std::string& s);  // its length, then its bytes
  std::vector<std::byte>& bytes() { return b_; }

 private:
  std::vector<std::byte> b_;
};

/// A received control message being read. @throws std::runtime_error past its end.
class In {
 public:
  explicit In(const std::vector<std::byte>& b) : b_(b) {}
  std::int64_t i64();
  std::string str();
  const std::byte* here() const { return b_.data() + pos_; }
  std::size_t left() const { return b_.size() - pos_; }

 private:
  void need(std::size_t n) const;
  const std::vector<std::byte>& b_;
  std::size_t pos_ = 0;
};

/// Sends `b` to rank `dest`. @throws MpiFailure when MPI fails.
void send(std::vector<std::byte>& b, int dest, int tag);

/// A message from `source` with `tag` (kAnySource, kAnyTag: any), if one is
/// waiting: the probe and its receive under one lock, so no other thread
/// takes it between. @throws MpiFailure when MPI fails.
bool try_receive(int source, int tag, std::vector<std::byte>& out, Envelope& from);

/// Waits for a message from `source` by polling (Open MPI's blocking receive
/// spins a core; a waiting rank should not take one from the OpenMP threads).
/// False when `stop` is set first.
bool wait_message(int source, std::vector<std::byte>& out, Envelope& from, const std::atomic<bool>* stop);

/// Trials per block: 4 per thread (as the single-process runner), at most
/// 256 MiB of records (kBlockBytes) in one message.
[[nodiscard]] std::int64_t block_for(int threads, std::size_t rec_bytes);

/// Heartbeat period [ms]: a tenth of the rank timeout, at most 1 s.
[[nodiscard]] std::int64_t heartbeat_ms();

/// A worker's companion thread during a job: a heartbeat to rank 0 every
/// period, and the job's stop flag raised by kStop or by this process's signal.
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
  void loop();
  const std::int64_t job_;
  const std::chrono::milliseconds period_;
  std::atomic<bool> stop_{false}, quit_{false}, silent_{false};
  std::atomic<std::int64_t> done_{0};
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace navmc::mpi
