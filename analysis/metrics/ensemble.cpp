// Ensemble statistics; see ensemble.hpp.
#include "analysis/metrics/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "analysis/metrics/consistency.hpp"
#include "analysis/metrics/epoch_statistics.hpp"

namespace navmc::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

template <class T>
void require(bool ok, const T& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace

// ---------------------------------------------------------------- layout

int EnsembleLayout::group_index(std::string_view name) const {
  for (std::size_t i = 0; i < groups.size(); ++i)
    if (groups[i].name == name) return static_cast<int>(i);
  return -1;
}

int EnsembleLayout::nees_index(std::string_view name) const {
  for (std::size_t i = 0; i < nees.size(); ++i)
    if (nees[i].name == name) return static_cast<int>(i);
  return -1;
}

void EnsembleLayout::validate() const {
  std::set<std::string> names;
  for (const GroupLayout& g : groups) {
    require(!g.name.empty(), "EnsembleLayout: a group has an empty name");
    require(g.dim >= 1, "EnsembleLayout: group '" + g.name + "' has dim < 1");
    require(g.axes.empty() || static_cast<int>(g.axes.size()) == g.dim,
            "EnsembleLayout: group '" + g.name + "' has " + std::to_string(g.axes.size()) +
                " axis labels for dim " + std::to_string(g.dim));
    require(names.insert(g.name).second, "EnsembleLayout: duplicate group '" + g.name + "'");
  }
  names.clear();
  for (const NeesLayout& b : nees) {
    require(!b.name.empty(), "EnsembleLayout: a NEES block has an empty name");
    require(b.dof >= 1, "EnsembleLayout: NEES block '" + b.name + "' has dof < 1");
    require(names.insert(b.name).second, "EnsembleLayout: duplicate NEES block '" + b.name + "'");
  }
  require(nis_dof >= 0 && nis_capacity >= 0, "EnsembleLayout: negative nis_dof or nis_capacity");
  require(nis_capacity == 0 || nis_dof >= 1, "EnsembleLayout: nis_capacity > 0 needs nis_dof >= 1");
  require(confidence > 0.0 && confidence < 1.0, "EnsembleLayout: confidence must be in (0, 1)");
}

// ---------------------------------------------------------------- record

void TrialRecord::resize(const EnsembleLayout& layout) {
  const Eigen::Index K = layout.epochs();
  error.resize(layout.groups.size());
  variance.resize(layout.groups.size());
  for (std::size_t g = 0; g < layout.groups.size(); ++g) {
    error[g].resize(K, layout.groups[g].dim);
    variance[g].resize(K, layout.groups[g].dim);
  }
  nees.resize(layout.nees.size());
  for (Eigen::VectorXd& v : nees) v.resize(K);
  nis.resize(layout.nis_capacity);
  nis_time.resize(layout.nis_capacity);
  events.resize(K, static_cast<Eigen::Index>(layout.events.size()));
  event_nis.resize(static_cast<Eigen::Index>(layout.events.size()));
  event_nis_dof.resize(static_cast<Eigen::Index>(layout.events.size()));
  reset();
}

void TrialRecord::reset() {
  for (RowMatrixXd& m : error) m.setConstant(nan);
  for (RowMatrixXd& m : variance) m.setConstant(nan);
  for (Eigen::VectorXd& v : nees) v.setConstant(nan);
  nis.setConstant(nan);
  nis_time.setConstant(nan);
  nis_count = 0;
  status = TrialStatus::ok;
  diverged_epoch = -1;
  rejected_updates = 0;
  saturated_samples = 0;
  events.setZero();
  event_nis.setZero();
  event_nis_dof.setZero();
}

void TrialRecord::add_nis(double time, double value) {
  if (nis_count >= nis.size())
    throw std::length_error("TrialRecord::add_nis: capacity " + std::to_string(nis.size()) +
                            " exceeded (EnsembleLayout::nis_capacity)");
  nis_time[nis_count] = time;
  nis[nis_count] = value;
  ++nis_count;
}

void TrialRecord::set_nis(int slot, double time, double value) {
  if (slot < 0 || slot >= nis.size())
    throw std::out_of_range("TrialRecord::set_nis: slot " + std::to_string(slot) +
                            " outside the capacity " + std::to_string(nis.size()));
  nis_time[slot] = time;
  nis[slot] = value;
  nis_count = std::max(nis_count, slot + 1);
}

// ---------------------------------------------------------------- accumulator

EnsembleAccumulator::EnsembleAccumulator(EnsembleLayout layout) : layout_(std::move(layout)) {
  layout_.validate();
  const Eigen::Index K = layout_.epochs();
  position_group_ = layout_.group_index(layout_.position_group);
  groups_.resize(layout_.groups.size());
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const Eigen::Index m = layout_.groups[g].dim;
    GroupSums& s = groups_[g];
    s.n = RowMatrixXi64::Zero(K, m);
    s.mean = RowMatrixXd::Zero(K, m);
    s.m2 = RowMatrixXd::Zero(K, m);
    s.msq = RowMatrixXd::Zero(K, m);
    s.n_var = RowMatrixXi64::Zero(K, m);
    s.mvar = RowMatrixXd::Zero(K, m);
  }
  nees_.resize(layout_.nees.size());
  for (MeanSums& s : nees_) {
    s.n = Eigen::VectorXi::Zero(K);
    s.mean = Eigen::VectorXd::Zero(K);
  }
  nis_.n = Eigen::VectorXi::Zero(layout_.nis_capacity);
  nis_.mean = Eigen::VectorXd::Zero(layout_.nis_capacity);
  nis_time_ = Eigen::VectorXd::Constant(layout_.nis_capacity, nan);
  events_ = RowMatrixXi64::Zero(K, static_cast<Eigen::Index>(layout_.events.size()));
  event_nis_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(layout_.events.size()));
  event_nis_dof_ = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>::Zero(static_cast<Eigen::Index>(layout_.events.size()));
}

void EnsembleAccumulator::check_record(const TrialRecord& r) const {
  const Eigen::Index K = layout_.epochs();
  const std::string who = "EnsembleAccumulator::add (trial " + std::to_string(r.trial) + "): ";
  require(r.error.size() == layout_.groups.size() && r.variance.size() == layout_.groups.size(),
          who + "record has a different number of groups than the layout (call resize)");
  for (std::size_t g = 0; g < layout_.groups.size(); ++g) {
    const Eigen::Index m = layout_.groups[g].dim;
    require(r.error[g].rows() == K && r.error[g].cols() == m && r.variance[g].rows() == K &&
                r.variance[g].cols() == m,
            who + "group '" + layout_.groups[g].name + "' is not " + std::to_string(K) + " x " +
                std::to_string(m));
  }
  require(r.nees.size() == layout_.nees.size(), who + "wrong number of NEES blocks");
  for (const Eigen::VectorXd& v : r.nees) require(v.size() == K, who + "NEES block not of size K");
  require(r.nis.size() == layout_.nis_capacity && r.nis_time.size() == layout_.nis_capacity &&
              r.nis_count >= 0 && r.nis_count <= layout_.nis_capacity,
          who + "NIS storage does not match nis_capacity");
  require(r.events.rows() == K && r.events.cols() == static_cast<Eigen::Index>(layout_.events.size()),
          who + "event counts are not K x events");
  require(r.event_nis.size() == static_cast<Eigen::Index>(layout_.events.size()) &&
              r.event_nis_dof.size() == static_cast<Eigen::Index>(layout_.events.size()),
          who + "event NIS sums are not one per event");
}

void EnsembleAccumulator::add(const TrialRecord& r) {
  check_record(r);
  const int trial = r.trial >= 0 ? r.trial : trials_added_;
  ++trials_added_;
  if (r.status == TrialStatus::diverged) {
    diverged_.push_back({trial, r.diverged_epoch});
    return;
  }
  // NIS schedule: the times of the update slots must agree between trials.
  for (int j = 0; j < r.nis_count; ++j) {
    const double t = r.nis_time[j];
    if (std::isnan(t)) continue;
    if (std::isnan(nis_time_[j])) {
      nis_time_[j] = t;
    } else {
      require(std::abs(nis_time_[j] - t) <= 1e-9 * std::max(1.0, std::abs(t)),
              "EnsembleAccumulator::add (trial " + std::to_string(trial) + "): NIS slot " +
                  std::to_string(j) + " at t = " + std::to_string(t) + " s, earlier trials had " +
                  std::to_string(nis_time_[j]) + " s (the update schedule must be shared)");
    }
  }

  ++trials_;
  rejected_updates_ += r.rejected_updates;
  saturated_samples_ += r.saturated_samples;
  events_ += r.events;
  event_nis_ += r.event_nis;
  event_nis_dof_ += r.event_nis_dof;

  for (std::size_t g = 0; g < groups_.size(); ++g) {
    GroupSums& s = groups_[g];
    const RowMatrixXd& e = r.error[g];
    const RowMatrixXd& v = r.variance[g];
    for (Eigen::Index k = 0; k < e.rows(); ++k) {
      for (Eigen::Index i = 0; i < e.cols(); ++i) {
        const double x = e(k, i);
        if (!std::isnan(x)) {
          const auto n = static_cast<double>(++s.n(k, i));
          const double delta = x - s.mean(k, i);  // Welford (1962)
          s.mean(k, i) += delta / n;
          s.m2(k, i) += delta * (x - s.mean(k, i));
          s.msq(k, i) += (x * x - s.msq(k, i)) / n;
        }
        const double p = v(k, i);
        if (!std::isnan(p)) {
          const auto n = static_cast<double>(++s.n_var(k, i));
          s.mvar(k, i) += (p - s.mvar(k, i)) / n;
        }
      }
    }
  }
  for (std::size_t b = 0; b < nees_.size(); ++b) {
    MeanSums& s = nees_[b];
    for (Eigen::Index k = 0; k < s.n.size(); ++k) {
      const double x = r.nees[b][k];
      if (std::isnan(x)) continue;
      const int n = ++s.n[k];
      s.mean[k] += (x - s.mean[k]) / n;
    }
  }
  for (int j = 0; j < r.nis_count; ++j) {
    const double x = r.nis[j];
    if (std::isnan(x)) continue;
    const int n = ++nis_.n[j];
    nis_.mean[j] += (x - nis_.mean[j]) / n;
    nis_used_ = std::max(nis_used_, j + 1);
  }
  if (position_group_ >= 0 && layout_.epochs() > 0 && layout_.groups[position_group_].dim >= 2) {
    const RowMatrixXd& e = r.error[position_group_];
    const Eigen::Index last = e.rows() - 1;
    const double h = std::hypot(e(last, 0), e(last, 1));
    if (!std::isnan(h)) final_horizontal_.push_back(h);
  }
}

RowMatrixXd EnsembleAccumulator::mean(int g) const {
  const GroupSums& s = groups_.at(static_cast<std::size_t>(g));
  RowMatrixXd out(s.mean.rows(), s.mean.cols());
  for (Eigen::Index k = 0; k < out.size(); ++k)
    out.data()[k] = s.n.data()[k] > 0 ? s.mean.data()[k] : nan;
  return out;
}

RowMatrixXd EnsembleAccumulator::stddev(int g) const {
  const GroupSums& s = groups_.at(static_cast<std::size_t>(g));
  RowMatrixXd out(s.mean.rows(), s.mean.cols());
  for (Eigen::Index k = 0; k < out.size(); ++k) {
    const std::int64_t n = s.n.data()[k];
    out.data()[k] = n > 1 ? std::sqrt(s.m2.data()[k] / static_cast<double>(n - 1)) : nan;
  }
  return out;
}

RowMatrixXd EnsembleAccumulator::rms(int g) const {
  const GroupSums& s = groups_.at(static_cast<std::size_t>(g));
  RowMatrixXd out(s.mean.rows(), s.mean.cols());
  for (Eigen::Index k = 0; k < out.size(); ++k)
    out.data()[k] = s.n.data()[k] > 0 ? std::sqrt(s.msq.data()[k]) : nan;
  return out;
}

RowMatrixXd EnsembleAccumulator::sigma(int g) const {
  const GroupSums& s = groups_.at(static_cast<std::size_t>(g));
  RowMatrixXd out(s.mean.rows(), s.mean.cols());
  for (Eigen::Index k = 0; k < out.size(); ++k)
    out.data()[k] = s.n_var.data()[k] > 0 ? std::sqrt(s.mvar.data()[k]) : nan;
  return out;
}

RowMatrixXi64 EnsembleAccumulator::count(int g) const {
  return groups_.at(static_cast<std::size_t>(g)).n;
}

Eigen::VectorXd EnsembleAccumulator::means_of(const MeanSums& s) {
  Eigen::VectorXd out(s.n.size());
  for (Eigen::Index k = 0; k < out.size(); ++k) out[k] = s.n[k] > 0 ? s.mean[k] : nan;
  return out;
}

Eigen::VectorXd EnsembleAccumulator::anees(int b) const {
  return means_of(nees_.at(static_cast<std::size_t>(b)));
}

Eigen::VectorXi EnsembleAccumulator::nees_count(int b) const {
  return nees_.at(static_cast<std::size_t>(b)).n;
}

Interval EnsembleAccumulator::nees_bounds(int b) const {
  const int dof = layout_.nees.at(static_cast<std::size_t>(b)).dof;
  if (trials_ == 0) return {nan, nan};
  return anees_interval(trials_, dof, layout_.confidence);
}

double EnsembleAccumulator::nees_inside_share(int b) const {
  const MeanSums& s = nees_.at(static_cast<std::size_t>(b));
  const auto K = static_cast<std::size_t>(s.n.size());
  return analysis::inside_share({s.n.data(), K}, {s.mean.data(), K}, layout_.nees[static_cast<std::size_t>(b)].dof,
                                layout_.confidence);
}

Eigen::VectorXd EnsembleAccumulator::mean_nis() const { return means_of(nis_).head(nis_used_); }

Eigen::VectorXd EnsembleAccumulator::nis_time() const { return nis_time_.head(nis_used_); }

Eigen::VectorXi EnsembleAccumulator::nis_count() const { return nis_.n.head(nis_used_); }

Interval EnsembleAccumulator::nis_bounds() const {
  if (trials_ == 0 || layout_.nis_dof == 0) return {nan, nan};
  return anees_interval(trials_, layout_.nis_dof, layout_.confidence);
}

double EnsembleAccumulator::nis_inside_share() const {
  if (layout_.nis_dof == 0) return nan;
  const auto used = static_cast<std::size_t>(nis_used_);
  return analysis::inside_share({nis_.n.data(), used}, {nis_.mean.data(), used}, layout_.nis_dof, layout_.confidence);
}

double EnsembleAccumulator::overall_mean_nis() const {
  // Weighted mean of the slot means in slot order, compensated (Neumaier).
  double sum = 0.0, comp = 0.0;
  long long total = 0;
  for (int j = 0; j < nis_used_; ++j) {
    if (nis_.n[j] == 0) continue;
    const double term = nis_.n[j] * nis_.mean[j];
    const double t = sum + term;
    comp += std::abs(sum) >= std::abs(term) ? (sum - t) + term : (term - t) + sum;
    sum = t;
    total += nis_.n[j];
  }
  return total > 0 ? (sum + comp) / static_cast<double>(total) : nan;
}

Interval EnsembleAccumulator::overall_nis_bounds() const {
  long long total = 0;
  for (int j = 0; j < nis_used_; ++j) total += nis_.n[j];
  if (total == 0 || layout_.nis_dof == 0) return {nan, nan};
  if (total > std::numeric_limits<int>::max())
    throw std::overflow_error("overall_nis_bounds: too many NIS samples");
  return anees_interval(static_cast<int>(total), layout_.nis_dof, layout_.confidence);
}

// ---------------------------------------------------------------- summary

RunSummary summarize(const EnsembleAccumulator& acc) {
  RunSummary s;
  const EnsembleLayout& layout = acc.layout();
  s.trials = acc.trials();
  s.diverged_trials = static_cast<int>(acc.diverged().size());
  s.rejected_updates = acc.rejected_updates();
  s.saturated_samples = acc.saturated_samples();
  for (std::size_t e = 0; e < acc.layout().events.size(); ++e)
    s.events.emplace_back(acc.layout().events[e], acc.events().col(static_cast<Eigen::Index>(e)).sum());
  for (std::size_t e = 0; e < acc.layout().events.size(); ++e) {
    const auto i = static_cast<Eigen::Index>(e);
    const std::int64_t dof = acc.event_nis_dof()(i);
    if (dof <= 0) continue;
    RunSummary::EventNis n;
    n.name = acc.layout().events[e];
    n.dof = dof;
    n.nis_per_dof = acc.event_nis()(i) / static_cast<double>(dof);
    const Interval c = chi2_interval(static_cast<double>(dof), layout.confidence);
    n.bounds = {c.lower / static_cast<double>(dof), c.upper / static_cast<double>(dof)};
    s.event_nis.push_back(n);
  }

  const int g = layout.group_index(layout.position_group);
  if (g >= 0 && layout.epochs() > 0) {
    const RowMatrixXd r = acc.rms(g);
    const int dim = layout.groups[static_cast<std::size_t>(g)].dim;
    const Eigen::Index last = r.rows() - 1;
    if (dim >= 2) s.final_horizontal_rms = std::hypot(r(last, 0), r(last, 1));
    if (dim >= 3) s.final_vertical_rms = std::abs(r(last, 2));
    double sum_h = 0.0, sum_v = 0.0;
    int n_h = 0, n_v = 0;
    for (Eigen::Index k = 0; k < r.rows(); ++k) {
      if (dim >= 2) {
        const double h2 = r(k, 0) * r(k, 0) + r(k, 1) * r(k, 1);
        if (!std::isnan(h2)) {
          sum_h += h2;
          ++n_h;
        }
      }
      if (dim >= 3 && !std::isnan(r(k, 2))) {
        sum_v += r(k, 2) * r(k, 2);
        ++n_v;
      }
    }
    if (n_h > 0) s.time_rms_horizontal = std::sqrt(sum_h / n_h);
    if (n_v > 0) s.time_rms_vertical = std::sqrt(sum_v / n_v);
  }
  if (!acc.final_horizontal_error().empty()) {
    s.cep50 = cep(acc.final_horizontal_error(), 0.5);
    s.cep95 = cep(acc.final_horizontal_error(), 0.95);
  }
  for (std::size_t b = 0; b < layout.nees.size(); ++b)
    s.nees_inside_share.emplace_back(layout.nees[b].name, acc.nees_inside_share(static_cast<int>(b)));
  if (layout.nis_dof > 0) {
    s.mean_nis = acc.overall_mean_nis();
    s.mean_nis_bounds = acc.overall_nis_bounds();
    s.nis_inside_share = acc.nis_inside_share();
  }
  return s;
}

}  // namespace navmc::analysis
