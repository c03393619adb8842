// Consistency checks; see consistency.hpp.
#include "analysis/metrics/consistency.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>

#include "analysis/metrics/epoch_statistics.hpp"
#include "analysis/metrics/format.hpp"

namespace navmc::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double nees(const Eigen::VectorXd& e, const Eigen::MatrixXd& P) {
  return nees<Eigen::VectorXd, Eigen::MatrixXd>(e, P);
}

double empirical_quantile(std::vector<double> values, double p) {
  if (!(p > 0.0 && p <= 1.0))
    throw std::domain_error("empirical_quantile: p must be in (0, 1], got " + std::to_string(p));
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return nan;
  const double n = static_cast<double>(values.size());
  // k = ceil(p n), guarded against p n landing a rounding error above an integer
  // (0.95 * 100 must give 95, not 96).
  auto k = static_cast<std::size_t>(std::ceil(p * n * (1.0 - 1e-12)));
  k = std::clamp<std::size_t>(k, 1, values.size());
  auto kth = values.begin() + static_cast<std::ptrdiff_t>(k - 1);
  std::nth_element(values.begin(), kth, values.end());
  return *kth;
}

// ---------------------------------------------------------------- EpochAverage

EpochAverage::EpochAverage(int epochs, int dof)
    : dof_(dof), count_(static_cast<std::size_t>(std::max(epochs, 0)), 0),
      mean_(static_cast<std::size_t>(std::max(epochs, 0)), 0.0) {
  if (epochs < 0 || dof < 0)
    throw std::invalid_argument("EpochAverage: epochs and dof must be >= 0");
}

void EpochAverage::check_epoch(int epoch) const {
  if (epoch < 0 || epoch >= epochs())
    throw std::out_of_range("EpochAverage: epoch " + std::to_string(epoch) + " outside [0, " +
                            std::to_string(epochs()) + ")");
}

void EpochAverage::add(int epoch, double value) {
  check_epoch(epoch);
  if (std::isnan(value)) return;
  const auto i = static_cast<std::size_t>(epoch);
  const int n = ++count_[i];
  mean_[i] += (value - mean_[i]) / n;
}

int EpochAverage::count(int epoch) const {
  check_epoch(epoch);
  return count_[static_cast<std::size_t>(epoch)];
}

double EpochAverage::mean(int epoch) const {
  check_epoch(epoch);
  const auto i = static_cast<std::size_t>(epoch);
  return count_[i] > 0 ? mean_[i] : nan;
}

Interval EpochAverage::bounds(int epoch, double confidence) const {
  const int n = count(epoch);
  if (n == 0 || dof_ == 0) return {nan, nan};
  return anees_interval(n, dof_, confidence);
}

double EpochAverage::inside_share(double confidence) const {
  return analysis::inside_share(count_, mean_, dof_, confidence);
}

int EpochAverage::total_count() const {
  int total = 0;
  for (int c : count_) total += c;
  return total;
}

double EpochAverage::overall_mean() const {
  // Weighted mean of the per-epoch means, in epoch order, compensated (Neumaier).
  double sum = 0.0, comp = 0.0;
  int total = 0;
  for (std::size_t k = 0; k < count_.size(); ++k) {
    if (count_[k] == 0) continue;
    const double term = count_[k] * mean_[k];
    const double t = sum + term;
    comp += std::abs(sum) >= std::abs(term) ? (sum - t) + term : (term - t) + sum;
    sum = t;
    total += count_[k];
  }
  return total > 0 ? (sum + comp) / total : nan;
}

Interval EpochAverage::overall_bounds(double confidence) const {
  const int total = total_count();
  if (total == 0 || dof_ == 0) return {nan, nan};
  return anees_interval(total, dof_, confidence);
}

Verdict EpochAverage::verdict(const std::string& name, double required_share, double confidence,
                              int max_listed) const {
  Verdict v;
  v.required_share = required_share;
  std::vector<std::pair<int, double>> listed;
  const InsideTally t = tally_inside(count_, mean_, dof_, confidence, [&](const EpochOutcome& o) {
    if (!o.inside && static_cast<int>(v.failing_epochs.size()) < max_listed) {
      v.failing_epochs.push_back(static_cast<int>(o.epoch));
      listed.emplace_back(static_cast<int>(o.epoch), o.mean);
    }
  });
  v.epochs_checked = t.checked;
  std::ostringstream s;
  s << name << " (" << dof_ << " dof): ";
  if (v.epochs_checked == 0) {
    v.inside_share = 0.0;
    v.pass = false;
    s << "no data: FAIL";
    v.summary = s.str();
    return v;
  }
  v.inside_share = t.share();
  v.pass = v.inside_share >= required_share;
  const Interval b = anees_interval(t.count_max, dof_, confidence);
  s << "inside the " << format_percent(confidence) << " bounds at " << format_percent(v.inside_share) << " of "
    << v.epochs_checked << " epochs (required " << format_percent(required_share) << "): "
    << (v.pass ? "PASS" : "FAIL") << ". Trials per epoch: " << t.count_min;
  if (t.count_max != t.count_min) s << ".." << t.count_max;
  s << "; bounds for " << t.count_max << " trials [" << format_number(b.lower) << ", " << format_number(b.upper)
    << "], expected value " << dof_ << "; mean over epochs " << format_number(overall_mean()) << ".";
  if (!listed.empty()) {
    s << " Outside at epoch(s)";
    for (std::size_t i = 0; i < listed.size(); ++i)
      s << (i ? ", " : " ") << listed[i].first << " (" << format_number(listed[i].second) << ")";
    if (t.above + t.below > static_cast<int>(listed.size())) s << ", ...";
    s << "; " << t.above << " above (covariance too small: overconfident), " << t.below
      << " below (covariance too large: pessimistic).";
  }
  v.summary = s.str();
  return v;
}

// ------------------------------------------------------------ ConsistencyCheck

ConsistencyCheck::ConsistencyCheck(int epochs, int nees_dof, int nis_dof)
    : ConsistencyCheck(epochs, nees_dof, nis_dof, Options{}) {}

ConsistencyCheck::ConsistencyCheck(int epochs, int nees_dof, int nis_dof, Options options)
    : options_(options), nees_(epochs, nees_dof), nis_(epochs, nis_dof) {
  if (!(options_.confidence > 0.0 && options_.confidence < 1.0))
    throw std::invalid_argument("ConsistencyCheck: confidence must be in (0, 1)");
  if (!(options_.required_share >= 0.0 && options_.required_share <= 1.0))
    throw std::invalid_argument("ConsistencyCheck: required_share must be in [0, 1]");
}

void ConsistencyCheck::check_dim(Eigen::Index got, int dof, const char* who) {
  if (dof == 0 || got != dof)
    throw std::invalid_argument(std::string("ConsistencyCheck::") + who + ": vector of size " +
                                std::to_string(got) + " for a check configured with dof " +
                                std::to_string(dof));
}

Verdict ConsistencyCheck::nees_verdict() const {
  return nees_.verdict("ANEES", options_.required_share, options_.confidence, options_.max_listed);
}

Verdict ConsistencyCheck::nis_verdict() const {
  Verdict v = nis_.verdict("average NIS", options_.required_share, options_.confidence,
                           options_.max_listed);
  if (nis_.total_count() > 0) {
    const Interval b = overall_nis_bounds();
    v.summary += " Mean NIS over all epochs and trials " + format_number(overall_mean_nis(), 5) + " in [" +
                 format_number(b.lower, 5) + ", " + format_number(b.upper, 5) + "].";
  }
  return v;
}

Verdict ConsistencyCheck::verdict() const {
  const bool has_nees = nees_.total_count() > 0;
  const bool has_nis = nis_.total_count() > 0;
  if (!has_nis) return nees_verdict();
  if (!has_nees) return nis_verdict();
  const Verdict a = nees_verdict();
  const Verdict b = nis_verdict();
  Verdict v;
  v.pass = a.pass && b.pass;
  v.required_share = options_.required_share;
  // The worse of the two decides.
  const Verdict& worse = a.inside_share <= b.inside_share ? a : b;
  v.inside_share = worse.inside_share;
  v.epochs_checked = worse.epochs_checked;
  v.failing_epochs = worse.failing_epochs;
  v.summary = a.summary + "\n" + b.summary;
  return v;
}

}  // namespace navmc::analysis
