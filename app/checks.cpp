// The consistency gate; see checks.hpp and README "Consistency checks".
//
// Statistics (Bar-Shalom, Li, Kirubarajan 2001, sec. 5.4.2): at a consistent
// filter N * ANEES_k ~ chi-square(N n) for N trials of an n-dof block, so each
// epoch's ANEES lies in anees_interval(N_k, n, c) with probability c; the same
// for the per-update average NIS. The NIS of a consistent filter is white in
// time, so the mean over all M updates and N trials satisfies
// N M mean ~ chi-square(N M m) (exact for a linear Gaussian filter).
#include "app/checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "analysis/metrics/chi_square.hpp"

namespace navmc::app {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr int kListed = 5;                 // failing epochs named per check
constexpr double kDefaultShare = 0.85;     // default gate: share of epochs inside
constexpr double kShareConfidence = 0.95;  // interval of nees/nis shares
constexpr double kMeanNisConfidence = 0.999;  // interval of the overall mean NIS (README)

// ------------------------------------------------------------ what may be checked

struct GroupInfo {
  const char* name;
  Dim dim;        // of the `below:` limit
  bool ned;       // components N, E, D (horizontal/vertical allowed)
  const char* requires_states;  // "" : always estimated
};

constexpr GroupInfo kGroups[] = {
    {"position_ned", dims::length, true, ""},
    {"velocity_ned", dims::velocity, true, ""},
    {"attitude_ned", dims::angle, true, ""},
    {"accel_bias", dims::acceleration, false, ""},
    {"gyro_bias", dims::angular_rate, false, ""},
    {"accel_scale_factor", dims::none, false, "scale_factors or cross_couplings"},
    {"gyro_scale_factor", dims::none, false, "scale_factors or cross_couplings"},
    {"accel_cross_coupling", dims::none, false, "cross_couplings"},
    {"gyro_cross_coupling", dims::none, false, "cross_couplings"},
};

const GroupInfo* find_group(const std::string& name) {
  for (const GroupInfo& g : kGroups)
    if (name == g.name) return &g;
  return nullptr;
}

std::vector<std::string> component_labels(const GroupInfo& g) {
  if (g.ned) return {"N", "E", "D"};
  if (std::string(g.name).find("cross_coupling") != std::string::npos)
    return {"xy", "xz", "yx", "yz", "zx", "zy"};
  return {"x", "y", "z"};
}

std::string nees_block_name(const std::string& block) { return block == "full" ? "nees" : "nees_" + block; }

// A check with no epoch to look at fails (a window outside the run, say).
void fail_no_epochs(CheckResult& r) {
  r.pass = false;
  r.measured = nan;
  r.measured_text = "no epochs";
  r.detail = "no epoch with data in the window";
}

// ------------------------------------------------------------ formatting

std::string num(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * share);
  return buf;
}

std::string seconds(double t) { return num(t, 6) + " s"; }

std::string window_text(const CheckSpec& c) {
  if (c.window_start <= 0.0 && c.window_end < 0.0) return "";
  return " in [" + seconds(c.window_start) + ", " + (c.window_end < 0.0 ? std::string("end") : seconds(c.window_end)) +
         "]";
}

std::string where_of(const Node& n) {
  const Origin& o = n.origin();
  std::string w = o.file.empty() ? std::string("<input>") : o.file;
  if (o.line > 0) w += ":" + std::to_string(o.line);
  return w + ": " + n.path();
}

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

// ------------------------------------------------------------ parsing

void parse_window(const Node& item, CheckSpec& c) {
  const auto w = item.get("window");
  if (!w) return;
  w->expect_map();
  w->check_keys({"start", "end"});
  if (auto s = w->get("start")) c.window_start = s->quantity_in(dims::time, 0.0, 30 * 86400.0);
  if (auto e = w->get("end")) {
    c.window_end = e->quantity_in(dims::time, 0.0, 30 * 86400.0);
    if (!(c.window_end > c.window_start)) e->fail("window end must be after its start");
  }
}

void parse_confidence(const Node& item, CheckSpec& c, double fallback) {
  c.confidence = fallback;
  if (auto k = item.get("confidence")) {
    c.confidence = k->quantity_in(dims::none, 0.0, 1.0, true);
    if (!(c.confidence < 1.0)) k->fail("confidence must be below 1");
  }
}

void parse_axis(const Node& item, const GroupInfo& g, CheckSpec& c) {
  const auto a = item.get("axis");
  if (!a) return;  // each
  const std::string word = a->string();
  const std::vector<std::string> labels = component_labels(g);
  std::vector<std::string> choices = labels;
  if (g.ned) {
    choices.emplace_back("horizontal");
    choices.emplace_back("vertical");
  }
  choices.emplace_back("norm");
  choices.emplace_back("each");
  c.axis_name = word;
  c.axis = -1;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (word == labels[i]) {
      c.axis_mode = CheckSpec::Axis::component;
      c.axis = static_cast<int>(i);
      return;
    }
  if (g.ned && word == "horizontal") {
    c.axis_mode = CheckSpec::Axis::horizontal;
  } else if (g.ned && word == "vertical") {
    c.axis_mode = CheckSpec::Axis::vertical;
  } else if (word == "norm") {
    c.axis_mode = CheckSpec::Axis::norm;
  } else if (word == "each") {
    c.axis_mode = CheckSpec::Axis::each;
  } else {
    std::string list;
    for (const auto& ch : choices) list += (list.empty() ? "" : ", ") + ch;
    const std::string near = closest_match(word, choices);
    a->fail("'" + word + "' is not an axis of " + g.name + ": " + list +
            (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
}

const GroupInfo& parse_group(const Node& n) {
  const std::string name = n.string();
  if (const GroupInfo* g = find_group(name)) return *g;
  std::vector<std::string> all;
  for (const GroupInfo& g : kGroups) all.emplace_back(g.name);
  std::string list;
  for (const auto& a : all) list += (list.empty() ? "" : ", ") + a;
  std::string near = closest_match(name, all);
  for (const auto& a : all)  // "position" for "position_ned"
    if (near.empty() && !name.empty() && a.rfind(name, 0) == 0) near = a;
  n.fail("unknown error group '" + name + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
         "; groups: " + list);
}

double parse_share(const Node& item) {
  return item["inside_share"].quantity_in(dims::none, 0.0, 1.0);
}

CheckSpec parse_one(const Node& item) {
  if (!item.is_map()) item.fail("a check is a map, e.g. {nees: position, inside_share: 0.9}");
  static const std::vector<std::string> kinds{"nees", "nis", "mean_nis", "rms", "rms_over_sigma"};
  std::vector<std::string> present;
  for (const auto& k : item.keys())
    if (std::find(kinds.begin(), kinds.end(), k) != kinds.end()) present.push_back(k);
  if (present.size() != 1) {
    if (present.empty()) {
      // An unknown key is the likelier mistake ("nee: position"): name it.
      item.check_keys({"nees", "nis", "mean_nis", "rms", "rms_over_sigma", "inside_share", "confidence", "axis",
                       "below", "within", "window", "name"});
      item.fail("a check needs one of the keys nees, nis, mean_nis, rms, rms_over_sigma");
    }
    item.fail("a check has exactly one of the keys nees, nis, mean_nis, rms, rms_over_sigma; this one has " +
              present[0] + " and " + present[1]);
  }
  const std::string kind = present[0];
  CheckSpec c;
  c.where = where_of(item);
  if (kind == "nees") {
    item.check_keys({"nees", "inside_share", "confidence", "window", "name"});
    c.kind = CheckSpec::Kind::nees_share;
    c.quantity = item["nees"].choice({"position", "velocity", "attitude", "full"});
    c.min_share = parse_share(item);
    parse_confidence(item, c, kShareConfidence);
  } else if (kind == "nis") {
    item.check_keys({"nis", "inside_share", "confidence", "window", "name"});
    c.kind = CheckSpec::Kind::nis_share;
    if (!item["nis"].boolean()) item["nis"].fail("nis: false declares no check; remove the item");
    c.quantity = "nis";
    c.min_share = parse_share(item);
    parse_confidence(item, c, kShareConfidence);
  } else if (kind == "mean_nis") {
    item.check_keys({"mean_nis", "confidence", "window", "name"});
    c.kind = CheckSpec::Kind::mean_nis;
    (void)item["mean_nis"].choice({"inside"});
    c.quantity = "nis";
    parse_confidence(item, c, kMeanNisConfidence);
  } else if (kind == "rms") {
    item.check_keys({"rms", "axis", "below", "window", "name"});
    c.kind = CheckSpec::Kind::rms_below;
    const GroupInfo& g = parse_group(item["rms"]);
    c.quantity = g.name;
    parse_axis(item, g, c);
    c.limit = item["below"].quantity_in(g.dim, 0.0, std::numeric_limits<double>::max(), true);
  } else {
    item.check_keys({"rms_over_sigma", "axis", "within", "window", "name"});
    c.kind = CheckSpec::Kind::rms_sigma_ratio;
    const GroupInfo& g = parse_group(item["rms_over_sigma"]);
    c.quantity = g.name;
    parse_axis(item, g, c);
    const Node w = item["within"];
    if (!w.is_sequence() || w.size() != 2) w.fail("within is a list of two ratios [low, high], e.g. [0.7, 1.3]");
    c.ratio_lo = w.at(0).quantity_in(dims::none, 0.0, 1e6);
    c.ratio_hi = w.at(1).quantity_in(dims::none, 0.0, 1e6, true);
    if (!(c.ratio_hi > c.ratio_lo)) w.fail("within: the high ratio must exceed the low one");
  }
  parse_window(item, c);
  if (auto n = item.get("name")) {
    c.label = n->string();
    if (c.label.empty()) n->fail("name must not be empty");
  } else {
    c.label = default_label(c);
  }
  return c;
}

// ------------------------------------------------------------ evaluation helpers

bool in_window(const CheckSpec& c, double t) {
  const double tol = 1e-9 * std::max(1.0, std::abs(t));
  return t >= c.window_start - tol && (c.window_end < 0.0 || t <= c.window_end + tol);
}

// Why a check cannot be evaluated on this layout ("" if it can).
std::string unavailable(const CheckSpec& c, const analysis::EnsembleLayout& L) {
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
        const GroupInfo* info = find_group(c.quantity);
        std::string why = "this run has no error group " + c.quantity;
        if (info != nullptr && *info->requires_states != '\0')
          why += std::string(" (estimated only with filter.states: ") + info->requires_states + ")";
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
    return "the window holds no statistics epoch (the run has epochs from " + seconds(L.time.empty() ? 0.0 : L.time.front()) +
           " to " + seconds(L.time.empty() ? 0.0 : L.time.back()) + ")";
  return "";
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

// How many independent epochs a series of epoch averages is worth: the ANEES of
// neighbouring epochs is correlated (the errors are), and the share of epochs
// inside the interval varies with the number of independent epochs, not with
// K. Rough and conservative: from the lag-1 autocorrelation rho of the
// standardized averages z_k = (m_k - dof) / sqrt(2 dof / n_k), as for an AR(1)
// series, K_eff = K (1 - rho) / (1 + rho).
double effective_epochs(const std::vector<double>& z) {
  const auto K = static_cast<double>(z.size());
  if (z.size() < 3) return K;
  double mean = 0.0;
  for (double v : z) mean += v;
  mean /= K;
  double c0 = 0.0, c1 = 0.0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    c0 += (z[k] - mean) * (z[k] - mean);
    if (k + 1 < z.size()) c1 += (z[k] - mean) * (z[k + 1] - mean);
  }
  if (!(c0 > 0.0) || !std::isfinite(c0)) return K;
  const double rho = std::clamp(c1 / c0, 0.0, 0.999);
  return std::max(1.0, K * (1.0 - rho) / (1.0 + rho));
}

// P(X > x_max) for X ~ binomial(n, p), summed in the log domain (no lgamma:
// thread-safe), for the false-alarm probability of a share check.
double binomial_upper_tail(int n, double p, int x_max) {
  if (x_max < 0) return 1.0;
  if (x_max >= n) return 0.0;
  const double lp = std::log(p), lq = std::log1p(-p);
  double log_term = n * lq;  // j = 0
  double log_cdf = log_term;
  for (int j = 0; j < x_max; ++j) {
    log_term += std::log(static_cast<double>(n - j) / (j + 1)) + lp - lq;
    const double hi = std::max(log_cdf, log_term), lo = std::min(log_cdf, log_term);
    log_cdf = hi + std::log1p(std::exp(lo - hi));
  }
  return std::clamp(-std::expm1(log_cdf), 0.0, 1.0);
}

// Share of the epochs inside anees_interval(count_k, dof, confidence).
void share_check(const CheckSpec& c, const Eigen::VectorXd& time, const Eigen::VectorXd& mean,
                 const Eigen::VectorXi& count, int dof, const char* statistic, CheckResult& r) {
  std::map<int, analysis::Interval> cache;  // the bounds depend on the count only
  int checked = 0, inside = 0, above = 0, below = 0, n_min = 0, n_max = 0;
  Failures f;
  std::vector<double> z;  // standardized averages, for the effective number of epochs
  for (Eigen::Index k = 0; k < mean.size(); ++k) {
    const int n = count[k];
    if (n == 0 || !in_window(c, time[k])) continue;
    auto it = cache.find(n);
    if (it == cache.end()) it = cache.emplace(n, analysis::anees_interval(n, dof, c.confidence)).first;
    n_min = checked == 0 ? n : std::min(n_min, n);
    n_max = std::max(n_max, n);
    ++checked;
    const double m = mean[k];
    if (std::isfinite(m)) z.push_back((m - dof) / std::sqrt(2.0 * dof / n));
    if (it->second.contains(m)) {
      ++inside;
    } else {
      (m > it->second.upper ? above : below) += 1;  // an infinite NEES (P not positive definite) is above
      f.note(time[k], m);
    }
  }
  r.bound = ">= " + percent(c.min_share);
  if (checked == 0) return fail_no_epochs(r);
  r.measured = static_cast<double>(inside) / checked;
  r.pass = r.measured >= c.min_share;
  r.measured_text = percent(r.measured) + " of " + std::to_string(checked) + " epochs inside";
  const analysis::Interval b = analysis::anees_interval(n_max, dof, c.confidence);
  std::ostringstream d;
  d << statistic << " (" << dof << " dof) inside its " << percent(c.confidence) << " chi-square interval ["
    << num(b.lower) << ", " << num(b.upper) << "] for " << n_max << " trials";
  if (n_min != n_max) d << " (" << n_min << ".." << n_max << " trials per epoch)";
  d << "; outside: " << above << " above (covariance too small: overconfident), " << below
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
      d << ", few for this threshold: a consistent filter fails it with probability about " << percent(false_alarm)
        << " (lengthen the run)";
  } else {
    const auto seen = static_cast<int>(std::lround((1.0 - r.measured) * n_eff));
    d << "; a consistent filter is this far outside with probability about "
      << num(binomial_upper_tail(n_eff, 1.0 - c.confidence, seen - 1), 2);
  }
  r.detail = d.str();
  r.failing_times = f.times;
  r.failing_values = f.values;
}

void mean_nis_check(const CheckSpec& c, const analysis::EnsembleAccumulator& stats, CheckResult& r) {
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
  const analysis::Interval b = analysis::anees_interval(static_cast<int>(total), dof, c.confidence);
  r.pass = b.contains(r.measured);
  r.measured_text = num(r.measured, 5);
  r.bound = "in [" + num(b.lower, 5) + ", " + num(b.upper, 5) + "]";
  std::ostringstream d;
  d << "mean of " << total << " NIS values (" << slots << " update epochs, " << dof << " dof) inside its "
    << percent(c.confidence) << " chi-square interval, expected value " << dof;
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
      if (!analysis::anees_interval(count[j], dof, c.confidence).contains(mean[j])) f.note(time[j], mean[j]);
    }
    r.failing_times = f.times;
    r.failing_values = f.values;
  }
}

// The combined statistic of one epoch for an axis mode: RMS (sigma empty) or RMS/sigma.
// `each` is handled by the caller, component by component.
double combine(const CheckSpec& c, const analysis::RowMatrixXd& rms, const analysis::RowMatrixXd* sigma, Eigen::Index k,
               int component) {
  auto sum_sq = [&](const analysis::RowMatrixXd& m, std::initializer_list<Eigen::Index> idx) {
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

void rms_check(const CheckSpec& c, const analysis::EnsembleAccumulator& stats, CheckResult& r) {
  const analysis::EnsembleLayout& L = stats.layout();
  const int g = L.group_index(c.quantity);
  const analysis::GroupLayout& group = L.groups[static_cast<std::size_t>(g)];
  const analysis::RowMatrixXd rms = stats.rms(g);
  const bool ratio = c.kind == CheckSpec::Kind::rms_sigma_ratio;
  const analysis::RowMatrixXd sigma = ratio ? stats.sigma(g) : analysis::RowMatrixXd();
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
  r.bound = ratio ? "within [" + num(c.ratio_lo) + ", " + num(c.ratio_hi) + "]" : "below " + num(c.limit) + unit;
  if (checked == 0) return fail_no_epochs(r);
  r.pass = failed == 0;
  r.measured = worst;
  std::ostringstream d;
  if (ratio) {
    r.measured_text = "from " + num(lo_seen) + " to " + num(hi_seen);
    d << "ensemble RMS / filter sigma of " << c.quantity << " (" << c.axis_name << ") at every one of " << checked
      << " epochs; worst " << num(worst);
    if (failed > 0) d << "; outside at " << failed << " epochs (above 1: overconfident, below 1: pessimistic)";
    // Sampling band of an honest filter, per component: RMS^2 / sigma^2 ~ chi2(N) / N.
    const double n = stats.trials();
    d << "; an honest filter's per-component ratio for " << stats.trials() << " trials is sqrt(chi2(N)/N), within ["
      << num(std::sqrt(analysis::chi2_quantile(0.0005, n) / n), 3) << ", "
      << num(std::sqrt(analysis::chi2_quantile(0.9995, n) / n), 3) << "] at 99.9% of epochs";
  } else {
    r.measured_text = "max " + num(worst) + unit;
    d << "ensemble RMS of " << c.quantity << " (" << c.axis_name << ") at every one of " << checked << " epochs";
    if (failed > 0) d << "; above the limit at " << failed << " epochs";
  }
  if (!ratio) d << "; " << stats.trials() << " trials";
  r.detail = d.str();
  r.failing_times = f.times;
  r.failing_values = f.values;
}

}  // namespace

std::vector<CheckSpec> parse_checks(const Node& checks) {
  if (!checks.is_sequence())
    checks.fail("checks is a list, e.g. [{nees: position, inside_share: 0.9}, {mean_nis: inside}]");
  if (checks.size() == 0) checks.fail("checks is empty: declare at least one check or remove the key");
  std::vector<CheckSpec> out;
  out.reserve(checks.size());
  for (std::size_t i = 0; i < checks.size(); ++i) out.push_back(parse_one(checks.at(i)));
  return out;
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

void validate_checks(const std::vector<CheckSpec>& checks, const analysis::EnsembleLayout& layout) {
  for (const CheckSpec& c : checks) {
    const std::string why = unavailable(c, layout);
    if (!why.empty()) throw ConfigError((c.where.empty() ? std::string("default checks") : c.where) + ": " + why);
  }
}

std::vector<CheckResult> evaluate_checks(const std::vector<CheckSpec>& checks,
                                         const analysis::EnsembleAccumulator& stats) {
  std::vector<CheckResult> out;
  out.reserve(checks.size());
  const analysis::EnsembleLayout& L = stats.layout();
  const Eigen::VectorXd epoch_time = Eigen::Map<const Eigen::VectorXd>(L.time.data(), static_cast<Eigen::Index>(L.time.size()));
  for (const CheckSpec& c : checks) {
    CheckResult r;
    r.spec = c;
    const std::string why = unavailable(c, L);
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

bool report_checks(const std::vector<CheckResult>& results, std::ostream& out) {
  bool all = true;
  int failed = 0;
  for (const CheckResult& r : results) {
    all = all && r.pass;
    if (!r.pass) ++failed;
    out << "  " << (r.pass ? "PASS" : "FAIL") << "  " << r.spec.label << ": " << r.measured_text << " (required "
        << r.bound << ")\n";
    out << "        " << r.detail << "\n";
    if (!r.pass && !r.failing_times.empty()) {
      out << "        first failing epochs:";
      for (std::size_t i = 0; i < r.failing_times.size(); ++i)
        out << (i ? ", " : " ") << "t = " << seconds(r.failing_times[i]) << " (" << num(r.failing_values[i]) << ")";
      out << "\n";
    }
  }
  if (results.empty()) out << "  no checks declared\n";
  out << "  " << (all ? "all " + std::to_string(results.size()) + " checks passed"
                      : std::to_string(failed) + " of " + std::to_string(results.size()) + " checks FAILED")
      << "\n";
  return all;
}

}  // namespace navmc::app
