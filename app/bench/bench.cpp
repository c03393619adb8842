#include "app/bench/bench.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/strings.hpp"
#include "app/commands.hpp"
#include "app/run.hpp"
#include "config/filter_words.hpp"
#include "config/scenario.hpp"
#include "nav/core/cpu.hpp"
#include "engine/covariance.hpp"
#include "navmc/version.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::app {
namespace fs = std::filesystem;
using analysis::fmt;

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto p = line.find(':');
      if (p != std::string::npos) return line.substr(line.find_first_not_of(" \t", p + 1));
    }
  }
  return "unknown CPU";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

std::string build_flavour() {
  std::string s;
#if defined(__AVX2__)
  s += "AVX2";
#elif defined(__SSE2__)
  s += "SSE2";
#else
  s += "scalar";
#endif
#if defined(__FMA__)
  s += "+FMA";
#endif
  s += std::string(", kernels ") + nav::cpu::simd_name(nav::cpu::simd());
#if !defined(NDEBUG)
  s += ", assertions ON (not a Release build)";
#endif
  return s;
}

struct Timing {
  std::string states;
  int N = 0;
  int interval = 1;
  int threads = 1;
  std::int64_t trials = 0;
  std::int64_t steps = 0;     // IMU intervals per trial
  double best_wall = 0.0;     // [s]
  double ns_per_core = 0.0;   // [ns] per trial-epoch per core
};

struct MemoryRun {
  long trials = 0;
  long peak_rss_kb = -1;
  double wall = 0.0;
  int status = -1;
};

// Runs `navmc run ...` as a child process (this executable), quiet, and
// returns its peak resident set size from wait4's rusage.
MemoryRun memory_run(const std::vector<std::string>& args, long trials) {
  MemoryRun m;
  m.trials = trials;
  std::vector<char*> argv;
  std::vector<std::string> storage = args;
  storage.insert(storage.begin(), "navmc");
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) return m;
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) {
      dup2(devnull, STDOUT_FILENO);
      dup2(devnull, STDERR_FILENO);
    }
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) < 0) return m;
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  m.peak_rss_kb = ru.ru_maxrss;  // kilobytes on Linux
  return m;
}

// Covariance-interval accuracy: the same trials (same random streams) with
// covariance_interval = k and = 1; the ensemble statistics compared epoch by
// epoch. A change of the filter's P shows in sigma (its predicted standard
// deviation) and in the ANEES; a change of the estimates in the RMS error.
// Opens the CSV (creating its directory); false after printing the error.
bool open_csv(const fs::path& out, std::ofstream& csv) {
  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  csv.open(out);
  if (!csv) {
    std::fprintf(stderr, "navmc: error: %s: cannot write\n", out.string().c_str());
    return false;
  }
  return true;
}

// The --set overrides of a bench state variant: a filter.states word, then
// optional "+gauss_markov" (filter.bias_model: gauss_markov) and "+consider"
// (every eq. (4) term the state set does not estimate, as consider states),
// e.g. "biases+gauss_markov", "biases+consider".
std::vector<std::string> variant_overrides(const std::string& variant) {
  std::vector<std::string> parts;
  std::size_t at = 0;
  while (true) {
    const std::size_t plus = variant.find('+', at);
    parts.push_back(variant.substr(at, plus == std::string::npos ? std::string::npos : plus - at));
    if (plus == std::string::npos) break;
    at = plus + 1;
  }
  // Each variant says the whole state structure, whatever the scenario's filter has.
  nav::StateSet states = nav::StateSet::biases;
  for (const auto& w : words::kStates)
    if (w.text == parts[0]) states = w.value;
  std::string bias_model = "random_walk", consider = "[]";
  for (std::size_t i = 1; i < parts.size(); ++i) {
    if (parts[i] == "gauss_markov") {
      bias_model = "gauss_markov";
    } else if (parts[i] == "consider") {
      consider = words::consider_text(~nav::estimated_terms(states) & 7u);
    } else {
      throw std::invalid_argument("bench --states " + variant + ": unknown variant '" + parts[i] +
                                  "' (gauss_markov or consider)");
    }
  }
  std::vector<std::string> set{"filter.states=" + parts[0], "filter.bias_model=" + bias_model,
                               "filter.consider=" + consider};
  return set;
}

int accuracy_mode(const BenchCommand& c, const std::string& scenario, const std::string& date,
                  const std::string& machine, long cores) {
  std::vector<int> intervals;
  for (const int k : c.intervals.empty() ? std::vector<int>{10, 20, 50, 100} : c.intervals)
    if (k != 1) intervals.push_back(k);
  const std::vector<std::string> states = c.states.empty() ? std::vector<std::string>{"biases"} : c.states;
  const fs::path out = c.output == BenchCommand{}.output ? fs::path("results/bench-accuracy.csv") : fs::path(c.output);
  std::ofstream csv;
  if (!open_csv(out, csv)) return kExitBadInput;
  csv << "date,machine,cores,scenario,metric,states,covariance_interval,group,trials,value,unit\n";
  for (const std::string& st : states) {
    std::vector<std::string> set = c.set;
    for (const std::string& v : variant_overrides(st)) set.push_back(v);
    Scenario s1;
    try {
      std::vector<std::string> set1 = set;
      set1.push_back("filter.covariance_interval=1");
      s1 = load_scenario(scenario, set1);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "navmc: error: %s\n", e.what());
      return kExitBadInput;
    }
    const sim::Truth truth = sim::generate_truth(s1.trajectory, s1.imu.rate_hz, s1.duration);
    RunOptions opt;
    opt.quiet = true;
    opt.stop = &stop_flag();
    opt.trial_count = c.accuracy_trials > 0 ? c.accuracy_trials : s1.trials;
    std::printf("navmc bench --accuracy  (%s; %s, %ld cores)\n", date.c_str(), machine.c_str(), cores);
    std::printf("  scenario %s, states %s, %lld trials, %.0f s; reference covariance_interval = 1 (exact path)\n",
                s1.name.c_str(), st.c_str(), static_cast<long long>(opt.trial_count), s1.duration);
    const RunResult ref = run_monte_carlo(s1, truth, opt);
    if (!ref.complete) return kExitInterrupted;
    const analysis::EnsembleAccumulator& A = *ref.stats;
    const auto& L = A.layout();
    std::printf("  k=1: %.1f s wall\n", ref.seconds);
    std::printf("  %5s  %-14s  %14s  %14s  %14s  %14s\n", "k", "group", "max|dsigma|/sigma", "mean", "max|dRMS|/RMS",
                "mean");
    for (const int k : intervals) {
      std::vector<std::string> setk = set;
      setk.push_back("filter.covariance_interval=" + std::to_string(k));
      const Scenario sk = load_scenario(scenario, setk);
      const RunResult res = run_monte_carlo(sk, truth, opt);
      if (!res.complete) return kExitInterrupted;
      const analysis::EnsembleAccumulator& B = *res.stats;
      for (int g = 0; g < static_cast<int>(L.groups.size()); ++g) {
        const analysis::RowMatrixXd sa = A.sigma(g), sb = B.sigma(g), ra = A.rms(g), rb = B.rms(g);
        double smax = 0.0, ssum = 0.0, rmax = 0.0, rsum = 0.0;
        long n = 0;
        for (int i = 0; i < sa.rows(); ++i)
          for (int j = 0; j < sa.cols(); ++j) {
            if (!(sa(i, j) > 0.0) || !(ra(i, j) > 0.0) || !std::isfinite(sb(i, j)) || !std::isfinite(rb(i, j))) continue;
            const double ds = std::abs(sb(i, j) / sa(i, j) - 1.0), dr = std::abs(rb(i, j) / ra(i, j) - 1.0);
            smax = std::max(smax, ds);
            rmax = std::max(rmax, dr);
            ssum += ds;
            rsum += dr;
            ++n;
          }
        const double smean = n ? ssum / n : 0.0, rmean = n ? rsum / n : 0.0;
        std::printf("  %5d  %-14s  %14.2e  %14.2e  %14.2e  %14.2e\n", k, L.groups[g].name.c_str(), smax, smean, rmax,
                    rmean);
        auto row = [&](const char* metric, double v) {
          csv << '"' << date << "\",\"" << machine << "\"," << cores << ',' << s1.name << ',' << metric << ',' << st
              << ',' << k << ',' << L.groups[g].name << ',' << opt.trial_count << ',' << fmt("%.6g", v) << ",1\n";
        };
        row("sigma_max_rel_diff", smax);
        row("sigma_mean_rel_diff", smean);
        row("rms_max_rel_diff", rmax);
        row("rms_mean_rel_diff", rmean);
      }
      for (int b = 0; b < static_cast<int>(L.nees.size()); ++b) {
        const Eigen::VectorXd na = A.anees(b), nb = B.anees(b);
        double dmax = 0.0, ma = 0.0, mb = 0.0;
        long n = 0;
        for (int i = 0; i < na.size(); ++i) {
          if (!std::isfinite(na(i)) || !std::isfinite(nb(i))) continue;
          dmax = std::max(dmax, std::abs(nb(i) - na(i)) / L.nees[b].dof);
          ma += na(i);
          mb += nb(i);
          ++n;
        }
        if (n) {
          ma /= n;
          mb /= n;
        }
        std::printf("  %5d  %-14s  ANEES/dof: time-mean %.4f (k=1: %.4f), max |diff| %.2e; in 95%% bounds %.1f%% "
                    "(k=1: %.1f%%)\n",
                    k, L.nees[b].name.c_str(), mb / L.nees[b].dof, ma / L.nees[b].dof, dmax,
                    100.0 * B.nees_inside_share(b), 100.0 * A.nees_inside_share(b));
        csv << '"' << date << "\",\"" << machine << "\"," << cores << ',' << s1.name << ",anees_max_abs_diff_per_dof,"
            << st << ',' << k << ',' << L.nees[b].name << ',' << opt.trial_count << ',' << fmt("%.6g", dmax) << ",1\n";
      }
      std::printf("  %5d  wall %.1f s (k=1: %.1f s)\n", k, res.seconds, ref.seconds);
      std::fflush(stdout);
    }
  }
  std::printf("\n  CSV: %s\n", out.string().c_str());
  return kExitOk;
}

// --covariance: the cost of one covariance analysis against the scenario's
// Monte Carlo, all on one thread (best of --repeats each).
int covariance_mode(const BenchCommand& c, const std::string& scenario, const std::string& date,
                    const std::string& machine, long cores) {
  const Scenario s = load_scenario(scenario, c.set);
  engine::check_covariance_scenario(s);
  const sim::Truth truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
  std::ofstream csv;
  if (!open_csv(fs::path(c.output), csv)) return kExitBadInput;
  auto best_of = [&](auto&& f) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < c.repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      f();
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
  };
  std::size_t sources = 0;
  const double cov = best_of([&] { (void)engine::covariance_analysis(s, truth, {false}, &stop_flag()); });
  const double bud = best_of([&] { sources = engine::covariance_analysis(s, truth, {true}, &stop_flag()).sources.size(); });
  double mc = std::numeric_limits<double>::infinity();
  for (int r = 0; r < c.repeats; ++r) {
    RunOptions opt;
    opt.threads = 1;
    opt.quiet = true;
    opt.trial_count = c.trials_per_thread;
    opt.stop = &stop_flag();
    const RunResult res = run_monte_carlo(s, truth, opt);
    if (!res.complete) return kExitInterrupted;
    mc = std::min(mc, res.seconds);
  }
  const double mc1000 = mc * 1000.0 / c.trials_per_thread;
  const int N = nav::state_layout(s.filter.options).size;
  std::printf("navmc bench --covariance  (navmc %s, %s)\n", navmc::version, date.c_str());
  std::printf("  machine: %s, %ld cores online; build %s; one thread\n", machine.c_str(), cores, build_flavour().c_str());
  std::printf("  scenario: %s (%s), %d-state filter, %.0f s at %.0f Hz, %zu error sources\n", s.name.c_str(),
              scenario.c_str(), N, s.duration, s.imu.rate_hz, sources);
  std::printf("  %-44s %10s %12s\n", "", "seconds", "of 1000 MC");
  std::printf("  %-44s %10.3f %12s\n", ("Monte Carlo, 1000 trials (from " + std::to_string(c.trials_per_thread) + ")").c_str(),
              mc1000, "1");
  std::printf("  %-44s %10.3f %12s\n", "covariance analysis (true + filter covariance)", cov,
              ("1/" + fmt("%.0f", mc1000 / cov)).c_str());
  std::printf("  %-44s %10.3f %12s\n", "covariance analysis with the budget", bud,
              ("1/" + fmt("%.0f", mc1000 / bud)).c_str());
  csv << "date,machine,cores,scenario,metric,states,value,unit\n";
  auto row = [&](const char* metric, double v, const char* unit) {
    csv << '"' << date << "\",\"" << machine << "\"," << cores << ',' << s.name << ',' << metric << ',' << N << ','
        << fmt("%.6g", v) << ',' << unit << '\n';
  };
  row("monte_carlo_1000_trials_s", mc1000, "s");
  row("covariance_s", cov, "s");
  row("budget_s", bud, "s");
  row("covariance_fraction_of_monte_carlo", cov / mc1000, "1");
  row("budget_fraction_of_monte_carlo", bud / mc1000, "1");
  return kExitOk;
}

// The timing runs' CSV: one value per row, the run's date, machine and scenario on each.
struct TimingCsv {
  std::ofstream& csv;
  const std::string& date;
  const std::string& machine;
  long cores;
  const std::string& name;
  void row(const std::string& metric, const std::string& st, int k, int threads, long trials, double value,
           const std::string& unit) const {
    csv << '"' << date << "\",\"" << machine << "\"," << cores << ',' << name << ',' << metric << ',' << st << ','
        << k << ',' << threads << ',' << trials << ',' << fmt("%.6g", value) << ',' << unit << '\n';
  }
};

// The cost per trial-epoch of one state variant at one covariance interval, from 1 to
// max_threads threads (best of the repeats; `steps` IMU intervals per trial); a table line and
// its CSV rows. False when interrupted.
bool time_variant(const BenchCommand& c, const Scenario& s, const sim::Truth& truth, const std::string& st, int k,
                  std::int64_t steps, const TimingCsv& out) {
  const int N = nav::state_layout(s.filter.options).size;
  std::vector<Timing> per_thread;
  for (int t = 1; t <= c.max_threads; ++t) {
    Timing tm;
    tm.states = st;
    tm.N = N;
    tm.interval = k;
    tm.threads = t;
    tm.trials = static_cast<std::int64_t>(c.trials_per_thread) * t;
    tm.steps = steps;
    tm.best_wall = std::numeric_limits<double>::infinity();
    for (int r = 0; r < c.repeats; ++r) {
      RunOptions opt;
      opt.threads = t;
      opt.quiet = true;
      opt.trial_count = tm.trials;
      opt.stop = &stop_flag();
      const RunResult res = run_monte_carlo(s, truth, opt);
      if (!res.complete) return false;
      tm.best_wall = std::min(tm.best_wall, res.seconds);
    }
    tm.ns_per_core = tm.best_wall * t / (static_cast<double>(tm.trials) * static_cast<double>(steps)) * 1e9;
    per_thread.push_back(tm);
    out.row("ns_per_trial_epoch_per_core", st, k, t, static_cast<long>(tm.trials), tm.ns_per_core, "ns");
  }
  const Timing& one = per_thread.front();
  const Timing& last = per_thread.back();
  const double speedup = (static_cast<double>(last.trials) / last.best_wall) /
                         (static_cast<double>(one.trials) / one.best_wall);
  const double rtf = 1e9 / (one.ns_per_core * s.imu.rate_hz);
  const double hour = one.ns_per_core * 1e-9 * 3600.0 * s.imu.rate_hz;
  if (c.max_threads > 1)
    out.row("speedup_1_to_" + std::to_string(c.max_threads) + "_threads", st, k, c.max_threads,
            static_cast<long>(last.trials), speedup, "x");
  out.row("realtime_factor_per_core", st, k, 1, static_cast<long>(one.trials), rtf, "x");
  out.row("one_hour_trial_core_seconds", st, k, 1, static_cast<long>(one.trials), hour, "s");
  std::printf("  %-28s %5d %4d  %14.0f  %16s  %9s  %14.0f  %12.3f\n", st.c_str(), N, k, one.ns_per_core,
              c.max_threads > 1 ? fmt("%.0f", last.ns_per_core).c_str() : "-",
              c.max_threads > 1 ? fmt("%.2fx", speedup).c_str() : "-", rtf, hour);
  std::fflush(stdout);
  return true;
}

// The peak memory of `navmc run` for each trial count, in child processes.
void memory_runs(const BenchCommand& c, const std::string& scenario, const Scenario& base,
                 const std::vector<long>& rss_trials, long cores, const TimingCsv& out) {
  std::printf("\n  peak memory of `navmc run` (child processes; duration %s, per-trial output off, all cores):\n",
              c.rss_duration.c_str());
  std::printf("  %10s  %14s  %10s\n", "trials", "peak RSS [MB]", "wall [s]");
  const fs::path tmp = fs::temp_directory_path() / ("navmc-bench-" + std::to_string(getpid()) + ".h5");
  std::vector<MemoryRun> runs;
  for (const long n : rss_trials) {
    std::vector<std::string> args = {"run", scenario, "--trials", std::to_string(n), "--quiet", "--force", "-o",
                                     tmp.string(), "--set", "duration=" + c.rss_duration, "--set",
                                     "output.per_trial=false"};
    for (const auto& kv : c.set) {
      args.push_back("--set");
      args.push_back(kv);
    }
    if (!base.gnss.outages.empty()) {  // outages may fall outside the shortened run; memory does not depend on them
      args.push_back("--set");
      args.push_back("gnss.outages=[]");
    }
    const MemoryRun m = memory_run(args, n);
    runs.push_back(m);
    if (m.status != 0) {
      std::printf("  %10ld  %14s  %10.1f   (navmc run exited with %d)\n", n, "failed", m.wall, m.status);
      continue;
    }
    std::printf("  %10ld  %14.1f  %10.1f\n", n, m.peak_rss_kb / 1024.0, m.wall);
    out.row("peak_rss", "", base.filter.options.covariance_interval, static_cast<int>(cores), n, m.peak_rss_kb / 1024.0, "MB");
    out.row("memory_run_wall", "", base.filter.options.covariance_interval, static_cast<int>(cores), n, m.wall, "s");
  }
  std::error_code ec;
  fs::remove(tmp, ec);
  if (runs.size() >= 2 && runs.front().status == 0 && runs.back().status == 0)
    std::printf("  growth from %ld to %ld trials: %+.1f MB\n", runs.front().trials, runs.back().trials,
                (runs.back().peak_rss_kb - runs.front().peak_rss_kb) / 1024.0);
}

// One of the other modes (--covariance, --accuracy); a failure to load is bad input.
int other_mode(int (*mode)(const BenchCommand&, const std::string&, const std::string&, const std::string&, long),
               const BenchCommand& c, const std::string& scenario, const std::string& date, const std::string& machine,
               long cores) {
  try {
    return mode(c, scenario, date, machine, cores);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "navmc: error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

int cmd_bench(const BenchCommand& c) {
  const std::string scenario =
      c.scenario.empty() ? std::string(NAVMC_DEFAULT_SCENARIO_DIR) + "/default.yaml" : c.scenario;
  const std::vector<int> intervals = c.intervals.empty() ? std::vector<int>{1, 10, 20} : c.intervals;
  const std::vector<std::string> states =
      c.states.empty() ? std::vector<std::string>{"biases", "scale_factors", "cross_couplings", "biases+gauss_markov",
                                                  "biases+consider", "biases+gauss_markov+consider"}
                       : c.states;
  const std::vector<long> rss_trials = c.rss_trials.empty() ? std::vector<long>{1000, 10000} : c.rss_trials;
  if (c.trials_per_thread < 1 || c.repeats < 1 || c.max_threads < 1) {
    std::fprintf(stderr, "navmc: error: bench: --trials, --repeats and --threads must be >= 1\n");
    return kExitBadInput;
  }
  const std::string date = utc_now(), machine = cpu_model();
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (c.covariance) return other_mode(covariance_mode, c, scenario, date, machine, cores);
  if (c.accuracy) return other_mode(accuracy_mode, c, scenario, date, machine, cores);

  Scenario base;
  sim::Truth truth;
  double truth_ns = 0.0;
  try {
    base = load_scenario(scenario, c.set);
    const auto t0 = std::chrono::steady_clock::now();
    truth = sim::generate_truth(base.trajectory, base.imu.rate_hz, base.duration);
    truth_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
               static_cast<double>(truth.epochs());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "navmc: error: %s\n", e.what());
    return kExitBadInput;
  }
  fs::path out(c.output);
  std::ofstream csv;
  if (!open_csv(out, csv)) return kExitBadInput;

  std::printf("navmc bench  (navmc %s, %s)\n", navmc::version, date.c_str());
  std::printf("  machine: %s, %ld cores online; build %s\n", machine.c_str(), cores, build_flavour().c_str());
  std::printf("  scenario: %s (%s), %.0f s at %.0f Hz = %lld trial-epochs per trial; discretization %s\n",
              base.name.c_str(), scenario.c_str(), base.duration, base.imu.rate_hz,
              static_cast<long long>(base.imu_steps()),
              std::string(words::text_of(base.filter.options.discretization)).c_str());
  std::printf("  truth (shared by all trials): %.0f ns per epoch, generated once\n", truth_ns);
  std::printf("  each point: best of %d runs of %d trials per thread; per core = wall x threads / trial-epochs\n\n",
              c.repeats, c.trials_per_thread);
  std::fflush(stdout);

  csv << "date,machine,cores,scenario,metric,states,covariance_interval,threads,trials,value,unit\n";
  const TimingCsv rows{csv, date, machine, cores, base.name};
  rows.row("truth_ns_per_epoch", "", 0, 1, 0, truth_ns, "ns");

  std::printf("  %-28s %5s %4s  %14s  %16s  %9s  %14s  %12s\n", "states", "N", "k", "ns/epoch 1 thr",
              "ns/epoch/core 2 thr", "speed-up", "real-time x/core", "1 h trial [s]");
  for (const std::string& st : states) {
    for (const int k : intervals) {
      std::vector<std::string> set = c.set;
      Scenario s;
      try {
        for (const std::string& v : variant_overrides(st)) set.push_back(v);
        set.push_back("filter.covariance_interval=" + std::to_string(k));
        s = load_scenario(scenario, set);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "navmc: error: %s\n", e.what());
        return kExitBadInput;
      }
      if (!time_variant(c, s, truth, st, k, base.imu_steps(), rows)) return kExitInterrupted;
    }
  }
  if (!c.no_rss) memory_runs(c, scenario, base, rss_trials, cores, rows);
  std::printf("\n  CSV: %s\n", out.string().c_str());
  return kExitOk;
}

}  // namespace navmc::app
