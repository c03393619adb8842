// Running a sweep; see sweep_runner.hpp for the files, resume and random numbers.
#include "study/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "analysis/io/h5.hpp"
#include "analysis/io/rewrite.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/io/temp_file.hpp"
#include "config/node.hpp"
#include "config/scenario.hpp"
#include "engine/covariance.hpp"
#include "engine/truth_cache.hpp"
#include "navmc/version.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::app {
namespace fs = std::filesystem;
namespace h5 = analysis::h5;

namespace {

// ---------------------------------------------------------------- the points' scenarios

// The node at a dotted path ("a.b[2].c"), or nullptr.
Tree* find_path(Tree& root, std::string_view dotted) {
  Tree* cur = &root;
  std::size_t pos = 0;
  while (cur != nullptr) {
    const std::size_t dot = dotted.find('.', pos);
    std::string part(dotted.substr(pos, dot == std::string_view::npos ? std::string_view::npos : dot - pos));
    long index = -1;
    if (const auto lb = part.find('['); lb != std::string::npos) {
      index = std::stol(part.substr(lb + 1));
      part = part.substr(0, lb);
    }
    Tree* next = nullptr;
    if (cur->kind == Tree::Kind::map)
      for (auto& [k, v] : cur->entries)
        if (k == part) next = v.get();
    if (next != nullptr && index >= 0)
      next = (next->kind == Tree::Kind::sequence && index < static_cast<long>(next->items.size()))
                 ? next->items[static_cast<std::size_t>(index)].get()
                 : nullptr;
    cur = next;
    if (dot == std::string_view::npos) break;
    pos = dot + 1;
  }
  return cur;
}

void stamp(Tree& t, const Origin& o) {
  t.origin = o;
  for (auto& i : t.items) stamp(*i, o);
  for (auto& e : t.entries) stamp(*e.second, o);
}

// Gives the value set at `dotted` (and the maps set_path created on the way) the
// origin of the sweep value, so that errors name the scenario line or option.
void stamp_path(Tree& root, const std::string& dotted, const Origin& o) {
  const std::string created_by = "--set " + dotted;
  std::size_t pos = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', pos);
    Tree* node = find_path(root, std::string_view(dotted).substr(0, dot));
    if (node == nullptr) return;
    if (dot == std::string::npos) {
      stamp(*node, o);
      return;
    }
    if (node->origin.file == created_by) node->origin = o;
    pos = dot + 1;
  }
}

// Everything decided before the first trial runs.
struct Plan {
  std::string scenario_path;
  TreePtr base;            // merged scenario tree (includes, --set, --trials, --seed), `sweep` removed
  std::string base_yaml;   // to_yaml(*base)
  SweepDefinition def;
  std::string name;        // scenario name (of point 0)
  fs::path out, partial, csv;
  int width = 3;           // digits of the point group names
  std::optional<fs::path> source;  // existing sweep file to continue from
  engine::TruthCache truths;       // the truth of the last trajectory generated
};

std::string point_group(const Plan& P, std::size_t p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "points/%0*zu", P.width, p);
  return buf;
}

std::string point_text(const std::vector<SweepAssignment>& a) {
  std::string s;
  for (const auto& x : a) s += (s.empty() ? "" : ", ") + x.path + "=" + x.label;
  return s;
}

// "sweep point p (key=label, ...): " before a point's messages.
std::string point_prefix(const Plan& P, std::size_t p) {
  return "sweep point " + std::to_string(p) + " (" + point_text(P.def.assignment(p)) + "): ";
}

// The scenario of point p: the base tree with each varied key set, then the normal loader.
Scenario point_scenario(const Plan& P, std::size_t p) {
  const auto assignment = P.def.assignment(p);
  TreePtr t = P.base->clone();
  try {
    for (const auto& a : assignment) {
      set_path(*t, a.path, a.value);
      stamp_path(*t, a.path, a.origin);
    }
    return scenario_from_tree(t, P.scenario_path);
  } catch (const ConfigError& e) {
    throw ConfigError(point_prefix(P, p) + e.what());
  }
}

PointLabels labels_of(const Plan& P, std::size_t p) {
  PointLabels L;
  L.index = static_cast<std::int64_t>(p);
  for (const auto& a : P.def.assignment(p)) {
    L.keys.push_back(a.path);
    L.values.push_back(a.value);
    L.labels.push_back(a.label);
  }
  return L;
}

// ---------------------------------------------------------------- before any point runs

void write_header(h5::Group& root, const Plan& P) {
  root.set_attr("navmc_version", std::string(navmc::version));
  root.set_attr("name", P.name);
  root.set_attr("scenario", P.base_yaml);
  root.set_attr("sweep_definition", P.def.canonical());
  root.set_attr("points", static_cast<std::int64_t>(P.def.point_count()));
  root.set_attr("created", h5::iso8601_utc_now());
  root.set_attr("complete", static_cast<std::int64_t>(0));
}

// Throws ConfigError when the file holds a different sweep.
void check_header(const h5::Group& root, const Plan& P, const fs::path& file) {
  auto differs = [&](const char* key, const std::string& now) {
    return !root.has_attr(key) || root.attr_string(key) != now;
  };
  std::string what;
  if (differs("navmc_version", navmc::version)) what = "another navmc version";
  else if (differs("sweep_definition", P.def.canonical())) what = "different varied keys or values";
  else if (differs("scenario", P.base_yaml)) what = "a different scenario (or --set/--trials/--seed)";
  if (!what.empty())
    throw ConfigError(file.string() + ": cannot resume: it was made with " + what +
                      "; rerun with --force (without --resume) to start the sweep over");
}

void make_plan(Plan& P, const SweepOptions& c) {
  P.scenario_path = c.scenario;
  std::vector<std::string> set = c.set;
  if (c.trials) set.push_back("trials=" + std::to_string(*c.trials));
  if (c.seed) set.push_back("seed=" + std::to_string(*c.seed));
  P.base = load_scenario_tree(c.scenario, set);
  std::optional<SweepDefinition> block;
  if (P.base->kind == Tree::Kind::map) {
    auto& e = P.base->entries;
    for (auto it = e.begin(); it != e.end(); ++it)
      if (it->first == "sweep") {
        block = parse_sweep_block(Node(it->second, "sweep"));
        e.erase(it);  // a point's own scenario carries no sweep block
        break;
      }
  }
  P.def = combine_sweep(block, c.vary, c.zip, c.target, c.method);
  P.base_yaml = to_yaml(*P.base);
  const std::size_t n = P.def.point_count();
  P.width = std::max<int>(3, static_cast<int>(std::to_string(n - 1).size()));
}

// Every point's scenario (and trajectory) before any runs; returns the most outages a point has.
std::size_t validate_points(Plan& P) {
  std::size_t outages = 0;
  for (std::size_t p = 0; p < P.def.point_count(); ++p) {
    const Scenario s = point_scenario(P, p);
    if (p == 0) P.name = s.name;
    if (P.def.method == SweepMethod::covariance) {
      try {
        engine::check_covariance_scenario(s);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(point_prefix(P, p) + P.scenario_path + ": " + e.what());
      }
    }
    outages = std::max(outages, s.gnss.outages.size());
    try {
      (void)P.truths.truth_for(s);
    } catch (const sim::TrajectoryError& e) {
      throw ConfigError(point_prefix(P, p) + P.scenario_path + ": trajectory: " + e.what());
    }
  }
  return outages;
}

// The targets' outages exist in the points.
void check_targets(const Plan& P, std::size_t outages) {
  for (const auto& t : P.def.targets) {
    if (t.metric.rfind("outage_", 0) == 0 && t.metric != "max_outage_horizontal_error") {
      const std::size_t i = std::stoul(t.metric.substr(7));
      if (i >= outages)
        throw ConfigError("target " + t.describe() + ": the points have " + std::to_string(outages) +
                          (outages == 1 ? " outage" : " outages") + " (numbered from 0)");
    }
    if (t.metric == "max_outage_horizontal_error" && outages == 0)
      throw ConfigError("target " + t.describe() + ": the scenario has no GNSS outage");
  }
}

// The output files, and the file to resume from (its sweep checked).
void prepare_files(Plan& P, const SweepOptions& c) {
  P.out = c.output.empty() ? fs::path("results/" + P.name + "-sweep.h5") : fs::path(c.output);
  P.partial = sweep_partial_path(P.out.string());
  P.csv = sweep_csv_path(P.out.string());
  if (fs::is_directory(P.out)) throw ConfigError(P.out.string() + ": output path is a directory");
  if (c.resume) {
    if (fs::exists(P.partial)) P.source = P.partial;
    else if (fs::exists(P.out)) P.source = P.out;
  } else {
    if (fs::exists(P.out) && !c.force)
      throw ConfigError(P.out.string() + ": output file exists (use --force to overwrite, --resume to reuse its points)");
    if (fs::exists(P.partial) && !c.force)
      throw ConfigError(P.partial.string() +
                        ": an interrupted sweep is here (use --resume to complete it, --force to start over)");
  }
  std::error_code ec;
  if (P.out.has_parent_path()) fs::create_directories(P.out.parent_path(), ec);
  if (ec) throw ConfigError(P.out.string() + ": cannot create output directory: " + ec.message());
  if (P.source) {
    h5::File f = h5::File::open_read(*P.source);
    check_header(f.root(), P, *P.source);
  }
}

// The plan of a sweep, every check that needs no point run made. An HDF5 error
// here (a file to resume that is not a sweep's) is bad input too.
void prepare(Plan& P, const SweepOptions& c) {
  try {
    make_plan(P, c);
    check_targets(P, validate_points(P));
    prepare_files(P, c);
  } catch (const h5::Error& e) {
    throw ConfigError(std::string(e.what()) + " (use --force without --resume to start over)");
  }
}

// ---------------------------------------------------------------- running the points

class Runner {
 public:
  Runner(Plan& plan, const SweepOptions& options, const SweepHooks& hooks)
      : P(plan), c(options), hooks_(hooks), n_(plan.def.point_count()), done_(n_, false) {}

  SweepOutcome run();

 private:
  void open_partial();
  void read_finished();
  bool stop_requested() const {
    return (hooks_.stop && hooks_.stop->load()) || (c.stop_after_points >= 0 && finished_now_ >= c.stop_after_points);
  }
  void mark_finished(std::size_t p, double seconds);
  bool hold() const;
  void insert_point(std::size_t p, const std::string& image);
  bool run_here(std::size_t p);
  void run_spread(const engine::TaskScheduler& tasks, const std::vector<std::size_t>& todo);
  void finish();
  SweepOutcome outcome(SweepOutcome::Status status) const;
  SweepOutcome interrupted(std::size_t p, bool during) const;
  SweepOutcome failed(const std::string& why) const;

  Plan& P;
  const SweepOptions& c;
  const SweepHooks& hooks_;
  std::size_t n_;
  std::vector<bool> done_;
  std::size_t n_done_ = 0;
  std::int64_t finished_now_ = 0;
  SweepTable table_;
};

// The partial file: fresh, the interrupted one, or a copy of a complete sweep.
void Runner::open_partial() {
  if (P.source && *P.source != P.out) return;
  try {
    if (P.source) {
      h5::rewrite_file(P.out, P.partial, nullptr);
    } else {
      h5::rewrite_file({}, P.partial, [&](h5::Group& root) {
        write_header(root, P);
        return true;
      });
    }
  } catch (const std::exception& e) {  // before any work: the output is not writable
    throw ConfigError(P.partial.string() + ": cannot write output: " + e.what());
  }
}

void Runner::read_finished() {
  h5::File f = h5::File::open_read(P.partial);
  for (std::size_t p = 0; p < n_; ++p)
    if (f.root().is_group(point_group(P, p))) {
      done_[p] = true;
      ++n_done_;
    }
}

void Runner::mark_finished(std::size_t p, double seconds) {
  done_[p] = true;
  ++n_done_;
  ++finished_now_;
  if (!hooks_.observer) return;
  PointReport r;
  r.point = p;
  r.finished = n_done_;
  r.points = n_;
  r.values = point_text(P.def.assignment(p));
  r.seconds = seconds;
  r.metrics = [this, p] {
    h5::File f = h5::File::open_read(P.partial);
    return read_point_metrics(f.root().open_group(point_group(P, p)));
  };
  hooks_.observer->point_finished(r);
}

// The hold_after_points test hook: true when the points are to stop here, after
// the stop flag came (it waits for it).
bool Runner::hold() const {
  if (c.hold_after_points < 0 || finished_now_ < c.hold_after_points || hooks_.stop == nullptr) return false;
  while (!hooks_.stop->load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return true;
}

// Copies the point group of a task's result into the partial file.
void Runner::insert_point(std::size_t p, const std::string& image) {
  h5::rewrite_file(P.partial, P.partial, [&](h5::Group& root) {
    h5::Group points = root.require_group("points");
    h5::File file = h5::File::open_image(image, "sweep point " + std::to_string(p));
    const std::string name = point_group(P, p).substr(std::string("points/").size());
    file.root().copy_to("point", points, name);
    return true;
  });
}

// Runs point p in this process into a copy of the partial; false when stopped during it.
bool Runner::run_here(std::size_t p) {
  const Scenario s = point_scenario(P, p);
  const sim::Truth& truth = P.truths.truth_for(s);
  PointRun run;
  run.method = P.def.method;
  run.threads = c.threads;
  run.stop = hooks_.stop;
  run.trials = hooks_.trials;
  run.points = n_;
  double seconds = 0.0;
  const bool finished = h5::rewrite_file(P.partial, P.partial, [&](h5::Group& root) {
    h5::Group g = root.create_group(point_group(P, p));
    return compute_point(g, s, truth, labels_of(P, p), run, seconds);
  });
  if (finished) mark_finished(p, seconds);
  return finished;
}

// The points themselves over the processes (MPI ranks): each runs whole
// points with its threads; this process copies each finished point into the partial.
void Runner::run_spread(const engine::TaskScheduler& tasks, const std::vector<std::size_t>& todo) {
  if (hooks_.observer) hooks_.observer->spread(todo.size(), tasks.processes());
  std::vector<std::string> payloads;
  for (const std::size_t p : todo) payloads.push_back(point_task(point_scenario(P, p), labels_of(P, p), P.def.method, c.threads));
  const auto t0 = std::chrono::steady_clock::now();
  tasks.run(
      todo.size(), [&](std::size_t i) { return payloads[i]; },
      [&](std::size_t i) { return run_point_task(payloads[i], hooks_.stop); },
      [&](std::size_t i, std::string&& bytes) {
        insert_point(todo[i], bytes);
        mark_finished(todo[i], std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        return !(c.stop_after_points >= 0 && finished_now_ >= c.stop_after_points) && !hold();
      },
      hooks_.stop);
}

// Final file: the partial plus /sweep, moved into place atomically; then the CSV table.
void Runner::finish() {
  h5::rewrite_file(P.partial, P.out, [&](h5::Group& root) {
    if (root.exists("sweep")) root.remove("sweep");
    std::vector<PointMetrics> metrics;
    for (std::size_t p = 0; p < n_; ++p) metrics.push_back(read_point_metrics(root.open_group(point_group(P, p))));
    table_ = build_table(P.def, metrics);
    h5::Group sweep = root.create_group("sweep");
    sweep.set_attr("points", static_cast<std::int64_t>(n_));
    sweep.set_attr("definition", P.def.canonical());
    write_table(sweep, table_);
    root.set_attr("complete", static_cast<std::int64_t>(1));
    return true;
  });
  std::error_code ec;
  fs::remove(P.partial, ec);
  analysis::io::write_text_atomically(P.csv, table_csv(table_));
}

SweepOutcome Runner::outcome(SweepOutcome::Status status) const {
  SweepOutcome o;
  o.status = status;
  o.name = P.name;
  o.points = n_;
  o.finished = n_done_;
  o.out = P.out;
  o.partial = P.partial;
  o.csv = P.csv;
  return o;
}

SweepOutcome Runner::interrupted(std::size_t p, bool during) const {
  SweepOutcome o = outcome(SweepOutcome::Status::interrupted);
  o.stopped_at = p;
  o.during_point = during;
  return o;
}

SweepOutcome Runner::failed(const std::string& why) const {
  SweepOutcome o = outcome(SweepOutcome::Status::failed);
  o.failure = why;
  return o;
}

SweepOutcome Runner::run() {
  open_partial();
  read_finished();
  if (hooks_.observer) hooks_.observer->started({P.name, n_, P.def.varied_keys(), P.out, P.source, n_done_});
  std::vector<std::size_t> todo;
  for (std::size_t p = 0; p < n_; ++p)
    if (!done_[p]) todo.push_back(p);
  const engine::TaskScheduler* spread = hooks_.tasks;
  if (spread && !(P.def.method == SweepMethod::covariance || todo.size() > static_cast<std::size_t>(spread->processes())))
    spread = nullptr;  // few Monte-Carlo points: each point's trials go over the processes instead
  if (spread != nullptr) {
    try {
      run_spread(*spread, todo);
    } catch (const std::runtime_error& e) {  // a process failed or was lost: its finished points are kept
      return failed(e.what());
    }
    if (n_done_ < n_) {
      std::size_t p = 0;
      while (p < n_ && done_[p]) ++p;
      return interrupted(p, false);
    }
  }
  for (std::size_t p = 0; p < n_ && spread == nullptr; ++p) {
    if (done_[p]) continue;
    if (stop_requested() || hold()) return interrupted(p, false);
    try {
      if (!run_here(p)) return interrupted(p, true);  // the copy is discarded
    } catch (const PointFailed& e) {
      return failed(e.what());
    }
  }
  finish();
  SweepOutcome o = outcome(SweepOutcome::Status::complete);
  o.table = table_;
  return o;
}

}  // namespace

std::string sweep_partial_path(const std::string& out) { return out + ".partial"; }

std::string sweep_csv_path(const std::string& out) {
  fs::path p(out);
  if (p.extension() == ".h5" || p.extension() == ".hdf5") return p.replace_extension(".csv").string();
  return out + ".csv";
}

SweepOutcome run_sweep(const SweepOptions& options, const SweepHooks& hooks) {
  Plan plan;
  prepare(plan, options);
  return Runner(plan, options, hooks).run();
}

}  // namespace navmc::app
