// The consistency gate; see checks.hpp and docs/CONSISTENCY.md.
//
// Statistics (Bar-Shalom, Li, Kirubarajan 2001, sec. 5.4.2): at a consistent
// filter N * ANEES_k ~ chi-square(N n) for N trials of an n-dof block, so each
// epoch's ANEES lies in anees_interval(N_k, n, c) with probability c; the same
// for the per-update average NIS. The NIS of a consistent filter is white in
// time, so the mean over all M updates and N trials satisfies
// N M mean ~ chi-square(N M m) (exact for a linear Gaussian filter).
#include "analysis/metrics/checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "analysis/metrics/chi_square.hpp"
#include "analysis/metrics/epoch_statistics.hpp"
#include "analysis/metrics/format.hpp"

namespace navmc::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr int kListed = 5;              // failing epochs named per check
constexpr double kDefaultShare = 0.85;  // default gate: share of epochs inside

std::string nees_block_name(const std::string& block) { return block == "full" ? "nees" : "nees_" + block; }

// A check with no epoch to look at fails (a window outside the run, say).
void fail_no_epochs(CheckResult& r) {
  r.pass = false;
  r.measured = nan;
  r.measured_text = "no epochs";
  r.detail = "no epoch with data in the window";
}

std::string window_text(const CheckSpec& c) {
  if (c.window_start <= 0.0 && c.window_end < 0.0) return "";
  return " in [" + format_seconds(c.window_start) + ", " +
         (c.window_end < 0.0 ? std::string("end") : format_seconds(c.window_end)) + "]";
}

bool in_window(const CheckSpec& c, double t) {
  const double tol = 1e-9 * std::max(1.0, std::abs(t));
  return t >= c.window_start - tol && (c.window_end < 0.0 || t <= c.window_end + tol);
}

struct Failures {
  std::vector<double> times, values;
  void note(double t, double v) {
    if (static_cast<int>(times.size()) < kListed) {
      times.push_back(t);
      values.push_back(v);
    }
  }
};

// Share of the epochs inside anees_interval(count_k, dof, confidence).
void share_check(const CheckSpec& c, const Eigen::VectorXd& time, const Eigen::VectorXd& mean,
                 const Eigen::VectorXi& count, int dof, const char* statistic, CheckResult& r) {
  Failures f;
  std::vector<double> z;  // standardized averages, for the effective number of epochs
  const auto K = static_cast<std::size_t>(mean.size());
  const auto t_of = [&](std::size_t k) { return time[static_cast<Eigen::Index>(k)]; };
  const InsideTally t = tally_inside(
      {count.data(), K}, {mean.data(), K}, dof, c.confidence, [&](std::size_t k) { return in_window(c, t_of(k)); },
      [&](const EpochOutcome& o) {
        if (std::isfinite(o.mean)) z.push_back((o.mean - dof) / std::sqrt(2.0 * dof / o.count));
        if (!o.inside) f.note(t_of(o.epoch), o.mean);
      });
  r.bound = ">= " + format_percent(c.min_share);
  if (t.checked == 0) return fail_no_epochs(r);
  r.measured = t.share();
  r.pass = r.measured >= c.min_share;
  r.measured_text = format_percent(r.measured) + " of " + std::to_string(t.checked) + " epochs inside";
  const Interval b = anees_interval(t.count_max, dof, c.confidence);
  std::ostringstream d;
  d << statistic << " (" << dof << " dof) inside its " << format_percent(c.confidence) << " chi-square interval ["
    << format_number(b.lower) << ", " << format_number(b.upper) << "] for " << t.count_max << " trials";
  if (t.count_min != t.count_max) d << " (" << t.count_min << ".." << t.count_max << " trials per epoch)";
  d << "; outside: " << t.above << " above (covariance too small: overconfident), " << t.below
    << " below (too large: pessimistic)";
  // How much the share says: a consistent filter's share over K_eff independent
  // epochs is binomial(K_eff, confidence) / K_eff. A pass over few epochs is weak;
  // a failure is weighed by how likely a consistent filter is to be that far off.
  const double k_eff = effective_epochs(z);
  const int n_eff = static_cast<int>(std::lround(k_eff));
  d << "; about " << n_eff << " independent epochs (lag-1 autocorrelation)";
  if (r.pass) {
    const auto allowed = static_cast<int>(std::floor((1.0 - c.min_share) * n_eff + 1e-9));
    const double false_alarm = binomial_upper_tail(n_eff, 1.0 - c.confidence, allowed);
    if (false_alarm >= 0.01)
      d << ", few for this threshold: a consistent filter fails it with probability about "
        << format_percent(false_alarm) << " (lengthen the run)";
  } else {
    const auto seen = static_cast<int>(std::lround((1.0 - r.measured) * n_eff));
    d << "; a consistent filter is this far outside with probability about "
      << format_number(binomial_upper_tail(n_eff, 1.0 - c.confidence, seen - 1), 2);
  }
  r.detail = d.str();
  r.failing_times = f.times;
  r.failing_values = f.values;
}

void mean_nis_check(const CheckSpec& c, const EnsembleAccumulator& stats, CheckResult& r) {
  const Eigen::VectorXd mean = stats.mean_nis();
  const Eigen::VectorXd time = stats.nis_time();
  const Eigen::VectorXi count = stats.nis_count();
  const int dof = stats.layout().nis_dof;
  double sum = 0.0;  // sum of all NIS values in the window, slot by slot in order
  long long total = 0;
  int slots = 0;
  for (Eigen::Index j = 0; j < mean.size(); ++j) {
    if (count[j] == 0 || !in_window(c, time[j])) continue;
    sum += count[j] * mean[j];
    total += count[j];
    ++slots;
  }
  if (total == 0) {
    r.pass = false;
    r.measured = nan;
    r.measured_text = "no updates";
    r.bound = "inside its interval";
    r.detail = "no GNSS update with a NIS in the window";
    return;
  }
  if (total > std::numeric_limits<int>::max()) throw std::overflow_error("mean_nis check: too many NIS values");
  r.measured = sum / static_cast<double>(total);
  const Interval b = anees_interval(static_cast<int>(total), dof, c.confidence);
  r.pass = b.contains(r.measured);
  r.measured_text = format_number(r.measured, 5);
  r.bound = "in [" + format_number(b.lower, 5) + ", " + format_number(b.upper, 5) + "]";
  std::ostringstream d;
  d << "mean of " << total << " NIS values (" << slots << " update epochs, " << dof << " dof) inside its "
    << format_percent(c.confidence) << " chi-square interval, expected value " << dof;
  if (!r.pass)
    d << (r.measured > b.upper ? "; above: innovation covariance too small (overconfident)"
                               : "; below: innovation covariance too large (pessimistic)");
  r.detail = d.str();
  // The epochs that contribute most: the first updates whose own average NIS is
  // outside its per-update interval at the same confidence.
  if (!r.pass) {
    Failures f;
    for (Eigen::Index j = 0; j < mean.size(); ++j) {
      if (count[j] == 0 || !in_window(c, time[j])) continue;
      if (!anees_interval(count[j], dof, c.confidence).contains(mean[j])) f.note(time[j], mean[j]);
    }
    r.failing_times = f.times;
    r.failing_values = f.values;
  }
}

// The combined statistic of one epoch for an axis mode: RMS (sigma empty) or RMS/sigma.
// `each` is handled by the caller, component by component.
double combine(const CheckSpec& c, const RowMatrixXd& rms, const RowMatrixXd* sigma, Eigen::Index k, int component) {
  auto sum_sq = [&](const RowMatrixXd& m, std::initializer_list<Eigen::Index> idx) {
    double s = 0.0;
    for (Eigen::Index i : idx) s += m(k, i) * m(k, i);
    return s;
  };
  double num_sq = 0.0, den_sq = 1.0;
  switch (c.axis_mode) {
    case CheckSpec::Axis::each:
    case CheckSpec::Axis::component:
      num_sq = rms(k, component) * rms(k, component);
      if (sigma) den_sq = (*sigma)(k, component) * (*sigma)(k, component);
      break;
    case CheckSpec::Axis::horizontal:
      num_sq = sum_sq(rms, {0, 1});
      if (sigma) den_sq = sum_sq(*sigma, {0, 1});
      break;
    case CheckSpec::Axis::vertical:
      num_sq = sum_sq(rms, {2});
      if (sigma) den_sq = sum_sq(*sigma, {2});
      break;
    case CheckSpec::Axis::norm:
      num_sq = rms.row(k).squaredNorm();
      if (sigma) den_sq = sigma->row(k).squaredNorm();
      break;
  }
  return std::sqrt(num_sq / den_sq);  // NaN where no data; inf where sigma is 0
}

void rms_check(const CheckSpec& c, const EnsembleAccumulator& stats, CheckResult& r) {
  const EnsembleLayout& L = stats.layout();
  const int g = L.group_index(c.quantity);
  const GroupLayout& group = L.groups[static_cast<std::size_t>(g)];
  const RowMatrixXd rms = stats.rms(g);
  const bool ratio = c.kind == CheckSpec::Kind::rms_sigma_ratio;
  const RowMatrixXd sigma = ratio ? stats.sigma(g) : RowMatrixXd();
  std::vector<int> comps;
  if (c.axis_mode == CheckSpec::Axis::each) {
    for (int i = 0; i < group.dim; ++i) comps.push_back(i);
  } else {
    comps.push_back(c.axis_mode == CheckSpec::Axis::component ? c.axis : 0);
  }
  const std::string unit = ratio ? "" : " " + group.units;
  // Worst epoch: the largest RMS, or the ratio farthest outside [lo, hi] (on a log scale).
  double worst = nan, worst_score = -std::numeric_limits<double>::infinity(), lo_seen = nan, hi_seen = nan;
  int checked = 0, failed = 0;
  Failures f;
  for (Eigen::Index k = 0; k < rms.rows(); ++k) {
    const double t = L.time[static_cast<std::size_t>(k)];
    if (!in_window(c, t)) continue;
    bool epoch_failed = false, epoch_had_data = false;
    double epoch_worst = nan, epoch_score = -std::numeric_limits<double>::infinity();
    for (int i : comps) {
      const double v = combine(c, rms, ratio ? &sigma : nullptr, k, i);
      if (std::isnan(v)) continue;
      epoch_had_data = true;
      const bool ok = ratio ? (v >= c.ratio_lo && v <= c.ratio_hi) : v <= c.limit;
      const double score = ratio ? std::max(std::log(v / c.ratio_hi), std::log(c.ratio_lo / v)) : v;
      if (score > epoch_score || std::isnan(epoch_worst)) {
        epoch_score = score;
        epoch_worst = v;
      }
      lo_seen = std::isnan(lo_seen) ? v : std::min(lo_seen, v);
      hi_seen = std::isnan(hi_seen) ? v : std::max(hi_seen, v);
      epoch_failed = epoch_failed || !ok;
    }
    if (!epoch_had_data) continue;
    ++checked;
    if (epoch_score > worst_score || std::isnan(worst)) {
      worst_score = epoch_score;
      worst = epoch_worst;
    }
    if (epoch_failed) {
      ++failed;
      f.note(t, epoch_worst);
    }
  }
  r.bound = ratio ? "within [" + format_number(c.ratio_lo) + ", " + format_number(c.ratio_hi) + "]"
                  : "below " + format_number(c.limit) + unit;
  if (checked == 0) return fail_no_epochs(r);
  r.pass = failed == 0;
  r.measured = worst;
  std::ostringstream d;
  if (ratio) {
    r.measured_text = "from " + format_number(lo_seen) + " to " + format_number(hi_seen);
    d << "ensemble RMS / filter sigma of " << c.quantity << " (" << c.axis_name << ") at every one of " << checked
      << " epochs; worst " << format_number(worst);
    if (failed > 0) d << "; outside at " << failed << " epochs (above 1: overconfident, below 1: pessimistic)";
    // Sampling band of an honest filter, per component: RMS^2 / sigma^2 ~ chi2(N) / N.
    const double n = stats.trials();
    d << "; an honest filter's per-component ratio for " << stats.trials() << " trials is sqrt(chi2(N)/N), within ["
      << format_number(std::sqrt(chi2_quantile(0.0005, n) / n), 3) << ", "
      << format_number(std::sqrt(chi2_quantile(0.9995, n) / n), 3) << "] at 99.9% of epochs";
  } else {
    r.measured_text = "max " + format_number(worst) + unit;
    d << "ensemble RMS of " << c.quantity << " (" << c.axis_name << ") at every one of " << checked << " epochs";
    if (failed > 0) d << "; above the limit at " << failed << " epochs";
  }
  if (!ratio) d << "; " << stats.trials() << " trials";
  r.detail = d.str();
  r.failing_times = f.times;
  r.failing_values = f.values;
}

}  // namespace

std::string default_label(const CheckSpec& c) {
  std::ostringstream s;
  switch (c.kind) {
    case CheckSpec::Kind::nees_share:
      s << "nees " << c.quantity;
      break;
    case CheckSpec::Kind::nis_share:
      s << "nis";
      break;
    case CheckSpec::Kind::mean_nis:
      s << "mean_nis";
      break;
    case CheckSpec::Kind::rms_below:
      s << "rms " << c.quantity << " " << c.axis_name;
      break;
    case CheckSpec::Kind::rms_sigma_ratio:
      s << "rms_over_sigma " << c.quantity << " " << c.axis_name;
      break;
  }
  s << window_text(c);
  return s.str();
}

std::vector<CheckSpec> default_checks(bool has_gnss) {
  std::vector<CheckSpec> out;
  for (const char* block : {"position", "velocity", "attitude"}) {
    CheckSpec c;
    c.kind = CheckSpec::Kind::nees_share;
    c.quantity = block;
    c.min_share = kDefaultShare;
    c.confidence = kShareConfidence;
    c.label = default_label(c);
    out.push_back(c);
  }
  if (has_gnss) {
    CheckSpec c;
    c.kind = CheckSpec::Kind::mean_nis;
    c.quantity = "nis";
    c.confidence = kMeanNisConfidence;
    c.label = default_label(c);
    out.push_back(c);
  }
  return out;
}

std::string unavailable_reason(const CheckSpec& c, const EnsembleLayout& L) {
  switch (c.kind) {
    case CheckSpec::Kind::nees_share:
      if (L.nees_index(nees_block_name(c.quantity)) < 0) return "this run has no NEES block " + c.quantity;
      break;
    case CheckSpec::Kind::nis_share:
    case CheckSpec::Kind::mean_nis:
      if (L.nis_dof == 0) return "this run has no GNSS updates, hence no NIS (gnss disabled)";
      break;
    case CheckSpec::Kind::rms_below:
    case CheckSpec::Kind::rms_sigma_ratio: {
      const int g = L.group_index(c.quantity);
      if (g < 0) {
        std::string why = "this run has no error group " + c.quantity;
        if (!c.absent_hint.empty()) why += " (" + c.absent_hint + ")";
        return why;
      }
      const int dim = L.groups[static_cast<std::size_t>(g)].dim;
      if (c.axis_mode == CheckSpec::Axis::component && c.axis >= dim) return "axis outside the group";
      if ((c.axis_mode == CheckSpec::Axis::horizontal && dim < 2) || (c.axis_mode == CheckSpec::Axis::vertical && dim < 3))
        return "axis " + c.axis_name + " needs N, E, D components";
      break;
    }
  }
  // The window must hold at least one statistics epoch (NIS checks: an update
  // epoch, which depends on the outages; evaluate_checks reports that).
  bool any = false;
  for (double t : L.time) any = any || in_window(c, t);
  if (!any)
    return "the window holds no statistics epoch (the run has epochs from " +
           format_seconds(L.time.empty() ? 0.0 : L.time.front()) + " to " +
           format_seconds(L.time.empty() ? 0.0 : L.time.back()) + ")";
  return "";
}

std::vector<CheckResult> evaluate_checks(const std::vector<CheckSpec>& checks, const EnsembleAccumulator& stats) {
  std::vector<CheckResult> out;
  out.reserve(checks.size());
  const EnsembleLayout& L = stats.layout();
  const Eigen::VectorXd epoch_time =
      Eigen::Map<const Eigen::VectorXd>(L.time.data(), static_cast<Eigen::Index>(L.time.size()));
  for (const CheckSpec& c : checks) {
    CheckResult r;
    r.spec = c;
    const std::string why = unavailable_reason(c, L);
    if (!why.empty()) {
      r.pass = false;  // a gate that cannot measure does not pass
      r.measured = nan;
      r.measured_text = "not evaluated";
      r.bound = "-";
      r.detail = why;
      out.push_back(std::move(r));
      continue;
    }
    if (stats.trials() == 0) {
      r.pass = false;
      r.measured = nan;
      r.measured_text = "not evaluated";
      r.bound = "-";
      r.detail = "no trial in the statistics (all diverged?)";
      out.push_back(std::move(r));
      continue;
    }
    switch (c.kind) {
      case CheckSpec::Kind::nees_share: {
        const int b = L.nees_index(nees_block_name(c.quantity));
        share_check(c, epoch_time, stats.anees(b), stats.nees_count(b), L.nees[static_cast<std::size_t>(b)].dof,
                    ("ANEES " + c.quantity).c_str(), r);
        break;
      }
      case CheckSpec::Kind::nis_share:
        share_check(c, stats.nis_time(), stats.mean_nis(), stats.nis_count(), L.nis_dof, "average NIS", r);
        break;
      case CheckSpec::Kind::mean_nis:
        mean_nis_check(c, stats, r);
        break;
      case CheckSpec::Kind::rms_below:
      case CheckSpec::Kind::rms_sigma_ratio:
        rms_check(c, stats, r);
        break;
    }
    if (!stats.diverged().empty())
      r.detail += "; " + std::to_string(stats.diverged().size()) + " diverged trials excluded";
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace navmc::analysis
