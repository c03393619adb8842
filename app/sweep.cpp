// `navmc sweep`: one full Monte-Carlo run per point of a parameter sweep.
//
// Files. While a sweep runs, its points accumulate in `<out>.partial`, an HDF5
// file that is always complete on disk: each point is written into a copy
// (`<out>.partial.tmp.<pid>`) that then replaces the partial by rename, so an
// interrupted or killed sweep leaves every finished point readable (h5py,
// `navmc plot`). At the end the partial, plus /sweep (table and targets), is
// moved to `<out>` the same way and the partial is removed; the table is also
// printed and written to `<out>.csv`.
//
// Resume. `--resume` continues from the partial (or re-tabulates a complete
// `<out>`): it checks that the stored sweep definition, base scenario and
// navmc version equal the current ones, keeps the points already there and
// runs the others. Every point depends only on (scenario, point values), so
// the result equals an uninterrupted sweep dataset for dataset (only the
// `created` and run-time attributes differ).
//
// Random numbers. Every point uses the scenario's seed (common random
// numbers): trial i of every point draws from the same streams, so the
// differences between points come from the parameter, not from the noise.
#include "app/sweep.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/io/temp_file.hpp"
#include "study/budget_file.hpp"
#include "app/commands.hpp"
#include "app/run.hpp"
#include "config/scenario.hpp"
#include "study/sweep_definition.hpp"
#include "study/sweep_table.hpp"
#include "engine/covariance.hpp"
#include "navmc/version.hpp"
#include "sim/trajectory/trajectory.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::app {
namespace fs = std::filesystem;
namespace h5 = analysis::h5;

namespace {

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
    throw ConfigError("sweep point " + std::to_string(p) + " (" + point_text(assignment) + "): " + e.what());
  }
}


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

// Removes a temporary file unless released.
struct TempGuard {
  fs::path path;
  ~TempGuard() {
    if (path.empty()) return;
    std::error_code ec;
    fs::remove(path, ec);
  }
};

Plan make_plan(const SweepCommand& c) {
  Plan P;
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
  return P;
}


// A point that could not be finished for a reason other than a stop (a lost MPI rank).
struct PointFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The attributes that name a point in its group.
struct PointLabels {
  std::int64_t index = 0;
  std::vector<std::string> keys, values, labels;
};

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

// Runs one point and writes its group: the run layout (Monte Carlo) or the
// budget layout (covariance), then the point's attributes. False when stopped
// before it finished (the group is then to be discarded). The same code for a
// point run here and one run on another MPI rank (run_point_task).
bool compute_point(h5::Group& g, const Scenario& s, const sim::Truth& truth, SweepMethod method, const PointLabels& L,
                   const RunOptions& opt, double& seconds) {
  if (method == SweepMethod::covariance) {
    const auto t0 = std::chrono::steady_clock::now();
    const engine::CovarianceResult cr = engine::covariance_analysis(s, truth, {}, opt.stop);
    if (cr.interrupted) return false;
    write_budget_file(g, s, cr);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else {
    RunOptions o = opt;
    std::optional<h5::TrialWriter> per_trial;
    if (s.output.per_trial) {
      per_trial.emplace(g, make_layout(s));
      o.on_trial = [&](const analysis::TrialRecord& rec) { per_trial->append(rec); };
    }
    const RunResult r = run_monte_carlo(s, truth, o);
    if (!r.ended_by.empty()) throw PointFailed(r.ended_by);  // e.g. a lost MPI rank: the point is not kept
    if (!r.complete) return false;
    h5::write_run(g, *r.stats, r.summary, run_metadata(s, truth, r));
    seconds = r.seconds;
  }
  g.set_attr("sweep_point", L.index);
  g.set_attr("varied", L.keys);
  g.set_attr("values", L.values);
  g.set_attr("labels", L.labels);
  return true;
}

// A point as a task for another process (engine/tasks.hpp): length-prefixed fields.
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

std::string point_task(const Plan& P, std::size_t p, int threads) {
  const Scenario s = point_scenario(P, p);
  const PointLabels L = labels_of(P, p);
  std::string t;
  put(t, std::to_string(L.index));
  put(t, P.def.method == SweepMethod::covariance ? "covariance" : "monte_carlo");
  put(t, std::to_string(threads));
  put_list(t, L.keys);
  put_list(t, L.values);
  put_list(t, L.labels);
  put(t, s.resolved_yaml);
  put(t, s.source_file);
  return t;
}

// Copies the point groups of the task results into the partial file (one
// copy and rename, as for a point run here).
void insert_points(const Plan& P, const std::vector<std::pair<std::size_t, const std::string*>>& results) {
  const fs::path tmp = analysis::io::temp_path_for(P.partial);
  TempGuard guard{tmp};
  fs::copy_file(P.partial, tmp, fs::copy_options::overwrite_existing);
  {
    h5::File f = h5::File::open_read_write(tmp);
    h5::Group points = f.root().require_group("points");
    for (const auto& [p, bytes] : results) {
      h5::File image = h5::File::open_image(*bytes, "sweep point " + std::to_string(p));
      const std::string name = point_group(P, p).substr(std::string("points/").size());
      image.root().copy_to("point", points, name);
    }
    f.close();
  }
  fs::rename(tmp, P.partial);
  guard.path.clear();
}

}  // namespace

std::string sweep_partial_path(const std::string& out) { return out + ".partial"; }

std::string sweep_csv_path(const std::string& out) {
  fs::path p(out);
  if (p.extension() == ".h5" || p.extension() == ".hdf5") return p.replace_extension(".csv").string();
  return out + ".csv";
}

std::string run_point_task(const std::string& payload, const std::atomic<bool>* stop) {
  std::string_view in(payload);
  PointLabels L;
  L.index = std::stoll(get(in));
  const SweepMethod method = get(in) == "covariance" ? SweepMethod::covariance : SweepMethod::monte_carlo;
  const int threads = std::stoi(get(in));
  L.keys = get_list(in);
  L.values = get_list(in);
  L.labels = get_list(in);
  const std::string yaml = get(in), source = get(in);
  const Scenario s = scenario_from_tree(parse_yaml_text(yaml, source), source);
  if (s.resolved_yaml != yaml)
    throw std::runtime_error("sweep point " + std::to_string(L.index) +
                             ": the scenario resolves differently here (another navmc version, or different preset "
                             "files at " + source + "?)");
  // The truth of the last trajectory (consecutive points often share it); one
  // caller at a time: a worker's main thread, or rank 0's.
  static std::optional<sim::Truth> truth;
  static std::string truth_of;
  const std::string key = truth_key(s);
  if (!truth || key != truth_of) {
    truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
    truth_of = key;
  }
  static const engine::LocalScheduler here;  // the point's trials run on this process
  RunOptions opt;
  opt.threads = threads;
  opt.quiet = true;
  opt.stop = stop;
  opt.scheduler = &here;
  h5::File f = h5::File::create_in_memory("sweep point " + std::to_string(L.index));
  h5::Group g = f.root().create_group("point");
  double seconds = 0.0;
  if (!compute_point(g, s, *truth, method, L, opt, seconds)) return {};
  return f.image();
}

int cmd_sweep(const SweepCommand& c) {
  Plan P;
  std::size_t n = 0;
  std::optional<fs::path> source;  // existing sweep file to continue from
  std::optional<sim::Truth> truth;  // the truth of the last trajectory generated
  std::string truth_of;
  try {
    P = make_plan(c);
    n = P.def.point_count();
    // Validate every point (and its trajectory) before running any.
    std::size_t outages = 0;
    for (std::size_t p = 0; p < n; ++p) {
      const Scenario s = point_scenario(P, p);
      if (p == 0) P.name = s.name;
      if (P.def.method == SweepMethod::covariance) {
        try {
          engine::check_covariance_scenario(s);
        } catch (const std::invalid_argument& e) {
          throw ConfigError("sweep point " + std::to_string(p) + " (" + point_text(P.def.assignment(p)) + "): " +
                            c.scenario + ": " + e.what());
        }
      }
      outages = std::max(outages, s.gnss.outages.size());
      const std::string key = truth_key(s);
      if (key != truth_of) {
        try {
          truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
        } catch (const sim::TrajectoryError& e) {
          throw ConfigError("sweep point " + std::to_string(p) + " (" + point_text(P.def.assignment(p)) +
                            "): " + c.scenario + ": trajectory: " + e.what());
        }
        truth_of = key;
      }
    }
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
    // Output files.
    P.out = c.output.empty() ? fs::path("results/" + P.name + "-sweep.h5") : fs::path(c.output);
    P.partial = sweep_partial_path(P.out.string());
    P.csv = sweep_csv_path(P.out.string());
    if (fs::is_directory(P.out)) throw ConfigError(P.out.string() + ": output path is a directory");
    if (c.resume) {
      if (fs::exists(P.partial)) source = P.partial;
      else if (fs::exists(P.out)) source = P.out;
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
    if (source) {
      h5::File f = h5::File::open_read(*source);
      check_header(f.root(), P, *source);
    }
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  } catch (const h5::Error& e) {
    error_line(std::string(e.what()) + " (use --force without --resume to start over)");
    return kExitBadInput;
  }

  try {
    // The partial file: fresh, the interrupted one, or a copy of a complete sweep.
    if (!source || *source == P.out) {
      const fs::path tmp = analysis::io::temp_path_for(P.partial);
      TempGuard guard{tmp};
      try {
        if (source) {
          fs::copy_file(P.out, tmp, fs::copy_options::overwrite_existing);
        } else {
          h5::File f = h5::File::create(tmp);
          write_header(f.root(), P);
          f.close();
        }
        fs::rename(tmp, P.partial);
      } catch (const std::exception& e) {  // before any work: the output is not writable
        error_line(P.partial.string() + ": cannot write output: " + e.what());
        return kExitBadInput;
      }
      guard.path.clear();
    }
    std::vector<bool> done(n, false);
    std::size_t n_done = 0;
    {
      h5::File f = h5::File::open_read(P.partial);
      for (std::size_t p = 0; p < n; ++p)
        if (f.root().is_group(point_group(P, p))) {
          done[p] = true;
          ++n_done;
        }
    }
    if (!c.quiet) {
      std::string keys;
      for (const auto& k : P.def.varied_keys()) keys += (keys.empty() ? "" : ", ") + k;
      std::fprintf(stderr, "navmc sweep: %s: %zu point%s varying %s -> %s\n", P.name.c_str(), n, n == 1 ? "" : "s",
                   keys.c_str(), P.out.string().c_str());
      if (source) std::fprintf(stderr, "  resuming: %zu of %zu points already in %s\n", n_done, n, source->string().c_str());
    }

    std::int64_t finished_now = 0;
    auto interrupted = [&](std::size_t p, bool during) {
      std::fprintf(stderr,
                   "navmc: interrupted%s; %zu of %zu points are finished in %s\n"
                   "navmc: complete the sweep with the same command and --resume\n",
                   during ? (" during point " + std::to_string(p) + " (its trials are discarded)").c_str() : "",
                   n_done, n, P.partial.string().c_str());
      return kExitInterrupted;
    };
    // A rank failed or was lost: the finished points stay for --resume.
    auto failed = [&](const std::string& why) {
      error_line(why);
      std::fprintf(stderr, "navmc: %zu of %zu points are finished in %s; complete the sweep with --resume\n", n_done, n,
                   P.partial.string().c_str());
      return kExitRuntime;
    };
    auto report_point = [&](std::size_t p, double seconds) {
      if (c.quiet) return;
      const PointMetrics m = [&] {
        h5::File f = h5::File::open_read(P.partial);
        return read_point_metrics(f.root().open_group(point_group(P, p)));
      }();
      std::fprintf(stderr, "point %zu [%zu/%zu] %s: final horizontal %.4g m, max outage horizontal %.4g m%s%s (%.1f s)\n",
                   p, n_done, n, point_text(P.def.assignment(p)).c_str(), m.final_horizontal_error,
                   m.max_outage_horizontal_error, m.dominant_source.empty() ? "" : ", dominant ",
                   m.dominant_source.c_str(), seconds);
    };
    std::vector<std::size_t> todo;
    for (std::size_t p = 0; p < n; ++p)
      if (!done[p]) todo.push_back(p);
    const engine::TaskScheduler* spread = task_scheduler();
    if (spread && !(P.def.method == SweepMethod::covariance || todo.size() > static_cast<std::size_t>(spread->processes())))
      spread = nullptr;  // few Monte-Carlo points: each point's trials go over the ranks instead
    if (spread != nullptr) {
      // The points themselves over the processes (MPI ranks): each runs whole
      // points with its threads; rank 0 copies each finished point into the partial.
      if (!c.quiet)
        std::fprintf(stderr, "  %zu points over %d ranks\n", todo.size(), spread->processes());
      std::vector<std::string> tasks;
      for (const std::size_t p : todo) tasks.push_back(point_task(P, p, c.threads));
      const auto t0 = std::chrono::steady_clock::now();
      try {
        spread->run(
            todo.size(), [&](std::size_t i) { return tasks[i]; },
            [&](std::size_t i) { return run_point_task(tasks[i], &stop_flag()); },
            [&](std::size_t i, std::string&& bytes) {
              insert_points(P, {{todo[i], &bytes}});
              done[todo[i]] = true;
              ++n_done;
              ++finished_now;
              report_point(todo[i], std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
              return !(c.stop_after_points >= 0 && finished_now >= c.stop_after_points);
            },
            &stop_flag());
      } catch (const std::runtime_error& e) {  // a rank failed or was lost: its finished points are kept
        return failed(e.what());
      }
      if (n_done < n) {
        std::size_t p = 0;
        while (p < n && done[p]) ++p;
        return interrupted(p, false);
      }
    }
    for (std::size_t p = 0; p < n && spread == nullptr; ++p) {
      if (done[p]) continue;
      if (stop_flag().load()) return interrupted(p, false);
      if (c.stop_after_points >= 0 && finished_now >= c.stop_after_points) return interrupted(p, false);
      const Scenario s = point_scenario(P, p);
      const std::string key = truth_key(s);
      if (!truth || key != truth_of) {
        truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
        truth_of = key;
      }
      const fs::path tmp = analysis::io::temp_path_for(P.partial);
      TempGuard guard{tmp};
      fs::copy_file(P.partial, tmp, fs::copy_options::overwrite_existing);
      double seconds = 0.0;
      {
        h5::File f = h5::File::open_read_write(tmp);
        h5::Group g = f.root().create_group(point_group(P, p));
        RunOptions opt;
        opt.threads = c.threads;
        opt.quiet = c.quiet;
        opt.stop = &stop_flag();
        opt.progress_label = "trials of point " + std::to_string(p) + " [" + std::to_string(p + 1) + "/" + std::to_string(n) + "]";
        try {
          if (!compute_point(g, s, *truth, P.def.method, labels_of(P, p), opt, seconds))
            return interrupted(p, true);  // the guard removes the copy
        } catch (const PointFailed& e) {
          return failed(e.what());
        }
        f.close();
      }
      fs::rename(tmp, P.partial);
      guard.path.clear();
      done[p] = true;
      ++n_done;
      ++finished_now;
      report_point(p, seconds);
    }

    // Final file: the partial plus /sweep, moved into place atomically.
    SweepTable table;
    {
      const fs::path tmp = analysis::io::temp_path_for(P.out);
      TempGuard guard{tmp};
      fs::copy_file(P.partial, tmp, fs::copy_options::overwrite_existing);
      h5::File f = h5::File::open_read_write(tmp);
      if (f.root().exists("sweep")) f.root().remove("sweep");
      std::vector<PointMetrics> metrics;
      for (std::size_t p = 0; p < n; ++p) metrics.push_back(read_point_metrics(f.root().open_group(point_group(P, p))));
      try {
        table = build_table(P.def, metrics);
      } catch (const ConfigError& e) {
        error_line(e.what());
        return kExitBadInput;
      }
      h5::Group sweep = f.root().create_group("sweep");
      sweep.set_attr("points", static_cast<std::int64_t>(n));
      sweep.set_attr("definition", P.def.canonical());
      write_table(sweep, table);
      f.root().set_attr("complete", static_cast<std::int64_t>(1));
      f.close();
      fs::rename(tmp, P.out);
      guard.path.clear();
    }
    std::error_code ec;
    fs::remove(P.partial, ec);
    analysis::io::write_text_atomically(P.csv, table_csv(table));
    std::cout << "\nnavmc sweep: " << P.name << " (" << n << (n == 1 ? " point" : " points") << ")\n"
              << format_table(table);
    if (!table.targets.empty()) std::cout << "\n" << format_targets(table);
    std::cout << "  results: " << P.out.string() << "\n  table:   " << P.csv.string() << "\n";
    std::cout.flush();
    return kExitOk;
  } catch (const ConfigError& e) {
    error_line(e.what());
    return kExitBadInput;
  } catch (const sim::TrajectoryError& e) {
    error_line(c.scenario + ": trajectory: " + e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    error_line(e.what());
    return kExitRuntime;
  }
}

}  // namespace navmc::app
