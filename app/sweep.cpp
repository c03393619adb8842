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

#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/io/temp_file.hpp"
#include "app/budget.hpp"
#include "app/commands.hpp"
#include "app/run.hpp"
#include "app/scenario.hpp"
#include "app/sweep_definition.hpp"
#include "app/sweep_table.hpp"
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

}  // namespace

std::string sweep_partial_path(const std::string& out) { return out + ".partial"; }

std::string sweep_csv_path(const std::string& out) {
  fs::path p(out);
  if (p.extension() == ".h5" || p.extension() == ".hdf5") return p.replace_extension(".csv").string();
  return out + ".csv";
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
    for (std::size_t p = 0; p < n; ++p) {
      if (done[p]) continue;
      if (stop_flag().load()) return interrupted(p, false);
      if (c.stop_after_points >= 0 && finished_now >= c.stop_after_points) return interrupted(p, false);
      const Scenario s = point_scenario(P, p);
      const auto assignment = P.def.assignment(p);
      const std::string key = truth_key(s);
      if (!truth || key != truth_of) {
        truth = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
        truth_of = key;
      }
      const fs::path tmp = analysis::io::temp_path_for(P.partial);
      TempGuard guard{tmp};
      fs::copy_file(P.partial, tmp, fs::copy_options::overwrite_existing);
      RunResult r;
      {
        h5::File f = h5::File::open_read_write(tmp);
        h5::Group g = f.root().create_group(point_group(P, p));
        if (P.def.method == SweepMethod::covariance) {
          // One covariance analysis (the budget layout, README "Covariance analysis").
          const auto t0 = std::chrono::steady_clock::now();
          const engine::CovarianceResult cr = engine::covariance_analysis(s, *truth, {}, &stop_flag());
          if (cr.interrupted) return interrupted(p, true);
          write_budget_file(g, s, cr);
          r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        } else {
        RunOptions opt;
        opt.threads = c.threads;
        opt.quiet = c.quiet;
        opt.stop = &stop_flag();
        opt.progress_label = "trials of point " + std::to_string(p) + " [" + std::to_string(p + 1) + "/" + std::to_string(n) + "]";
        std::optional<h5::TrialWriter> per_trial;
        if (s.output.per_trial) {
          per_trial.emplace(g, make_layout(s));
          opt.on_trial = [&](const analysis::TrialRecord& rec) { per_trial->append(rec); };
        }
        r = run_monte_carlo(s, *truth, opt);
        if (!r.complete) return interrupted(p, true);  // the guard removes the copy
        h5::RunMetadata meta;
        meta.version = navmc::version;
        meta.scenario_yaml = s.resolved_yaml;
        meta.attributes["name"] = s.name;
        meta.seed = s.seed;
        meta.created = h5::iso8601_utc_now();
        meta.trials_requested = r.trials_requested;
        meta.complete = r.complete;
        for (const auto& o : s.gnss.outages) meta.outages.push_back({o.start, o.start + o.duration});
        h5::write_run(g, *r.stats, r.summary, meta);
        }
        std::vector<std::string> keys, values, labels;
        for (const auto& a : assignment) {
          keys.push_back(a.path);
          values.push_back(a.value);
          labels.push_back(a.label);
        }
        g.set_attr("sweep_point", static_cast<std::int64_t>(p));
        g.set_attr("varied", keys);
        g.set_attr("values", values);
        g.set_attr("labels", labels);
        f.close();
      }
      fs::rename(tmp, P.partial);
      guard.path.clear();
      done[p] = true;
      ++n_done;
      ++finished_now;
      if (!c.quiet) {
        const PointMetrics m = [&] {
          h5::File f = h5::File::open_read(P.partial);
          return read_point_metrics(f.root().open_group(point_group(P, p)));
        }();
        std::fprintf(stderr, "point %zu [%zu/%zu] %s: final horizontal %.4g m, max outage horizontal %.4g m%s%s (%.1f s)\n",
                     p, p + 1, n, point_text(assignment).c_str(), m.final_horizontal_error,
                     m.max_outage_horizontal_error, m.dominant_source.empty() ? "" : ", dominant ",
                     m.dominant_source.c_str(), r.seconds);
      }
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
    write_text_atomically(P.csv, table_csv(table));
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
