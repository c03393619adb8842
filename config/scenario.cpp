#include "config/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "config/checks_config.hpp"
#include "config/filter_words.hpp"
#include "config/sensors_config.hpp"
#include "config/trajectory_config.hpp"
#include "config/vehicle_config.hpp"

namespace navmc::app {
namespace fs = std::filesystem;

namespace {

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
    if (!fs::exists(p)) f.fail("included file '" + p.string() + "' does not exist");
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
  for (const auto& d : dirs) {
    const fs::path f = fs::path(d) / (name + ".yaml");
    if (fs::exists(f)) {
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

InitialErrorSpec parse_initial_errors(const std::optional<Node>& n) {
  InitialErrorSpec s;
  if (!n) return s;
  n->check_keys({"attitude", "velocity", "position"});
  auto one = [&](const char* key, const Dim& d, Eigen::Vector3d& sigma, Eigen::Vector3d& value) {
    const auto k = n->get(key);
    if (!k) return;
    if (k->is_map()) {
      k->check_keys({"sigma", "value"});
      if (auto sg = k->get("sigma")) sigma = sg->vector3(d);
      if (auto v = k->get("value")) value = v->vector3(d, false);
    } else {
      sigma = k->vector3(d);
    }
    if ((sigma.array() < 0).any()) k->fail("a 1-sigma must not be negative");
  };
  one("attitude", dims::angle, s.attitude_sigma, s.attitude_value);
  one("velocity", dims::velocity, s.velocity_sigma, s.velocity_value);
  one("position", dims::length, s.position_sigma, s.position_value);
  return s;
}

std::int64_t ratio(double rate_hi, double rate_lo, const Node& n, const char* what) {
  const double r = rate_hi / rate_lo;
  const std::int64_t k = std::llround(r);
  if (k < 1 || std::abs(r - static_cast<double>(k)) > 1e-9 * r)
    n.fail(std::string("the IMU rate must be an integer multiple of the ") + what + " rate (ratio " +
           std::to_string(r) + ")");
  return k;
}

// A sensor or update rate of a scenario: at most the IMU rate, and dividing it
// (so that its epochs fall on IMU samples).
void check_rate(double imu_rate_hz, double rate_hz, const Node& n, const char* what) {
  if (rate_hz > imu_rate_hz * (1.0 + 1e-9)) {
    std::ostringstream os;
    os << "the " << what << " rate " << rate_hz << " Hz is above the IMU rate " << imu_rate_hz << " Hz";
    n.fail(os.str());
  }
  ratio(imu_rate_hz, rate_hz, n, what);
}

// filter.aiding against the rest of the scenario (the block itself: parse_aiding).
void check_aiding(const Scenario& s, const Node& aiding) {
  const engine::AidingSpec& a = s.filter.aiding;
  for (const char* key : {"odometer", "nonholonomic", "zero_velocity", "zero_angular_rate"}) {
    const auto k = aiding.get(key);
    if (k && k->boolean() && !s.vehicle.present) k->fail("needs a vehicle: block");
  }
  if (a.odometer && !s.vehicle.odometer.enabled)
    aiding["odometer"].fail("needs vehicle.odometer (the vehicle has no odometer)");
  if (a.vehicle_states() && s.filter.options.integration == nav::Integration::tightly_coupled)
    aiding.fail("land-vehicle aiding with tight coupling is not offered (odometer and nonholonomic need "
                "filter.integration: loosely_coupled)");
  // The aiding rate paces NHC and, with scenario detection, ZUPT / ZARU; checked only then,
  // so that the default 10 Hz does not bind a scenario that uses neither.
  const bool stationary_scenario = a.stationary_updates() && a.detection == engine::StationaryDetection::scenario;
  if (a.nonholonomic || stationary_scenario) {
    const auto r = aiding.get("rate");
    check_rate(s.imu.rate_hz, a.rate_hz, r ? *r : aiding, r ? "aiding" : "aiding (default 10 Hz)");
  }
  if (a.stationary_updates() && a.detection == engine::StationaryDetection::imu &&
      a.detector.window * s.imu.rate_hz < 2.0 - 1e-9) {
    const auto st = aiding.get("stationary");
    const auto w = st ? st->get("window") : std::nullopt;
    std::ostringstream os;
    os << "the detection window must hold at least 2 IMU samples (" << 2.0 / s.imu.rate_hz << " s at "
       << s.imu.rate_hz << " Hz)";
    (w ? *w : aiding).fail(os.str());
  }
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
  if (!fs::exists(path)) throw ConfigError(path + ": scenario file does not exist");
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
  TreePtr merged = merged_in->clone();
  const auto dirs = preset_search_path(source_file);

  // Expand presets, and give the filter its models: filter.model.X defaults to X (matched).
  TreePtr imu = expand_preset(child(*merged, "imu"), "imu", dirs);
  if (imu) put(*merged, "imu", imu);
  TreePtr filter = child(*merged, "filter");
  if (!filter) {
    filter = std::make_shared<Tree>();
    filter->kind = Tree::Kind::map;
    filter->origin = merged->origin;
    put(*merged, "filter", filter);
  }
  if (filter->kind == Tree::Kind::map) {
    TreePtr model = child(*filter, "model");
    if (!model) {
      model = std::make_shared<Tree>();
      model->kind = Tree::Kind::map;
      model->origin = filter->origin;
      put(*filter, "model", model);
    }
    if (model->kind == Tree::Kind::map) {
      for (const char* key : {"imu", "gnss", "initial_errors", "vehicle"}) {
        TreePtr own = child(*model, key);
        TreePtr base;
        if (std::string(key) == "imu" && own && child(*own, "preset")) {
          base = expand_preset(own, "filter.model.imu", dirs);
        } else {
          const TreePtr truth = child(*merged, key);
          base = truth ? truth->clone() : nullptr;
          if (base && own) merge_into(*base, *own);
          if (!base && own) base = own;
        }
        if (base) put(*model, key, base);
      }
    }
  }

  Scenario s;
  s.source_file = source_file;
  s.resolved_yaml = to_yaml(*merged);
  if (const TreePtr t = child(*merged, "trajectory")) s.trajectory_yaml = to_yaml(*t);
  const Node root(merged, "");
  root.check_keys({"name", "duration", "trials", "seed", "trajectory", "imu", "gnss", "initial_errors", "vehicle",
                   "filter", "output", "sweep", "checks", "description"});
  s.name = root.get("name") ? root["name"].string() : fs::path(source_file).stem().string();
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

  const Node imu_node = root["imu"];
  s.imu = parse_imu(imu_node);
  const std::optional<Node> gnss_node = root.get("gnss");
  if (gnss_node) {
    s.gnss = parse_gnss(*gnss_node, fs::path(source_file).parent_path().string());
  } else {
    s.gnss.enabled = false;
  }
  s.trajectory = parse_trajectory(root["trajectory"], fs::path(source_file).parent_path().string(), s.duration);
  s.initial_errors = parse_initial_errors(root.get("initial_errors"));
  const std::optional<Node> vehicle_node = root.get("vehicle");
  if (vehicle_node) {
    s.vehicle = parse_vehicle(*vehicle_node);
    if (s.vehicle.odometer.enabled)
      check_rate(s.imu.rate_hz, s.vehicle.odometer.rate_hz, (*vehicle_node)["odometer"]["rate"], "odometer");
  }

  // output
  if (auto o = root.get("output")) {
    o->check_keys({"rate", "per_trial"});
    if (auto r = o->get("rate")) s.output.rate_hz = r->quantity_in(dims::frequency, 0.0, s.imu.rate_hz, true);
    if (auto p = o->get("per_trial")) s.output.per_trial = p->boolean();
    if (auto r = o->get("rate")) ratio(s.imu.rate_hz, s.output.rate_hz, *r, "output");
  } else {
    ratio(s.imu.rate_hz, s.output.rate_hz, imu_node, "output");
  }
  if (gnss_node && s.gnss.enabled) validate_gnss(s.gnss, *gnss_node, s.imu.rate_hz, s.duration);
  if (gnss_node && s.gnss.enabled) ratio(s.imu.rate_hz, s.gnss.rate_hz, (*gnss_node)["rate"], "GNSS");

  // filter
  const Node f = root["filter"];
  f.check_keys({"architecture", "states", "discretization", "gravity_gradient", "bias_model", "consider",
                "covariance_interval", "use_velocity", "gate", "model", "integration", "aiding"});
  FilterSpec& fs_ = s.filter;
  nav::FilterOptions& fo = fs_.options;
  if (auto a = f.get("architecture")) fo.architecture = words::choose(*a, words::kArchitecture);
  if (auto st = f.get("states")) fo.states = words::choose(*st, words::kStates);
  if (auto d = f.get("discretization")) fo.discretization = words::choose(*d, words::kDiscretization);
  if (auto g = f.get("gravity_gradient")) fo.gravity_gradient = words::choose(*g, words::kGravityGradient);
  if (auto b = f.get("bias_model")) fo.bias_model = words::choose(*b, words::kBiasModel);
  if (auto c = f.get("consider")) {
    // filter.consider: [scale_factors, cross_couplings, g_sensitivity] (a list, or one word)
    fo.consider = nav::kNoTerms;
    auto add = [&](const Node& item) {
      const unsigned term = words::choose(item, words::kConsiderTerms);
      if (term & nav::estimated_terms(fo.states))
        item.fail(std::string(words::text_of(term, words::kConsiderTerms)) + " is estimated by filter.states: " +
                  std::string(words::text_of(fo.states)) + "; a term is estimated or considered, not both");
      fo.consider |= term;
    };
    if (c->is_sequence()) {
      for (std::size_t i = 0; i < c->size(); ++i) add(c->at(i));
    } else if (!c->is_null()) {
      add(*c);
    }
  }
  if (auto i = f.get("integration")) {
    fo.integration = words::choose(*i, words::kIntegration);
    if (fo.integration == nav::Integration::tightly_coupled) {
      if (!s.gnss.enabled || !s.gnss.uses_satellites())
        i->fail("tightly_coupled needs GNSS satellites: gnss.solution: least_squares (its constellation, "
                "visibility and ranging errors)");
      if (fo.consider != nav::kNoTerms)
        i->fail("tightly_coupled takes no filter.consider list (its clock states come after the estimated ones)");
    }
  }
  if (auto a = f.get("aiding")) {
    fs_.aiding = parse_aiding(*a);
    check_aiding(s, *a);
  }
  fo.vehicle_states = fs_.aiding.vehicle_states();
  if (fo.discretization == nav::Discretization::van_loan && nav::state_layout(fo).size > 33)
    f["discretization"].fail("van_loan is available up to 33 states (this filter has " +
                             std::to_string(nav::state_layout(fo).size) + "); use trapezoidal");
  if (auto c = f.get("covariance_interval")) {
    const std::int64_t k = c->integer();
    if (k < 1 || k > 1000) c->fail("covariance_interval must be between 1 and 1000 IMU steps");
    fo.covariance_interval = static_cast<int>(k);
  }
  if (auto u = f.get("use_velocity")) fs_.use_velocity = u->boolean();
  if (auto g = f.get("gate")) {
    g->check_keys({"probability"});
    fs_.gate_probability = (*g)["probability"].quantity_in(dims::none, 0.0, 1.0, true);
    if (!(fs_.gate_probability < 1.0)) (*g)["probability"].fail("gate probability must be below 1");
  }
  const Node model = f["model"];
  model.check_keys({"imu", "gnss", "initial_errors", "vehicle"});
  fs_.model_imu = parse_imu(model["imu"]);
  fs_.model_gnss = model.get("gnss") ? parse_gnss(model["gnss"], fs::path(s.source_file).parent_path().string()) : s.gnss;
  fs_.model_initial = parse_initial_errors(model.get("initial_errors"));
  if (!(std::abs(fs_.model_imu.rate_hz - s.imu.rate_hz) <= 1e-9 * s.imu.rate_hz))
    model["imu"].fail("the filter's IMU rate must equal the IMU's rate");
  if (auto mv = model.get("vehicle")) {
    // merged over vehicle: above; alone only when the scenario has no vehicle
    if (!s.vehicle.present) mv->fail("the filter's vehicle model needs a vehicle: block (the truth's vehicle)");
    fs_.model_vehicle = parse_vehicle(*mv);
    const sim::OdometerSpec& mo = fs_.model_vehicle.odometer;
    if (mo.enabled && !s.vehicle.odometer.enabled)
      (*mv)["odometer"].fail("the filter's odometer model needs vehicle.odometer (the truth's odometer)");
    if (mo.enabled && !(std::abs(mo.rate_hz - s.vehicle.odometer.rate_hz) <= 1e-9 * s.vehicle.odometer.rate_hz))
      (*mv)["odometer"]["rate"].fail("the filter's odometer rate must equal vehicle.odometer.rate");
  }
  if (s.gnss.enabled && !gnss_node) root.fail("gnss is enabled but has no settings");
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
