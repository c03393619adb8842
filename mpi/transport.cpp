#include "mpi/transport.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <mutex>

#include "mpi/process.hpp"

namespace navmc::mpi {
namespace {

constexpr std::size_t kBlockBytes = std::size_t{256} << 20;  // largest block message [bytes]
constexpr std::chrono::milliseconds kPulseTick{20};          // a pulse thread's poll of kStop and the stop flag

std::mutex g_mpi;  // serializes MPI calls (see the top of transport.hpp)

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw MpiFailure(std::string("MPI: ") + what + " failed: " + std::string(text, static_cast<std::size_t>(len)));
}

}  // namespace

Out& Out::i64(std::int64_t v) {
  const auto* p = reinterpret_cast<const std::byte*>(&v);
  b_.insert(b_.end(), p, p + sizeof v);
  return *this;
}

Out& Out::str(const std::string& s) {
  i64(static_cast<std::int64_t>(s.size()));
  const auto* p = reinterpret_cast<const std::byte*>(s.data());
  b_.insert(b_.end(), p, p + s.size());
  return *this;
}

std::int64_t In::i64() {
  need(sizeof(std::int64_t));
  std::int64_t v = 0;
  std::memcpy(&v, b_.data() + pos_, sizeof v);
  pos_ += sizeof v;
  return v;
}

std::string In::str() {
  const std::int64_t n = i64();
  if (n < 0) throw std::runtime_error("MPI: malformed message (negative string length)");
  need(static_cast<std::size_t>(n));
  std::string s(reinterpret_cast<const char*>(b_.data() + pos_), static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return s;
}

void In::need(std::size_t n) const {
  if (b_.size() - pos_ < n) throw std::runtime_error("MPI: malformed message (truncated)");
}

void send(std::vector<std::byte>& b, int dest, int tag) {
  if (b.size() > static_cast<std::size_t>(INT32_MAX)) throw std::runtime_error("MPI: message beyond 2 GiB");
  const std::lock_guard<std::mutex> lk(g_mpi);
  check(MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
}

bool try_receive(int source, int tag, std::vector<std::byte>& out, Envelope& from) {
  const std::lock_guard<std::mutex> lk(g_mpi);
  int flag = 0;
  MPI_Status st;
  check(MPI_Iprobe(source == kAnySource ? MPI_ANY_SOURCE : source, tag == kAnyTag ? MPI_ANY_TAG : tag, MPI_COMM_WORLD,
                   &flag, &st),
        "MPI_Iprobe");
  if (!flag) return false;
  int n = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  out.resize(static_cast<std::size_t>(n));
  check(MPI_Recv(out.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  from.source = st.MPI_SOURCE;
  from.tag = st.MPI_TAG;
  return true;
}

bool wait_message(int source, std::vector<std::byte>& out, Envelope& from, const std::atomic<bool>* stop) {
  int pause_us = 20;
  for (;;) {
    if (try_receive(source, kAnyTag, out, from)) return true;
    if (stop && stop->load()) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
    pause_us = std::min(2 * pause_us, 2000);
  }
}

std::int64_t block_for(int threads, std::size_t rec_bytes) {
  const auto by_bytes = static_cast<std::int64_t>(kBlockBytes / std::max<std::size_t>(rec_bytes, 1));
  return std::max<std::int64_t>(1, std::min<std::int64_t>(4 * std::max(threads, 1), by_bytes));
}

std::int64_t heartbeat_ms() {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(g_world.rank_timeout * 100.0), 10, 1000);
}

void Pulse::loop() {
  auto last = Clock::now() - period_;  // the first heartbeat at once
  std::vector<std::byte> msg;
  while (!quit_.load()) {
    if (stop_flag().load()) stop_.store(true);
    if (!silent_.load()) {
      try {
        Envelope from;
        if (try_receive(0, kStop, msg, from) && In(msg).i64() == job_) stop_.store(true);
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

}  // namespace navmc::mpi
