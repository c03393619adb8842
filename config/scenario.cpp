#include "config/scenario.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "config/checks_config.hpp"
#include "config/filter_config.hpp"
#include "config/initial_errors_config.hpp"
#include "config/rates.hpp"
#include "config/sensors_config.hpp"
#include "config/trajectory_config.hpp"
#include "config/vehicle_config.hpp"

namespace navmc::app {
namespace fs = std::filesystem;

namespace {

// Whether a regular file stands at p; never throws (a name too long for the file system is "no").
bool file_exists(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

constexpr std::int64_t kMaxTrials = 10'000'000;

TreePtr child(const Tree& t, std::string_view key) {
  if (t.kind != Tree::Kind::map) return nullptr;
  for (const auto& [k, v] : t.entries)
    if (k == key) return v;
  return nullptr;
}

void put(Tree& t, const std::string& key, TreePtr value) {
  if (t.kind == Tree::Kind::null) t.kind = Tree::Kind::map;
  for (auto& [k, v] : t.entries)
    if (k == key) {
      v = std::move(value);
      return;
    }
  t.entries.emplace_back(key, std::move(value));
}

void erase(Tree& t, std::string_view key) {
  std::erase_if(t.entries, [&](const auto& e) { return e.first == key; });
}

// `include: file` or `include: [a, b]`: included files lie underneath, the
// including file on top. Paths are relative to the including file.
TreePtr load_with_includes(const std::string& path, int depth) {
  TreePtr t = parse_yaml_file(path);
  if (t->kind == Tree::Kind::null) {
    t->kind = Tree::Kind::map;
  }
  Node root(t, "");
  if (!root.is_map()) root.fail("a scenario file must be a map of keys");
  const auto inc = root.get("include");
  if (!inc) return t;
  if (depth > 8) inc->fail("includes nested more than 8 deep (a cycle?)");
  std::vector<Node> files;
  if (inc->is_sequence()) {
    for (std::size_t i = 0; i < inc->size(); ++i) files.push_back(inc->at(i));
  } else {
    files.push_back(*inc);
  }
  auto base = std::make_shared<Tree>();
  base->kind = Tree::Kind::map;
  base->origin = t->origin;
  for (const Node& f : files) {
    fs::path p = f.string();
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    if (!file_exists(p)) f.fail("included file '" + p.string() + "' does not exist");
    merge_into(*base, *load_with_includes(p.string(), depth + 1));
  }
  erase(*t, "include");
  erase(*base, "include");
  merge_into(*base, *t);
  return base;
}

std::vector<std::string> preset_names(const std::vector<std::string>& dirs) {
  std::vector<std::string> names;
  for (const auto& d : dirs) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

// imu tree with `preset: name` -> preset file underneath, the tree's own keys on top.
TreePtr expand_preset(const TreePtr& imu, const std::string& imu_path, const std::vector<std::string>& dirs) {
  if (!imu || imu->kind != Tree::Kind::map) return imu;
  const TreePtr p = child(*imu, "preset");
  if (!p) return imu;
  const Node pn(p, imu_path + ".preset");
  const std::string name = pn.string();
  // A preset is a file name in the preset directories, not a path: no separators, no "..".
  const bool plain = !name.empty() && name.size() <= 64 && name.find_first_of("/\\") == std::string::npos &&
                     name != "." && name != "..";
  for (const auto& d : dirs) {
    if (!plain) break;
    const fs::path f = fs::path(d) / (name + ".yaml");
    if (file_exists(f)) {
      TreePtr base = parse_yaml_file(f.string());
      Node b(base, imu_path);
      if (!b.is_map()) b.fail("preset file is not a map of imu keys");
      if (child(*base, "preset")) b.fail("a preset file may not name another preset");
      merge_into(*base, *imu);
      return base;
    }
  }
  const std::string near = closest_match(name, preset_names(dirs));
  std::string all;
  for (const auto& n : preset_names(dirs)) all += (all.empty() ? "" : ", ") + n;
  pn.fail("unknown IMU preset '" + name + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
          "; presets: " + all);
}

// An empty map at `origin`, for the blocks the loader adds.
TreePtr empty_map(const Origin& origin) {
  auto t = std::make_shared<Tree>();
  t->kind = Tree::Kind::map;
  t->origin = origin;
  return t;
}

// The filter's models: filter.model.X defaults to X (matched), the truth's
// block underneath and the model's own keys on top; an imu model with a
// preset of its own is that preset under its keys.
void give_filter_models(Tree& merged, const std::vector<std::string>& dirs) {
  TreePtr filter = child(merged, "filter");
  if (!filter) {
    filter = empty_map(merged.origin);
    put(merged, "filter", filter);
  }
  if (filter->kind != Tree::Kind::map) return;
  TreePtr model = child(*filter, "model");
  if (!model) {
    model = empty_map(filter->origin);
    put(*filter, "model", model);
  }
  if (model->kind != Tree::Kind::map) return;
  for (const char* key : {"imu", "gnss", "initial_errors", "vehicle"}) {
    TreePtr own = child(*model, key);
    TreePtr base;
    if (std::string(key) == "imu" && own && child(*own, "preset")) {
      base = expand_preset(own, "filter.model.imu", dirs);
    } else {
      const TreePtr truth = child(merged, key);
      base = truth ? truth->clone() : nullptr;
      if (base && own) merge_into(*base, *own);
      if (!base && own) base = own;
    }
    if (base) put(*model, key, base);
  }
}

// The tree the scenario is read from: presets expanded, the filter given its models.
TreePtr resolve_tree(const TreePtr& merged_in, const std::vector<std::string>& dirs) {
  TreePtr merged = merged_in->clone();
  TreePtr imu = expand_preset(child(*merged, "imu"), "imu", dirs);
  if (imu) put(*merged, "imu", imu);
  give_filter_models(*merged, dirs);
  return merged;
}

// name, duration, trials, seed.
void parse_run(const Node& root, Scenario& s) {
  s.name = root.get("name") ? root["name"].string() : fs::path(s.source_file).stem().string();
  if (s.name.empty() || s.name.find('/') != std::string::npos) root["name"].fail("name must be a non-empty word");
  s.duration = root["duration"].quantity_in(dims::time, 0.0, 30 * 86400.0, true);
  if (auto t = root.get("trials")) {
    s.trials = t->integer();
    if (s.trials < 1 || s.trials > kMaxTrials)
      t->fail("trials must be between 1 and " + std::to_string(kMaxTrials));
  } else {
    s.trials = 100;
  }
  if (auto sd = root.get("seed")) {
    const std::int64_t v = sd->integer();
    if (v < 0) sd->fail("seed must be a non-negative integer");
    s.seed = static_cast<std::uint64_t>(v);
  }
}

// The truth's sections: imu, gnss, trajectory, initial_errors, vehicle.
void parse_truth(const Node& root, Scenario& s) {
  const std::string dir = fs::path(s.source_file).parent_path().string();
  s.imu = parse_imu(root["imu"]);
  if (const std::optional<Node> gnss_node = root.get("gnss")) {
    s.gnss = parse_gnss(*gnss_node, dir);
  } else {
    s.gnss.enabled = false;
  }
  s.trajectory = parse_trajectory(root["trajectory"], dir, s.duration);
  s.initial_errors = parse_initial_errors(root.get("initial_errors"));
  if (const std::optional<Node> vehicle_node = root.get("vehicle")) {
    s.vehicle = parse_vehicle(*vehicle_node);
    if (s.vehicle.odometer.enabled)
      check_rate(s.imu.rate_hz, s.vehicle.odometer.rate_hz, (*vehicle_node)["odometer"]["rate"], "odometer");
  }
}

// output, then the rates and outages of the GNSS against the IMU and the run.
void parse_output(const Node& root, Scenario& s) {
  if (auto o = root.get("output")) {
    o->check_keys({"rate", "per_trial"});
    if (auto r = o->get("rate")) s.output.rate_hz = r->quantity_in(dims::frequency, 0.0, s.imu.rate_hz, true);
    if (auto p = o->get("per_trial")) s.output.per_trial = p->boolean();
    if (auto r = o->get("rate")) rate_ratio(s.imu.rate_hz, s.output.rate_hz, *r, "output");
  } else {
    rate_ratio(s.imu.rate_hz, s.output.rate_hz, root["imu"], "output");
  }
  const std::optional<Node> gnss_node = root.get("gnss");
  if (gnss_node && s.gnss.enabled) validate_gnss(s.gnss, *gnss_node, s.imu.rate_hz, s.duration);
  if (gnss_node && s.gnss.enabled) rate_ratio(s.imu.rate_hz, s.gnss.rate_hz, (*gnss_node)["rate"], "GNSS");
}

}  // namespace

std::vector<std::string> preset_search_path(const std::string& scenario_file) {
  const fs::path dir = fs::path(scenario_file).parent_path();
  std::vector<std::string> d;
  d.push_back((dir / "presets").string());
  d.push_back((dir / ".." / "presets").string());
  d.push_back((dir / ".." / "scenarios" / "presets").string());
  d.push_back(std::string(NAVMC_DEFAULT_SCENARIO_DIR) + "/presets");
  return d;
}

TreePtr load_scenario_tree(const std::string& path, const std::vector<std::string>& set_overrides) {
  if (!file_exists(path)) throw ConfigError(path + ": scenario file does not exist");
  TreePtr t = load_with_includes(path, 0);
  for (const auto& s : set_overrides) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--set " + s + ": expected key.path=value");
    set_path(*t, s.substr(0, eq), s.substr(eq + 1));
  }
  return t;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& set_overrides) {
  return scenario_from_tree(load_scenario_tree(path, set_overrides), path);
}

Scenario scenario_from_tree(const TreePtr& merged_in, const std::string& source_file) {
  const TreePtr merged = resolve_tree(merged_in, preset_search_path(source_file));
  Scenario s;
  s.source_file = source_file;
  s.resolved_yaml = to_yaml(*merged);
  if (const TreePtr t = child(*merged, "trajectory")) s.trajectory_yaml = to_yaml(*t);
  const Node root(merged, "");
  root.check_keys({"name", "duration", "trials", "seed", "trajectory", "imu", "gnss", "initial_errors", "vehicle",
                   "filter", "output", "sweep", "checks", "description"});
  parse_run(root, s);
  parse_truth(root, s);
  parse_output(root, s);
  s.filter = parse_filter(root["filter"], s);
  if (s.gnss.enabled && !root.get("gnss")) root.fail("gnss is enabled but has no settings");
  if (auto c = root.get("checks")) {
    s.checks = parse_checks(*c);
    s.has_checks = true;
  }
  return s;
}

std::string describe(const Scenario& s) {
  std::ostringstream os;
  os << "# navmc resolved scenario: " << s.source_file << "\n"
     << "# duration " << format_si(s.duration, dims::time) << ", " << s.imu_steps() << " IMU steps at "
     << format_si(s.imu.rate_hz, dims::frequency) << ", " << s.trials << " trials, seed " << s.seed << "\n"
     << "# statistics every " << s.steps_per_output() << " IMU steps";
  if (s.gnss.enabled) os << ", GNSS every " << s.steps_per_gnss() << " IMU steps";
  const nav::StateLayout L = nav::state_layout(s.filter.options);
  os << "\n# filter: " << L.size << " states";
  if (L.considered() > 0) os << " (" << L.estimated << " estimated, " << L.considered() << " considered)";
  os << "\n"
     << "# values below are as written (units as given); SI inside\n"
     << s.resolved_yaml;
  if (!s.resolved_yaml.empty() && s.resolved_yaml.back() != '\n') os << "\n";
  os << "---\n" << describe_effective(s);
  return os.str();
}

}  // namespace navmc::app
