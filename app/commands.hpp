// The navmc subcommands, callable from the CLI and from tests. Each returns
// the process exit status: 0 success, 1 a declared check failed, 2 bad input
// (nothing written), 3 a runtime failure (I/O), 130 interrupted.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/covariance.hpp"
#include "engine/scenario.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::app {

inline constexpr int kExitOk = 0, kExitCheckFailed = 1, kExitBadInput = 2, kExitRuntime = 3, kExitInterrupted = 130;

/// Prints "navmc: error: <msg>" as one line on stderr (newlines inside a
/// library's message become spaces).
void error_line(std::string msg);

struct RunCommand {
  std::string scenario;
  std::string output;                  // "" : results/<name>.h5
  std::optional<std::int64_t> trials;  // overrides `trials`
  std::optional<std::uint64_t> seed;   // overrides `seed`
  int threads = 0;                     // 0: all cores
  std::vector<std::string> set;        // key.path=value
  bool force = false;
  bool quiet = false;
  bool check = false;
};

struct AllanCommand {
  std::string scenario;
  std::string output;   // "" : results/<name>-allan.h5
  std::string duration;  // with a unit, e.g. "3 h"; "" : 3 h
  std::vector<std::string> set;
  bool force = false;
  bool quiet = false;
};

struct BudgetCommand {
  std::string scenario;
  std::string output;  // "" : results/<name>-budget.h5 (and .csv beside it)
  std::vector<std::string> set;
  bool force = false;
  bool quiet = false;
};

/// The output path of a command: `requested`, or `fallback` when empty. Throws
/// ConfigError (bad input, before any work) if it exists and !force, is a
/// directory, or its directory cannot be created.
std::filesystem::path prepare_output(const std::string& requested, const std::string& fallback, bool force);

/// The trajectory's truth at the IMU rate over the scenario's duration, or
/// false after one error line naming the scenario file (bad input, exit 2).
bool generate_truth_or_report(const engine::Scenario& s, const std::string& scenario_file, sim::Truth& truth);

/// The flag that SIGINT / SIGTERM set (installed by the CLI).
std::atomic<bool>& stop_flag();
void install_signal_handlers();

int cmd_run(const RunCommand& c);
int cmd_check(const std::string& scenario, const std::vector<std::string>& set);
int cmd_allan(const AllanCommand& c);
int cmd_budget(const BudgetCommand& c);

/// The budget's answer to "why is this filter overconfident?": of the
/// summary's rows (horizontal and vertical position, final and at their
/// largest; tilt and heading, final), the one with the largest true/filter
/// ratio above `above`, and its largest source (empty without the budget's
/// sources). None when no row is above.
struct BudgetCause {
  std::string source;  // scenario key path, as engine::error_sources names it
  double share = 0.0;  // of that row's true variance [%]
  double ratio = 0.0;  // true / filter sigma of that row
  std::string row;     // e.g. "heading, final"
};
std::optional<BudgetCause> largest_cause(const engine::CovarianceResult& r, double above = 1.0);
int cmd_plot(const std::string& result, const std::string& out_dir);

/// analysis/plot/navmc_plot.py of this tree (or $NAVMC_PLOT_SCRIPT), and a
/// string quoted for /bin/sh.
std::string plot_script();
std::string shell_quote(const std::string& s);

/// The Python interpreter that has h5py and matplotlib ("" if none; `missing`
/// then names the Debian packages to install).
std::string find_plot_python(std::string& missing);

}  // namespace navmc::app
