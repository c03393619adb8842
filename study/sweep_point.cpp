// One sweep point and its task; see sweep_point.hpp.
#include "study/sweep_point.hpp"

#include <chrono>
#include <optional>
#include <string_view>

#include "analysis/io/run_file.hpp"
#include "config/node.hpp"
#include "config/scenario.hpp"
#include "engine/covariance.hpp"
#include "engine/trial.hpp"
#include "engine/truth_cache.hpp"
#include "study/budget_file.hpp"
#include "study/run_metadata.hpp"

namespace navmc::app {
namespace h5 = analysis::h5;

namespace {

// Length-prefixed fields: "<size>:<bytes>".
void put(std::string& out, const std::string& field) {
  out += std::to_string(field.size());
  out += ':';
  out += field;
}
std::string get(std::string_view& in) {
  const std::size_t colon = in.find(':');
  if (colon == std::string_view::npos) throw std::runtime_error("malformed sweep point task");
  const std::size_t n = std::stoul(std::string(in.substr(0, colon)));
  if (in.size() < colon + 1 + n) throw std::runtime_error("malformed sweep point task");
  std::string field(in.substr(colon + 1, n));
  in.remove_prefix(colon + 1 + n);
  return field;
}
void put_list(std::string& out, const std::vector<std::string>& v) {
  put(out, std::to_string(v.size()));
  for (const auto& x : v) put(out, x);
}
std::vector<std::string> get_list(std::string_view& in) {
  std::vector<std::string> v(std::stoul(get(in)));
  for (auto& x : v) x = get(in);
  return v;
}

bool compute_covariance(h5::Group& g, const engine::Scenario& s, const sim::Truth& truth, const PointRun& run,
                        double& seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  const engine::CovarianceResult cr = engine::covariance_analysis(s, truth, {}, run.stop);
  if (cr.interrupted) return false;
  write_budget_file(g, s, cr);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

bool compute_monte_carlo(h5::Group& g, const engine::Scenario& s, const sim::Truth& truth, const PointLabels& L,
                         const PointRun& run, double& seconds) {
  engine::RunOptions o;
  o.threads = run.threads;
  o.stop = run.stop;
  std::optional<h5::TrialWriter> per_trial;
  if (s.output.per_trial) {
    per_trial.emplace(g, make_layout(s));
    o.on_trial = [&](const analysis::TrialRecord& rec) { per_trial->append(rec); };
  }
  const engine::RunResult r = run.trials(s, truth, o, static_cast<std::size_t>(L.index), run.points);
  if (!r.ended_by.empty()) throw PointFailed(r.ended_by);  // e.g. a lost MPI rank: the point is not kept
  if (!r.complete) return false;
  h5::write_run(g, *r.stats, r.summary, run_metadata(s, truth, r));
  seconds = r.seconds;
  return true;
}

}  // namespace

bool compute_point(h5::Group& g, const engine::Scenario& s, const sim::Truth& truth, const PointLabels& L,
                   const PointRun& run, double& seconds) {
  const bool finished = run.method == SweepMethod::covariance ? compute_covariance(g, s, truth, run, seconds)
                                                              : compute_monte_carlo(g, s, truth, L, run, seconds);
  if (!finished) return false;
  g.set_attr("sweep_point", L.index);
  g.set_attr("varied", L.keys);
  g.set_attr("values", L.values);
  g.set_attr("labels", L.labels);
  return true;
}

std::string point_task(const engine::Scenario& s, const PointLabels& L, SweepMethod method, int threads) {
  std::string t;
  put(t, std::to_string(L.index));
  put(t, method == SweepMethod::covariance ? "covariance" : "monte_carlo");
  put(t, std::to_string(threads));
  put_list(t, L.keys);
  put_list(t, L.values);
  put_list(t, L.labels);
  put(t, s.resolved_yaml);
  put(t, s.source_file);
  return t;
}

std::string run_point_task(const std::string& payload, const std::atomic<bool>* stop) {
  std::string_view in(payload);
  PointLabels L;
  L.index = std::stoll(get(in));
  PointRun run;
  run.method = get(in) == "covariance" ? SweepMethod::covariance : SweepMethod::monte_carlo;
  run.threads = std::stoi(get(in));
  run.stop = stop;
  L.keys = get_list(in);
  L.values = get_list(in);
  L.labels = get_list(in);
  const std::string yaml = get(in), source = get(in);
  const engine::Scenario s = scenario_from_tree(parse_yaml_text(yaml, source), source);
  if (s.resolved_yaml != yaml)
    throw std::runtime_error("sweep point " + std::to_string(L.index) +
                             ": the scenario resolves differently here (another navmc version, or different preset "
                             "files at " + source + "?)");
  // The truth of the last trajectory (consecutive points often share it); one
  // caller at a time: a worker's main thread, or rank 0's.
  static engine::TruthCache truths;
  const sim::Truth& truth = truths.truth_for(s);
  run.trials = [](const engine::Scenario& sc, const sim::Truth& t, const engine::RunOptions& options, std::size_t,
                  std::size_t) {
    static const engine::LocalScheduler here;  // the point's trials run on this process
    engine::RunOptions o = options;
    o.scheduler = &here;
    return engine::run_ensemble(sc, t, o);
  };
  h5::File f = h5::File::create_in_memory("sweep point " + std::to_string(L.index));
  h5::Group g = f.root().create_group("point");
  double seconds = 0.0;
  if (!compute_point(g, s, truth, L, run, seconds)) return {};
  return f.image();
}

}  // namespace navmc::app
