// The progress line of a Monte-Carlo run on stderr: trials done, rate, ETA;
// a bar redrawn in place on a terminal, one line per 10% otherwise, nothing
// when quiet. Drawn by app/run.cpp from the engine's progress callback, for
// runs on this process and across MPI ranks alike.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

namespace navmc::app {

class Progress {
 public:
  Progress(std::int64_t total, bool quiet, std::string label)
      : total_(total), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0), label_(std::move(label)),
        start_(std::chrono::steady_clock::now()) {}
  void update(std::int64_t done) {
    if (quiet_ || total_ <= 0) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    if (tty_) {
      const int width = 30;
      const int fill = static_cast<int>(width * done / total_);
      std::fprintf(stderr, "\r[%.*s%*s] %lld/%lld %s  %.1f/s  ETA %.0f s ", fill,
                   "##############################", width - fill, "", static_cast<long long>(done),
                   static_cast<long long>(total_), label_.c_str(), rate, eta);
      if (done == total_) std::fputc('\n', stderr);
    } else {
      const int decile = static_cast<int>(10 * done / total_);
      if (decile > last_decile_) {
        last_decile_ = decile;
        std::fprintf(stderr, "%3d%%  %lld/%lld %s  %.1f/s  ETA %.0f s\n", decile * 10, static_cast<long long>(done),
                     static_cast<long long>(total_), label_.c_str(), rate, eta);
      }
    }
  }
  void abort_line() {
    if (!quiet_ && tty_) std::fputc('\n', stderr);
  }

 private:
  std::int64_t total_;
  bool quiet_, tty_;
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  int last_decile_ = 0;
};

}  // namespace navmc::app
