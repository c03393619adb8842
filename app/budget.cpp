// navmc budget: the covariance analysis and error budget of a scenario's
// filter (engine/covariance.hpp) to HDF5 and a CSV of the final budget
// (study/budget_file.hpp), and a summary on the terminal.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/io/h5.hpp"
#include "analysis/io/temp_file.hpp"
#include "app/commands.hpp"
#include "config/node.hpp"
#include "config/scenario.hpp"
#include "engine/covariance.hpp"
#include "sim/trajectory/trajectory.hpp"
#include "study/budget_file.hpp"

namespace navmc::app {
namespace fs = std::filesystem;

namespace {

using engine::CovarianceQuantity;
using engine::CovarianceResult;
using engine::ErrorGroup;

// Each source's share of a sum of components' variances at epoch k, largest first.
std::vector<std::pair<std::string, double>> shares(const CovarianceResult& r, const CovarianceQuantity& q, int k,
                                                   const std::vector<int>& components) {
  std::vector<std::pair<std::string, double>> out;
  double total = 0.0;
  for (int c : components) total += q.true_sigma(k, c) * q.true_sigma(k, c);
  for (std::size_t s = 0; s < r.sources.size(); ++s) {
    double v = 0.0;
    for (int c : components) v += q.budget[s](k, c);
    out.push_back({r.sources[s], total > 0.0 ? 100.0 * v / total : 0.0});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

double rss(const Eigen::MatrixXd& m, int k, const std::vector<int>& components) {
  double v = 0.0;
  for (int c : components) v += m(k, c) * m(k, c);
  return std::sqrt(v);
}

int argmax_rss(const Eigen::MatrixXd& m, const std::vector<int>& comps) {
  int best = 0;
  double v = -1.0;
  for (int k = 0; k < m.rows(); ++k)
    if (rss(m, k, comps) > v) {
      v = rss(m, k, comps);
      best = k;
    }
  return best;
}

// One row of the summary: a quantity's components at one epoch.
struct SummaryRow {
  const char* label;
  const CovarianceQuantity* q;
  int k;
  std::vector<int> comps;
  double scale;
  const char* unit;
  double ratio() const {
    const double f = rss(q->filter_sigma, k, comps);
    return f > 0.0 ? rss(q->true_sigma, k, comps) / f : 0.0;
  }
};

// The summary's rows: horizontal and vertical position (final and at their
// largest true sigma), tilt and heading (final).
std::vector<SummaryRow> summary_rows(const CovarianceResult& r) {
  std::vector<SummaryRow> rows;
  const int K = static_cast<int>(r.time.size()) - 1;
  if (K < 0) return rows;
  if (const CovarianceQuantity* p = r.find(ErrorGroup::position_ned)) {
    rows.push_back({"horizontal, final", p, K, {0, 1}, 1.0, "m"});
    rows.push_back({"horizontal, maximum", p, argmax_rss(p->true_sigma, {0, 1}), {0, 1}, 1.0, "m"});
    rows.push_back({"vertical, final", p, K, {2}, 1.0, "m"});
    rows.push_back({"vertical, maximum", p, argmax_rss(p->true_sigma, {2}), {2}, 1.0, "m"});
  }
  if (const CovarianceQuantity* a = r.find(ErrorGroup::attitude_ned)) {
    constexpr double deg = 180.0 / 3.14159265358979323846;
    rows.push_back({"tilt, final", a, K, {0, 1}, deg, "deg"});
    rows.push_back({"heading, final", a, K, {2}, deg, "deg"});
  }
  return rows;
}

void print_line(const CovarianceResult& r, const SummaryRow& row) {
  const CovarianceQuantity& q = *row.q;
  const double t = rss(q.true_sigma, row.k, row.comps), f = rss(q.filter_sigma, row.k, row.comps);
  std::printf("  %-22s %8.0f s %12.4g %12.4g %10.3f   %s\n", row.label, r.time[static_cast<std::size_t>(row.k)],
              t * row.scale, f * row.scale, row.ratio(), row.unit);
  if (r.sources.empty()) return;
  const auto sh = shares(r, q, row.k, row.comps);
  std::printf("  %-22s ", "");
  for (std::size_t i = 0; i < sh.size() && i < 5; ++i) std::printf("%s%s %.1f%%", i ? ", " : "", sh[i].first.c_str(), sh[i].second);
  std::printf("\n");
}

void print_budget_summary(const engine::Scenario& s, const CovarianceResult& r, double seconds,
                          const fs::path& out, const fs::path& csv) {
  std::printf("\nnavmc budget: %s  (%d-state filter, %d GNSS fixes, %zu error sources, %.2f s)\n", s.name.c_str(),
              r.state_size, r.updates, r.sources.size(), seconds);
  std::printf("  %-22s %10s %12s %12s %10s\n", "1-sigma", "at", "true", "filter", "true/filter");
  for (const SummaryRow& row : summary_rows(r)) print_line(r, row);
  std::printf("  (true/filter above 1: the filter is overconfident; shares are of the true variance)\n");
  std::printf("  results: %s\n  budget table: %s\n", out.string().c_str(), csv.string().c_str());
}

}  // namespace

std::optional<BudgetCause> largest_cause(const CovarianceResult& r, double above) {
  std::optional<BudgetCause> best;
  for (const SummaryRow& row : summary_rows(r)) {
    const double ratio = row.ratio();
    if (!(ratio > above) || (best && ratio <= best->ratio)) continue;
    best = BudgetCause{"", 0.0, ratio, row.label};
    if (!r.sources.empty()) {
      const auto sh = shares(r, *row.q, row.k, row.comps);
      best->source = sh.front().first;
      best->share = sh.front().second;
    }
  }
  return best;
}

int cmd_budget(const BudgetCommand& c) {
  fs::path out, csv;
  engine::Scenario s;
  try {
    s = load_scenario(c.scenario, c.set);
    try {
      engine::check_covariance_scenario(s);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(c.scenario + ": " + e.what());
    }
    out = prepare_output(c.output, "results/" + s.name + "-budget.h5", c.force);
    csv = fs::path(out).replace_extension(".csv");
    if (fs::exists(csv) && !c.force) throw ConfigError(csv.string() + ": output file exists (use --force to overwrite)");
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  }
  try {
    std::optional<analysis::h5::AtomicFile> file;
    try {
      file.emplace(out);
    } catch (const std::exception& e) {
      error_line(out.string() + ": cannot write output: " + e.what());
      return kExitBadInput;
    }
    sim::Truth truth;
    if (!generate_truth_or_report(s, c.scenario, truth)) return kExitBadInput;
    const auto t0 = std::chrono::steady_clock::now();
    const CovarianceResult r = engine::covariance_analysis(s, truth, {}, &stop_flag());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.interrupted) {
      error_line("interrupted; nothing written");
      return kExitInterrupted;
    }
    write_budget_file(file->root(), s, r);
    file->commit();
    analysis::io::write_text_atomically(csv, budget_csv(r));  // the final budget table beside it
    if (!c.quiet) print_budget_summary(s, r, seconds, out, csv);
    return kExitOk;
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
}

}  // namespace navmc::app
