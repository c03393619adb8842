// Reliability of `navmc run` as a process: interrupts (SIGINT, SIGTERM) stop a
// run within a second and leave either nothing or a valid file of the finished
// trials marked incomplete; a failing write names the path and leaves the earlier
// file intact; diverged trials are flagged, counted, excluded and recorded.
//
// The tests start the real navmc binary (NAVMC_BINARY) with posix_spawn, signal
// it, time it with a steady clock and read its output with analysis::h5.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>  // hsize_t, in a comparison of dataset shapes

#include "analysis/io/h5.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace h5 = navmc::analysis::h5;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kNavmc = NAVMC_BINARY;
const std::string kScenarios = std::string(NAVMC_SOURCE_DIR) + "/tests/reliability";
constexpr int kExitInterrupted = 130, kExitBadInput = 2, kExitRuntime = 3;

std::string scenario(const std::string& name) { return kScenarios + "/" + name; }

// A fresh directory under the system temp directory, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "navmc-rel-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int line_count(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// Names of the temporary files AtomicFile would leave behind (<target>.tmp.<pid>).
std::vector<std::string> temp_files(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path().string());
  return out;
}

// A child process with its stdout and stderr in files.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& dir) : out_(dir / "stdout"), err_(dir / "stderr") {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("posix_spawn " + args[0] + ": " + std::strerror(rc));
  }
  ~Child() {
    if (!status_) {  // never leave a stray navmc behind
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    if (status_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) status_ = st;
    return !status_;
  }
  /// Waits up to `limit`; the wait status, or nullopt on timeout.
  std::optional<int> wait(std::chrono::duration<double> limit) {
    const auto end = Clock::now() + limit;
    while (running()) {
      if (Clock::now() > end) return std::nullopt;
      std::this_thread::sleep_for(2ms);
    }
    return status_;
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  fs::path out_, err_;
};

/// Exit code, or 128 + signal number for a process killed by a signal.
int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

struct Finished {
  int code = -1;
  std::string out, err;
};

Finished run_navmc(const std::vector<std::string>& args, const TempDir& dir, double limit_s = 300.0) {
  std::vector<std::string> a{kNavmc};
  a.insert(a.end(), args.begin(), args.end());
  Child c(a, dir.path());
  const auto st = c.wait(std::chrono::duration<double>(limit_s));
  if (!st) throw std::runtime_error("navmc did not finish within " + std::to_string(limit_s) + " s");
  return {exit_code(*st), c.out(), c.err()};
}

// NaN-aware bitwise-style equality of two read-back arrays.
::testing::AssertionResult same_array(const h5::Array& a, const h5::Array& b) {
  if (a.shape != b.shape) return ::testing::AssertionFailure() << "shapes differ";
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = a.data[i], y = b.data[i];
    if (!(x == y || (std::isnan(x) && std::isnan(y))))
      return ::testing::AssertionFailure() << "element " << i << ": " << x << " vs " << y;
  }
  return ::testing::AssertionSuccess();
}

// Every statistics dataset of the run layout (errors/<q>/<stat>, consistency/<b>).
std::vector<std::string> statistics_datasets(const h5::Group& root) {
  std::vector<std::string> names;
  const h5::Group errors = root.open_group("errors");
  for (const auto& q : errors.children())
    for (const char* stat : {"mean", "std", "rms", "sigma"}) names.push_back("errors/" + q + "/" + stat);
  const h5::Group consistency = root.open_group("consistency");
  for (const auto& b : consistency.children()) names.push_back("consistency/" + b);
  return names;
}

// ------------------------------------------------------------------ interrupts

// The stop latency a test asserts [s]. Wide: it must hold under ASan + UBSan
// on a machine busy with other work (1.87 s was measured so, against about
// 0.05 s in the Release build on an idle machine: docs/TESTING.md).
// A stop that hangs (the bug this guards against) takes forever, not 10 s.
constexpr double kStopLatencyBound = 10.0;

std::string signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal"; }

class InterruptMidRun : public ::testing::TestWithParam<int> {};

// A run of 100,000 trials is signalled after 1.5 s. It must exit with 130
// promptly, leave no temporary file, and either write nothing or a valid file
// holding exactly the first n trials (n > 0) in trial order, marked incomplete,
// whose statistics are those of a complete run of n trials, bit for bit.
TEST_P(InterruptMidRun, StopsPromptlyAndKeepsTheFinishedTrials) {
  const int sig = GetParam();
  TempDir dir;
  const fs::path out = dir / "run.h5";
  Child c({kNavmc, "run", scenario("interrupt.yaml"), "-o", out.string(), "--threads", "2"}, dir.path());
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(c.running()) << "the run finished before the signal: " << c.err();
  const auto t0 = Clock::now();
  c.signal(sig);
  const auto st = c.wait(60s);
  ASSERT_TRUE(st.has_value()) << "navmc did not stop within 60 s of " << signal_name(sig);
  const double latency = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("[ measured ] %s mid-run: exit %.3f s after the signal\n", signal_name(sig).c_str(), latency);
  RecordProperty("stop_latency_ms", static_cast<int>(std::lround(1e3 * latency)));
  EXPECT_LT(latency, kStopLatencyBound) << signal_name(sig) << " took " << latency << " s to stop the run";
  EXPECT_EQ(exit_code(*st), kExitInterrupted) << c.err();
  EXPECT_TRUE(temp_files(dir.path()).empty()) << temp_files(dir.path()).front();

  if (!fs::exists(out)) {  // allowed when no trial had finished
    EXPECT_NE(c.err().find("nothing written"), std::string::npos) << c.err();
    std::printf("[ measured ] no trial had finished: nothing written\n");
    return;
  }
  std::int64_t n = 0, in_stats = 0;
  {
    h5::File f = h5::File::open_read(out);
    const h5::Group& root = f.root();
    EXPECT_EQ(root.attr_int64("complete"), 0);
    EXPECT_EQ(root.attr_int64("trials_requested"), 100000);
    const h5::Int64Array trial = root.read_int64("trials/trial");
    const h5::Int64Array status = root.read_int64("trials/status");
    n = static_cast<std::int64_t>(trial.size());
    ASSERT_GT(n, 0);
    ASSERT_LT(n, 100000);
    for (std::int64_t i = 0; i < n; ++i) ASSERT_EQ(trial.data[static_cast<std::size_t>(i)], i) << "row " << i;
    const std::int64_t ok = std::count(status.data.begin(), status.data.end(), std::int64_t{0});
    in_stats = root.attr_int64("trials");
    EXPECT_EQ(in_stats, ok) << "root `trials` must count the trials in the statistics";
    EXPECT_EQ(root.open_group("summary").attr_int64("trials"), in_stats);
    EXPECT_EQ(static_cast<std::int64_t>(root.open_dataset("diverged").shape().at(0)), n - ok);
  }
  std::printf("[ measured ] %s mid-run: %lld finished trials kept (%lld in the statistics)\n",
              signal_name(sig).c_str(), static_cast<long long>(n), static_cast<long long>(in_stats));
  EXPECT_NE(c.err().find("first " + std::to_string(n) + " trials, marked incomplete"), std::string::npos) << c.err();

  // The same statistics as a complete run of the first n trials.
  const fs::path ref = dir / "ref.h5";
  const Finished r = run_navmc(
      {"run", scenario("interrupt.yaml"), "--trials", std::to_string(n), "-o", ref.string(), "--threads", "2", "--quiet"},
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File a = h5::File::open_read(out), b = h5::File::open_read(ref);
  EXPECT_EQ(b.root().attr_int64("complete"), 1);
  EXPECT_EQ(a.root().attr_int64("trials"), b.root().attr_int64("trials"));
  const auto names = statistics_datasets(b.root());
  ASSERT_FALSE(names.empty());
  for (const auto& name : names) EXPECT_TRUE(same_array(a.root().read(name), b.root().read(name))) << name;
  EXPECT_TRUE(same_array(a.root().read("trials/position_ned"), b.root().read("trials/position_ned")));
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptMidRun, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return signal_name(info.param); });

class InterruptInsideTrial : public ::testing::TestWithParam<int> {};

// One trial that takes several seconds, statistics epochs 2000 s of simulated
// time apart: the signal arrives inside the only trial, so nothing is written.
TEST_P(InterruptInsideTrial, StopsPromptlyAndWritesNothing) {
  const int sig = GetParam();
  TempDir dir;
  const fs::path out = dir / "run.h5";
  Child c({kNavmc, "run", scenario("long_trial.yaml"), "-o", out.string(), "--threads", "1"}, dir.path());
  std::this_thread::sleep_for(2500ms);
  ASSERT_TRUE(c.running()) << "the trial finished before the signal: " << c.err();
  const auto t0 = Clock::now();
  c.signal(sig);
  const auto st = c.wait(60s);
  ASSERT_TRUE(st.has_value()) << "navmc did not stop within 60 s of " << signal_name(sig);
  const double latency = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("[ measured ] %s inside a trial: exit %.3f s after the signal\n", signal_name(sig).c_str(), latency);
  RecordProperty("stop_latency_ms", static_cast<int>(std::lround(1e3 * latency)));
  EXPECT_LT(latency, kStopLatencyBound) << signal_name(sig) << " took " << latency << " s to stop the trial";
  EXPECT_EQ(exit_code(*st), kExitInterrupted) << c.err();
  EXPECT_FALSE(fs::exists(out)) << "an interrupted single trial must write nothing";
  EXPECT_TRUE(temp_files(dir.path()).empty());
  EXPECT_NE(c.err().find("nothing written"), std::string::npos) << c.err();
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptInsideTrial, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return signal_name(info.param); });

// A signal right after start (before or during truth generation): either the
// process had not yet installed its handler (killed by the signal, nothing
// created) or it stops with 130; never a file that does not open.
TEST(Interrupt, RightAfterStart) {
  TempDir dir;
  const fs::path out = dir / "run.h5";
  Child c({kNavmc, "run", scenario("interrupt.yaml"), "-o", out.string(), "--threads", "2"}, dir.path());
  std::this_thread::sleep_for(50ms);
  c.signal(SIGINT);
  const auto st = c.wait(20s);
  ASSERT_TRUE(st.has_value());
  const int code = exit_code(*st);
  EXPECT_TRUE(code == kExitInterrupted || code == 128 + SIGINT) << code << ": " << c.err();
  EXPECT_TRUE(temp_files(dir.path()).empty());
  if (fs::exists(out)) {
    h5::File f = h5::File::open_read(out);
    EXPECT_EQ(f.root().attr_int64("complete"), 0);
  }
}

// --------------------------------------------------------------- write failures

// An earlier result file, a rerun with --force whose output cannot be written
// (cmd: a shell command that execs navmc with the rerun's arguments "$0" run "$2"
// -o "$1" --force --quiet). The rerun must fail with one line naming the path,
// no crash, no temporary file left, and the earlier file byte for byte intact.
void expect_failed_rerun_keeps_earlier_file(const std::string& cmd, const std::string& label,
                                            std::initializer_list<int> codes) {
  TempDir dir;
  const fs::path out = dir / "result.h5";
  const Finished first = run_navmc({"run", scenario("small.yaml"), "-o", out.string(), "--quiet"}, dir);
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string before = slurp(out);
  ASSERT_FALSE(before.empty());

  Child c({"/bin/sh", "-c", cmd, kNavmc, out.string(), scenario("small.yaml")}, dir.path());
  const auto st = c.wait(120s);
  ASSERT_TRUE(st.has_value());
  const int code = exit_code(*st);
  const std::string err = c.err();
  std::printf("[ measured ] %s: exit %d: %s", label.c_str(), code, err.c_str());
  EXPECT_TRUE(std::find(codes.begin(), codes.end(), code) != codes.end()) << "exit " << code << ": " << err;
  EXPECT_EQ(line_count(err), 1) << err;
  EXPECT_NE(err.find(out.string()), std::string::npos) << "the message must name the path: " << err;
  EXPECT_EQ(slurp(out), before) << "the earlier result file changed";
  const auto left = temp_files(dir.path());
  EXPECT_TRUE(left.empty()) << "temporary file left behind: " << left.front();
  h5::File f = h5::File::open_read(out);
  EXPECT_EQ(f.root().attr_int64("complete"), 1);
}

// Full disk when the file is created: the temporary file beside the target is a
// symbolic link to /dev/full, so HDF5's first write (the superblock) fails with
// ENOSPC (no privileges needed; the shell execs navmc, which keeps its pid and so
// the temporary file's name). Found before any work: exit 2 (or 3).
TEST(WriteFailure, FullDiskAtCreationKeepsTheEarlierFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  expect_failed_rerun_keeps_earlier_file(
      "ln -s /dev/full \"$1.tmp.$$\" && exec \"$0\" run \"$2\" -o \"$1\" --force --quiet", "full disk at creation",
      {kExitBadInput, kExitRuntime});
}

// Full disk during the run: a file size limit (ulimit -f 16: 8 KiB in dash's
// 512-byte blocks, 16 KiB in bash's) with SIGXFSZ ignored makes every write past
// it fail with EFBIG, as ENOSPC would on a full disk; the file is created (its
// superblock is 96 bytes) and the statistics and per-trial data fail later. exit 3.
TEST(WriteFailure, FullDiskDuringTheRunKeepsTheEarlierFile) {
  expect_failed_rerun_keeps_earlier_file(
      "trap '' XFSZ; ulimit -f 16 && exec \"$0\" run \"$2\" -o \"$1\" --force --quiet", "full disk during the run",
      {kExitRuntime});
}

// The output directory vanishes while the run is in progress: once the first
// progress line shows trials running (the output file exists by then), the
// process is stopped, the directory removed, the process continued. Writes go
// to the unlinked file; the final rename fails: exit 3, with the path.
TEST(WriteFailure, DirectoryRemovedDuringTheRun) {
  TempDir dir;
  const fs::path sub = dir / "results";
  const fs::path out = sub / "result.h5";
  Child c({kNavmc, "run", scenario("interrupt.yaml"), "--trials", "40", "-o", out.string(), "--threads", "1"},
          dir.path());
  const auto limit = Clock::now() + 120s;
  while (c.err().find('%') == std::string::npos && c.running() && Clock::now() < limit)
    std::this_thread::sleep_for(5ms);
  c.signal(SIGSTOP);
  ASSERT_FALSE(temp_files(sub).empty()) << "no temporary file while running: " << c.err();
  fs::remove_all(sub);
  c.signal(SIGCONT);
  const auto st = c.wait(120s);
  ASSERT_TRUE(st.has_value());
  const int code = exit_code(*st);
  std::string err = c.err();
  if (const auto p = err.find("navmc: error"); p != std::string::npos) err = err.substr(p);  // after the progress
  std::printf("[ measured ] directory removed: exit %d: %s", code, err.c_str());
  EXPECT_EQ(code, kExitRuntime) << err;
  EXPECT_EQ(line_count(err), 1) << err;
  EXPECT_NE(err.find(out.string()), std::string::npos) << "the message must name the path: " << err;
  EXPECT_FALSE(fs::exists(sub));
}

// Without --force an existing file is refused before any work, untouched.
TEST(WriteFailure, ExistingFileRefusedWithoutForce) {
  TempDir dir;
  const fs::path out = dir / "result.h5";
  {
    std::ofstream f(out);
    f << "not an HDF5 file, but somebody's\n";
  }
  const Finished r = run_navmc({"run", scenario("small.yaml"), "-o", out.string()}, dir);
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out), "not an HDF5 file, but somebody's\n");
  EXPECT_TRUE(temp_files(dir.path()).empty());
}

// AtomicFile itself: a failed commit (its temporary file gone) throws naming
// both paths and leaves the target as it was; so does destruction without commit.
TEST(AtomicFile, FailedCommitLeavesTheTargetIntact) {
  TempDir dir;
  const fs::path target = dir / "target.h5";
  {
    std::ofstream f(target);
    f << "earlier\n";
  }
  {
    h5::AtomicFile f(target);
    f.root().write("x", std::vector<double>{1.0, 2.0, 3.0});
    fs::remove(f.temp_path());
    try {
      f.commit();
      ADD_FAILURE() << "commit succeeded without its temporary file";
    } catch (const h5::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(target.string()), std::string::npos) << what;
    }
  }
  EXPECT_EQ(slurp(target), "earlier\n");
  {
    h5::AtomicFile f(target);
    f.root().write("x", std::vector<double>{1.0});
  }  // no commit
  EXPECT_EQ(slurp(target), "earlier\n");
  EXPECT_TRUE(temp_files(dir.path()).empty());
}

// ------------------------------------------------------------------ divergence

// tests/reliability/diverge.yaml: some trials diverge (their errors leave the
// range of double), the others do not. The run completes with exit 0; each
// diverged trial is flagged in trials/status, listed with its epoch in /diverged,
// counted in the summary, warned about on stderr, and absent from the
// statistics, which equal the mean and RMS of the healthy trials' per-trial errors.
TEST(Divergence, DivergedTrialsAreFlaggedCountedAndExcluded) {
  TempDir dir;
  const fs::path out = dir / "diverge.h5";
  const Finished r = run_navmc({"run", scenario("diverge.yaml"), "-o", out.string(), "--threads", "2"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File f = h5::File::open_read(out);
  const h5::Group& root = f.root();
  EXPECT_EQ(root.attr_int64("complete"), 1);
  const h5::Int64Array trial = root.read_int64("trials/trial");
  const h5::Int64Array status = root.read_int64("trials/status");
  const std::size_t n = trial.size();
  ASSERT_EQ(n, 16u);
  std::vector<std::int64_t> diverged_trials;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(trial.data[i], static_cast<std::int64_t>(i));
    if (status.data[i] == 1) diverged_trials.push_back(static_cast<std::int64_t>(i));
  }
  const auto D = static_cast<std::int64_t>(diverged_trials.size());
  std::printf("[ measured ] %lld of %zu trials diverged\n", static_cast<long long>(D), n);
  // About half diverge: none or all of 16 has probability ~2^-15 (see the scenario).
  ASSERT_GE(D, 1) << "no trial diverged";
  ASSERT_LE(D, static_cast<std::int64_t>(n) - 1) << "every trial diverged";

  // Counted and recorded.
  EXPECT_EQ(root.attr_int64("trials"), static_cast<std::int64_t>(n) - D);
  EXPECT_EQ(root.open_group("summary").attr_int64("diverged_trials"), D);
  EXPECT_EQ(root.open_group("summary").attr_int64("trials"), static_cast<std::int64_t>(n) - D);
  const h5::Int64Array dv = root.read_int64("diverged");
  ASSERT_EQ(dv.shape, (h5::Shape{static_cast<hsize_t>(D), 2}));
  const h5::Array time = root.read("time");
  const h5::Array pos = root.read("trials/position_ned");  // N x K x 3
  const std::size_t K = time.size();
  ASSERT_EQ(pos.shape, (h5::Shape{n, K, 3}));
  for (std::int64_t j = 0; j < D; ++j) {
    const std::int64_t t = dv.data[static_cast<std::size_t>(2 * j)];
    const std::int64_t e = dv.data[static_cast<std::size_t>(2 * j + 1)];
    EXPECT_EQ(t, diverged_trials[static_cast<std::size_t>(j)]);
    ASSERT_GE(e, 1);  // epoch 0 holds the initial errors, which are sane
    ASSERT_LT(e, static_cast<std::int64_t>(K));
    // Warned about, naming the trial and the epoch.
    const std::string warning =
        "warning: trial " + std::to_string(t) + " diverged at statistics epoch " + std::to_string(e);
    EXPECT_NE(r.err.find(warning), std::string::npos) << warning << "\n" << r.err;
    // Finite before its epoch, nothing after it.
    const auto ti = static_cast<std::size_t>(t);
    for (std::size_t k = 0; k < static_cast<std::size_t>(e); ++k)
      for (std::size_t a = 0; a < 3; ++a) EXPECT_TRUE(std::isfinite(pos(ti, k, a))) << t << " " << k;
    for (std::size_t k = static_cast<std::size_t>(e) + 1; k < K; ++k)
      for (std::size_t a = 0; a < 3; ++a) EXPECT_TRUE(std::isnan(pos(ti, k, a))) << t << " " << k;
  }
  std::size_t warnings = 0;
  for (std::size_t p = r.err.find("warning: trial"); p != std::string::npos; p = r.err.find("warning: trial", p + 1))
    ++warnings;
  EXPECT_EQ(warnings, static_cast<std::size_t>(D));
  EXPECT_NE(r.out.find("diverged trials (excluded)"), std::string::npos) << r.out;

  // Excluded from the statistics: mean and RMS over the healthy trials, computed
  // here (scaled by the largest value, since the squares approach DBL_MAX).
  for (const char* q : {"position_ned", "velocity_ned", "attitude_ned"}) {
    const h5::Array x = root.read(std::string("trials/") + q);
    const h5::Array mean = root.read(std::string("errors/") + q + "/mean");
    const h5::Array rms = root.read(std::string("errors/") + q + "/rms");
    for (std::size_t k = 0; k < K; ++k) {
      for (std::size_t a = 0; a < 3; ++a) {
        double scale = 0.0;
        for (std::size_t i = 0; i < n; ++i)
          if (status.data[i] == 0) scale = std::max(scale, std::abs(x(i, k, a)));
        double sum = 0.0, sum_sq = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          if (status.data[i] != 0) continue;
          const double u = scale > 0.0 ? x(i, k, a) / scale : 0.0;
          sum += u;
          sum_sq += u * u;
        }
        const double m = static_cast<double>(n) - static_cast<double>(D);
        // Running means in the accumulator against plain sums here: both are within
        // a few n eps of the exact value, relative to the largest |x|.
        const double tol = 1e-12 * scale;
        EXPECT_NEAR(mean(k, a), scale * sum / m, tol) << q << " mean, epoch " << k << " axis " << a;
        EXPECT_NEAR(rms(k, a), scale * std::sqrt(sum_sq / m), tol) << q << " rms, epoch " << k << " axis " << a;
      }
    }
  }
}

}  // namespace
