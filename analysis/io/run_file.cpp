// Result-file layout of a run; see run_file.hpp.
#include "analysis/io/run_file.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <vector>

namespace navmc::analysis::h5 {
namespace {

void write_interval_attrs(Dataset& d, int dof, Interval bounds, double confidence) {
  d.set_attr("dof", static_cast<std::int64_t>(dof));
  d.set_attr("lower95", bounds.lower);
  d.set_attr("upper95", bounds.upper);
  d.set_attr("confidence", confidence);
}

const std::string inside_suffix = "_inside_share";

}  // namespace

std::string iso8601_utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_summary(Group& g, const RunSummary& s) {
  g.set_attr("trials", static_cast<std::int64_t>(s.trials));
  g.set_attr("diverged_trials", static_cast<std::int64_t>(s.diverged_trials));
  g.set_attr("final_horizontal_rms", s.final_horizontal_rms);
  g.set_attr("final_vertical_rms", s.final_vertical_rms);
  g.set_attr("time_rms_horizontal", s.time_rms_horizontal);
  g.set_attr("time_rms_vertical", s.time_rms_vertical);
  g.set_attr("cep50", s.cep50);
  g.set_attr("cep95", s.cep95);
  for (const auto& [name, share] : s.nees_inside_share) g.set_attr(name + inside_suffix, share);
  g.set_attr("mean_nis", s.mean_nis);
  g.set_attr("mean_nis_lower95", s.mean_nis_bounds.lower);
  g.set_attr("mean_nis_upper95", s.mean_nis_bounds.upper);
  g.set_attr("nis_inside_share", s.nis_inside_share);
  g.set_attr("rejected_updates", static_cast<std::int64_t>(s.rejected_updates));
  g.set_attr("saturated_samples", static_cast<std::int64_t>(s.saturated_samples));
  g.set_attr("run_time", s.run_time);
  g.set_attr("trials_per_second", s.trials_per_second);
}

RunSummary read_summary(const Group& g) {
  RunSummary s;
  s.trials = static_cast<int>(g.attr_int64("trials"));
  s.diverged_trials = static_cast<int>(g.attr_int64("diverged_trials"));
  s.final_horizontal_rms = g.attr_double("final_horizontal_rms");
  s.final_vertical_rms = g.attr_double("final_vertical_rms");
  s.time_rms_horizontal = g.attr_double("time_rms_horizontal");
  s.time_rms_vertical = g.attr_double("time_rms_vertical");
  s.cep50 = g.attr_double("cep50");
  s.cep95 = g.attr_double("cep95");
  s.mean_nis = g.attr_double("mean_nis");
  s.mean_nis_bounds = {g.attr_double("mean_nis_lower95"), g.attr_double("mean_nis_upper95")};
  s.nis_inside_share = g.attr_double("nis_inside_share");
  s.rejected_updates = g.attr_int64("rejected_updates");
  s.saturated_samples = g.attr_int64("saturated_samples");
  s.run_time = g.attr_double("run_time");
  s.trials_per_second = g.attr_double("trials_per_second");
  for (const std::string& key : g.attr_names()) {
    if (key == "nis" + inside_suffix) continue;
    if (key.size() > inside_suffix.size() &&
        key.compare(key.size() - inside_suffix.size(), inside_suffix.size(), inside_suffix) == 0)
      s.nees_inside_share.emplace_back(key.substr(0, key.size() - inside_suffix.size()),
                                       g.attr_double(key));
  }
  return s;
}

void write_run(Group& root, const EnsembleAccumulator& acc, const RunSummary& summary,
               const RunMetadata& meta) {
  const EnsembleLayout& layout = acc.layout();

  // Root attributes.
  root.set_attr("navmc_version", meta.version);
  root.set_attr("scenario", meta.scenario_yaml);
  root.set_attr("trials", static_cast<std::int64_t>(acc.trials()));
  root.set_attr("seed", meta.seed);
  root.set_attr("created", meta.created.empty() ? iso8601_utc_now() : meta.created);
  const bool complete = meta.complete.has_value()
                            ? *meta.complete
                            : static_cast<std::int64_t>(acc.trials_added()) == meta.trials_requested;
  root.set_attr("complete", static_cast<std::int64_t>(complete ? 1 : 0));
  root.set_attr("trials_requested", meta.trials_requested);
  for (const auto& [key, value] : meta.attributes) root.set_attr(key, value);

  // Time base.
  Dataset time = root.write("time", layout.time);
  time.set_attr("units", "s");

  // Error statistics.
  Group errors = root.require_group("errors");
  for (std::size_t g = 0; g < layout.groups.size(); ++g) {
    const GroupLayout& gl = layout.groups[g];
    Group q = errors.create_group(gl.name);
    q.set_attr("units", gl.units);
    if (!gl.axes.empty()) q.set_attr("axes", gl.axes);
    const int gi = static_cast<int>(g);
    const std::pair<const char*, RowMatrixXd> stats[] = {
        {"mean", acc.mean(gi)}, {"std", acc.stddev(gi)}, {"rms", acc.rms(gi)}, {"sigma", acc.sigma(gi)}};
    for (const auto& [name, m] : stats) {
      Dataset d = q.write(name, m);
      d.set_attr("units", gl.units);
    }
  }

  // Consistency.
  Group consistency = root.require_group("consistency");
  consistency.set_attr("trials", static_cast<std::int64_t>(acc.trials()));
  for (std::size_t b = 0; b < layout.nees.size(); ++b) {
    const int bi = static_cast<int>(b);
    Dataset d = consistency.write(layout.nees[b].name, acc.anees(bi));
    write_interval_attrs(d, layout.nees[b].dof, acc.nees_bounds(bi), layout.confidence);
    d.set_attr("inside_share", acc.nees_inside_share(bi));
    d.set_attr("states_left_out", static_cast<std::int64_t>(layout.nees[b].left_out));
  }
  if (layout.nis_dof > 0) {
    Dataset nis = consistency.write("nis", acc.mean_nis());
    write_interval_attrs(nis, layout.nis_dof, acc.nis_bounds(), layout.confidence);
    nis.set_attr("inside_share", acc.nis_inside_share());
    Dataset nis_time = consistency.write("nis_time", acc.nis_time());
    nis_time.set_attr("units", "s");
  }

  // Counted events per statistics interval (the land-vehicle aids).
  if (!layout.events.empty()) {
    Group ev = root.require_group("events");
    const RowMatrixXi64& c = acc.events();
    Dataset d = ev.write_int64("counts", c.data(),
                               {static_cast<std::size_t>(c.rows()), static_cast<std::size_t>(c.cols())});
    d.set_attr("columns", layout.events);
    d.set_attr("trials", static_cast<std::int64_t>(acc.trials()));
    // The NIS of each aid, per dof over all its updates and trials, and the
    // chi-square interval of that mean (summary.event_nis); NaN: no update.
    std::vector<double> per_dof, lower, upper;
    std::vector<std::int64_t> dof;
    for (std::size_t e = 0; e < layout.events.size(); ++e) {
      const auto i = static_cast<Eigen::Index>(e);
      dof.push_back(acc.event_nis_dof()(i));
      per_dof.push_back(std::numeric_limits<double>::quiet_NaN());
      lower.push_back(std::numeric_limits<double>::quiet_NaN());
      upper.push_back(std::numeric_limits<double>::quiet_NaN());
      for (const auto& n : summary.event_nis)
        if (n.name == layout.events[e]) {
          per_dof.back() = n.nis_per_dof;
          lower.back() = n.bounds.lower;
          upper.back() = n.bounds.upper;
        }
    }
    Dataset nis = ev.write("nis_per_dof", per_dof);
    nis.set_attr("columns", layout.events);
    nis.set_attr("lower95", lower);
    nis.set_attr("upper95", upper);
    nis.set_attr("confidence", layout.confidence);
    ev.write_int64("nis_dof", dof);
  }

  // Summary scalars.
  Group s = root.require_group("summary");
  write_summary(s, summary);

  // Diverged trials.
  std::vector<std::int64_t> diverged;
  diverged.reserve(2 * acc.diverged().size());
  for (const Divergence& d : acc.diverged()) {
    diverged.push_back(d.trial);
    diverged.push_back(d.epoch);
  }
  Dataset dv = root.write_int64("diverged", diverged.data(), {acc.diverged().size(), 2});
  dv.set_attr("columns", std::vector<std::string>{"trial", "epoch"});

  // Outage windows.
  std::vector<double> outages;
  outages.reserve(2 * meta.outages.size());
  for (const auto& w : meta.outages) {
    outages.push_back(w[0]);
    outages.push_back(w[1]);
  }
  Dataset ov = root.write("outages", outages.data(), {meta.outages.size(), 2});
  ov.set_attr("units", "s");
  if (meta.gnss) write_gnss_sky(root, *meta.gnss);
}

void write_gnss_sky(Group& group, const GnssSkyData& sky) {
  Group g = group.require_group("gnss");
  const std::size_t M = sky.time.size(), S = sky.ids.size();
  g.set_attr("min_satellites", sky.min_satellites);
  g.set_attr("max_pdop", sky.max_pdop);
  g.write("time", sky.time).set_attr("units", "s");
  g.write_int64("satellites", sky.satellites.data(), {M});
  Dataset dop = g.write("dop", sky.dop.data(), {M, 5});
  dop.set_attr("columns", std::vector<std::string>{"GDOP", "PDOP", "HDOP", "VDOP", "TDOP"});
  g.write_int64("satellite_ids", sky.ids.data(), {S});
  g.write("azimuth", sky.azimuth.data(), {M, S}).set_attr("units", "rad");
  g.write("elevation", sky.elevation.data(), {M, S}).set_attr("units", "rad");
}

// ---------------------------------------------------------------- TrialWriter

TrialWriter::TrialWriter(Group& parent, const EnsembleLayout& layout, int deflate) : layout_(layout) {
  Group trials = parent.require_group("trials");
  DatasetOptions options;
  options.deflate = deflate;
  const auto K = static_cast<std::uint64_t>(layout_.epochs());
  if (K == 0) throw Error("TrialWriter: the layout has no epochs");
  groups_.reserve(layout_.groups.size());
  for (const GroupLayout& g : layout_.groups) {
    AppendableDataset d =
        trials.create_appendable(g.name, {K, static_cast<std::uint64_t>(g.dim)}, options);
    d.set_attr("units", g.units);
    if (!g.axes.empty()) d.set_attr("axes", g.axes);
    groups_.push_back(std::move(d));
  }
  trial_.emplace(trials.create_appendable("trial", {}, options, /*integer=*/true));
  status_.emplace(trials.create_appendable("status", {}, options, /*integer=*/true));
  status_->set_attr("meaning", "0 ok, 1 diverged");
}

void TrialWriter::append(const TrialRecord& r) {
  if (r.error.size() != groups_.size()) throw Error("TrialWriter::append: record does not match the layout");
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const RowMatrixXd& e = r.error[g];
    if (static_cast<std::uint64_t>(e.rows()) != groups_[g].row_shape()[0] ||
        static_cast<std::uint64_t>(e.cols()) != groups_[g].row_shape()[1])
      throw Error("TrialWriter::append: group '" + layout_.groups[g].name + "' has the wrong size");
    groups_[g].append(e.data());
  }
  const std::int64_t index = r.trial >= 0 ? r.trial : static_cast<std::int64_t>(rows_);
  const std::int64_t status = static_cast<std::int64_t>(r.status);
  trial_->append(&index);
  status_->append(&status);
  ++rows_;
}

}  // namespace navmc::analysis::h5
