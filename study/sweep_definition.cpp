#include "study/sweep_definition.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <set>

#include "analysis/strings.hpp"

namespace navmc::app {
using analysis::fmt;
using analysis::trim;

namespace {

// One-line flow rendering of a tree, for labels ("[1 ug, 2 ug, 0]", "{start: 300 s, duration: 60 s}").
std::string flow(const Tree& t) {
  switch (t.kind) {
    case Tree::Kind::null:
      return "null";
    case Tree::Kind::scalar:
      return t.scalar;
    case Tree::Kind::sequence: {
      std::string s = "[";
      for (std::size_t i = 0; i < t.items.size(); ++i) s += (i ? ", " : "") + flow(*t.items[i]);
      return s + "]";
    }
    case Tree::Kind::map: {
      std::string s = "{";
      for (std::size_t i = 0; i < t.entries.size(); ++i)
        s += (i ? ", " : "") + t.entries[i].first + ": " + flow(*t.entries[i].second);
      return s + "}";
    }
  }
  return "";
}

// YAML text that set_path parses back into the same tree (the emitter quotes where needed).
std::string yaml_text(const Tree& t) {
  std::string s = to_yaml(t);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

void check_path(const std::string& path, const std::string& where) {
  if (path.empty()) throw ConfigError(where + ": empty key path");
  static const std::regex part(R"([A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])?)");
  std::size_t pos = 0;
  while (true) {
    const std::size_t dot = path.find('.', pos);
    const std::string p = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (!std::regex_match(p, part)) throw ConfigError(where + ": malformed key path '" + path + "'");
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  if (path == "sweep" || path.rfind("sweep.", 0) == 0 || path.rfind("sweep[", 0) == 0)
    throw ConfigError(where + ": the sweep block itself cannot be varied");
}

// "file:line: key.path" of a node, for messages built here.
std::string where_of(const Node& n) {
  std::string w = n.origin().file;
  if (n.origin().line > 0) w.append(":").append(std::to_string(n.origin().line));
  w.append(": ").append(n.path());
  return w;
}

// Values of one key from a YAML node: a list, or a range scalar.
SweepKey key_from_node(const std::string& path, const Node& n) {
  const std::string where = where_of(n);
  check_path(path, where);
  if (n.is_scalar()) {
    auto r = parse_range(n.string(), where);
    if (!r) n.fail("expected a list of values or a range 'lo .. hi, N log points'");
    r->path = path;
    for (auto& o : r->origins) o = n.origin();
    return *r;
  }
  if (!n.is_sequence()) n.fail("expected a list of values or a range 'lo .. hi, N log points'");
  if (n.size() == 0) n.fail("a varied key needs at least one value");
  SweepKey k;
  k.path = path;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const Node item = n.at(i);
    k.values.push_back(yaml_text(*item.tree()));
    k.labels.push_back(flow(*item.tree()));
    k.origins.push_back(item.origin());
  }
  return k;
}

std::vector<SweepKey> keys_from_map(const Node& m) {
  m.expect_map();
  std::vector<SweepKey> keys;
  for (const std::string& path : m.keys()) keys.push_back(key_from_node(path, m[path]));
  return keys;
}

const char* const kMetricsLength[] = {"final_horizontal_error", "final_vertical_error", "rms_horizontal_error",
                                      "rms_vertical_error",     "cep95",                "max_outage_horizontal_error"};
const char* const kMetricsShare[] = {"nees_position_share", "nees_velocity_share", "nees_attitude_share", "nees_share",
                                     "nis_share"};

}  // namespace

bool SweepTarget::met_by(double v) const {
  if (std::isnan(v)) return false;
  return sense == TargetSense::at_most ? v <= value : v >= value;
}

std::string SweepTarget::describe() const { return metric + (sense == TargetSense::at_most ? " <= " : " >= ") + text; }

std::size_t SweepDefinition::point_count() const {
  if (axes.empty()) return 0;
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.size();
  return n;
}

std::vector<std::string> SweepDefinition::varied_keys() const {
  std::vector<std::string> k;
  for (const auto& a : axes)
    for (const auto& key : a.keys) k.push_back(key.path);
  return k;
}

const SweepKey* SweepDefinition::key(std::string_view path) const {
  for (const auto& a : axes)
    for (const auto& k : a.keys)
      if (k.path == path) return &k;
  return nullptr;
}

std::vector<std::size_t> SweepDefinition::indices(std::size_t p) const {
  std::vector<std::size_t> idx(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    idx[a] = p % axes[a].size();
    p /= axes[a].size();
  }
  return idx;
}

std::vector<SweepAssignment> SweepDefinition::assignment(std::size_t p) const {
  const auto idx = indices(p);
  std::vector<SweepAssignment> out;
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (const auto& k : axes[a].keys) out.push_back({k.path, k.values[idx[a]], k.labels[idx[a]], k.origins[idx[a]]});
  return out;
}

std::string SweepDefinition::canonical() const {
  auto map = std::make_shared<Tree>();
  map->kind = Tree::Kind::map;
  auto scalar = [](const std::string& s) {
    auto t = std::make_shared<Tree>();
    t->kind = Tree::Kind::scalar;
    t->scalar = s;
    return t;
  };
  auto axes_t = std::make_shared<Tree>();
  axes_t->kind = Tree::Kind::sequence;
  for (const auto& a : axes) {
    auto axis = std::make_shared<Tree>();
    axis->kind = Tree::Kind::map;
    for (const auto& k : a.keys) {
      auto values = std::make_shared<Tree>();
      values->kind = Tree::Kind::sequence;
      for (const auto& v : k.values) values->items.push_back(scalar(v));
      axis->entries.emplace_back(k.path, values);
    }
    axes_t->items.push_back(axis);
  }
  map->entries.emplace_back("points", scalar(std::to_string(point_count())));
  map->entries.emplace_back("axes", axes_t);
  // (only when not the default, so that the monte_carlo sweeps written before keep their text)
  if (method == SweepMethod::covariance) map->entries.emplace_back("method", scalar("covariance"));
  return to_yaml(*map);
}

std::optional<Dim> target_metric_dim(std::string_view metric) {
  for (const char* m : kMetricsLength)
    if (metric == m) return dims::length;
  for (const char* m : kMetricsShare)
    if (metric == m) return dims::none;
  static const std::regex outage(R"(outage_[0-9]+_horizontal_error)");
  if (std::regex_match(std::string(metric), outage)) return dims::length;
  return std::nullopt;
}

std::vector<std::string> target_metric_names() {
  std::vector<std::string> n;
  for (const char* m : kMetricsLength) n.emplace_back(m);
  n.emplace_back("outage_0_horizontal_error");
  for (const char* m : kMetricsShare) n.emplace_back(m);
  return n;
}

std::optional<std::pair<double, std::string>> split_number_unit(std::string_view text_in) {
  const std::string text(trim(text_in));
  if (text.empty()) return std::nullopt;
  const char c0 = text.front();
  if (!(std::isdigit(static_cast<unsigned char>(c0)) || c0 == '-' || c0 == '+' || c0 == '.')) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v)) return std::nullopt;
  return std::make_pair(v, std::string(trim(std::string_view(text).substr(static_cast<std::size_t>(end - text.c_str())))));
}

std::optional<SweepKey> parse_range(const std::string& text, const std::string& where) {
  if (text.find("..") == std::string::npos) return std::nullopt;
  static const std::regex re(R"(^\s*(.+?)\s*\.\.\s*(.+?)\s*,\s*([0-9]+)\s*(log|linear)?\s*points?\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    throw ConfigError(where + ": malformed range '" + text +
                      "' (expected 'lo .. hi, N log points' or 'lo .. hi, N linear points')");
  const std::string lo_text = m[1].str(), hi_text = m[2].str();
  const bool log = m[4].matched && m[4].str() == "log";
  const long n = std::strtol(m[3].str().c_str(), nullptr, 10);
  if (n < 2 || n > 10000) throw ConfigError(where + ": a range needs between 2 and 10000 points");
  Quantity lo, hi;
  try {
    lo = parse_quantity(lo_text);
    hi = parse_quantity(hi_text);
  } catch (const UnitError& e) {
    throw ConfigError(where + ": range '" + text + "': " + e.what());
  }
  if (lo.had_unit && hi.had_unit && !(lo.dim == hi.dim))
    throw ConfigError(where + ": range '" + text + "': the ends have different units (" + si_unit(lo.dim) + ", " +
                      si_unit(hi.dim) + ")");
  if (lo.had_unit != hi.had_unit)
    throw ConfigError(where + ": range '" + text + "': give a unit on both ends or on neither");
  const auto lo_split = split_number_unit(lo_text);
  if (!lo_split) throw ConfigError(where + ": range '" + text + "': '" + lo_text + "' is not a number");
  const std::string unit = lo_split ? lo_split->second : "";
  double scale = 1.0;  // SI per unit of `lo`
  if (!unit.empty()) scale = parse_quantity("1 " + unit).value;
  const double a = lo_split->first, b = hi.value / scale;
  if (log && !(a > 0.0 && b > 0.0)) throw ConfigError(where + ": range '" + text + "': log points need positive ends");
  if (!(a != b)) throw ConfigError(where + ": range '" + text + "': the ends are equal");
  SweepKey k;
  k.spacing = log ? SweepSpacing::log : SweepSpacing::linear;
  for (long i = 0; i < n; ++i) {
    std::string v;
    if (i == 0) {
      v = trim(lo_text);
    } else if (i == n - 1 && unit == (split_number_unit(hi_text) ? split_number_unit(hi_text)->second : "")) {
      v = trim(hi_text);
    } else {
      const double f = static_cast<double>(i) / static_cast<double>(n - 1);
      const double x = log ? a * std::pow(b / a, f) : a + (b - a) * f;
      v = fmt("%.6g", x) + (unit.empty() ? "" : " " + unit);
    }
    k.values.push_back(v);
    k.labels.push_back(v);
    k.origins.push_back({where, 0});
  }
  return k;
}

std::vector<std::string> split_top_level(std::string_view text) {
  std::vector<std::string> out;
  int depth = 0;
  char quote = 0;
  std::string cur;
  for (char ch : text) {
    if (quote) {
      if (ch == quote) quote = 0;
    } else if (ch == '\'' || ch == '"') {
      quote = ch;
    } else if (ch == '[' || ch == '{') {
      ++depth;
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    } else if (ch == ',' && depth == 0) {
      out.emplace_back(trim(cur));
      cur.clear();
      continue;
    }
    cur += ch;
  }
  out.emplace_back(trim(cur));
  return out;
}

SweepKey parse_key_option(const std::string& option, const std::string& flag) {
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError(flag + " " + option + ": expected key.path=v1,v2,...");
  const std::string path(trim(option.substr(0, eq)));
  const std::string rhs = option.substr(eq + 1);
  const std::string where = flag + " " + path;
  check_path(path, where);
  if (auto r = parse_range(rhs, where)) {
    r->path = path;
    return *r;
  }
  SweepKey k;
  k.path = path;
  for (const std::string& v : split_top_level(rhs)) {
    if (v.empty()) throw ConfigError(where + ": empty value in '" + rhs + "'");
    k.values.push_back(v);
    k.labels.push_back(v);
    k.origins.push_back({where, 0});
  }
  return k;
}

SweepTarget parse_target_option(const std::string& option) {
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--target " + option + ": expected metric=value");
  SweepTarget t;
  t.metric = trim(option.substr(0, eq));
  t.text = trim(option.substr(eq + 1));
  const auto dim = target_metric_dim(t.metric);
  if (!dim) {
    const std::string near = closest_match(t.metric, target_metric_names());
    std::string all;
    for (const auto& n : target_metric_names()) all += (all.empty() ? "" : ", ") + n;
    throw ConfigError("--target " + option + ": '" + t.metric + "' is not a target metric" +
                      (near.empty() ? "" : " (did you mean '" + near + "'?)") + "; metrics: " + all);
  }
  try {
    t.value = parse_quantity_as(t.text, *dim);
  } catch (const UnitError& e) {
    throw ConfigError("--target " + option + ": " + e.what());
  }
  t.sense = *dim == dims::none ? TargetSense::at_least : TargetSense::at_most;
  return t;
}

SweepDefinition parse_sweep_block(const Node& sweep) {
  SweepDefinition d;
  sweep.expect_map();
  sweep.check_keys({"vary", "zip", "target", "method"});
  if (auto m = sweep.get("method")) {
    const auto w = sweep_method_from(m->string());
    if (!w) m->fail("sweep.method must be monte_carlo or covariance (got '" + m->string() + "')");
    d.method = *w;
  }
  if (auto v = sweep.get("vary"))
    for (SweepKey& k : keys_from_map(*v)) d.axes.push_back(SweepAxis{{std::move(k)}});
  if (auto z = sweep.get("zip")) {
    auto one = [&](const Node& m) {
      SweepAxis a;
      a.keys = keys_from_map(m);
      if (a.keys.empty()) m.fail("a zip group needs at least one key");
      for (const auto& k : a.keys)
        if (k.values.size() != a.keys.front().values.size())
          m.fail("zipped keys need the same number of values ('" + a.keys.front().path + "' has " +
                 std::to_string(a.keys.front().values.size()) + ", '" + k.path + "' has " +
                 std::to_string(k.values.size()) + ")");
      d.axes.push_back(std::move(a));
    };
    if (z->is_sequence()) {
      for (std::size_t i = 0; i < z->size(); ++i) one(z->at(i));
    } else {
      one(*z);
    }
  }
  if (auto t = sweep.get("target")) {
    t->expect_map();
    for (const std::string& metric : t->keys()) {
      const Node v = (*t)[metric];
      const auto dim = target_metric_dim(metric);
      if (!dim) {
        const std::string near = closest_match(metric, target_metric_names());
        v.fail("'" + metric + "' is not a target metric" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
      SweepTarget tg;
      tg.metric = metric;
      tg.text = v.string();
      tg.value = v.quantity(*dim);
      tg.sense = *dim == dims::none ? TargetSense::at_least : TargetSense::at_most;
      d.targets.push_back(tg);
    }
  }
  return d;
}

std::optional<SweepMethod> sweep_method_from(std::string_view word) {
  if (word == "monte_carlo") return SweepMethod::monte_carlo;
  if (word == "covariance") return SweepMethod::covariance;
  return std::nullopt;
}

SweepDefinition combine_sweep(const std::optional<SweepDefinition>& block, const std::vector<std::string>& vary,
                              const std::vector<std::string>& zip, const std::vector<std::string>& target,
                              const std::string& method) {
  SweepDefinition d;
  if (block) d.method = block->method;
  if (!method.empty()) {
    const auto w = sweep_method_from(method);
    if (!w) throw ConfigError("--method must be monte_carlo or covariance (got '" + method + "')");
    d.method = *w;
  }
  if (!vary.empty() || !zip.empty()) {
    for (const auto& v : vary) d.axes.push_back(SweepAxis{{parse_key_option(v, "--vary")}});
    if (!zip.empty()) {
      SweepAxis a;
      for (const auto& z : zip) a.keys.push_back(parse_key_option(z, "--zip"));
      for (const auto& k : a.keys)
        if (k.values.size() != a.keys.front().values.size())
          throw ConfigError("--zip: zipped keys need the same number of values ('" + a.keys.front().path + "' has " +
                            std::to_string(a.keys.front().values.size()) + ", '" + k.path + "' has " +
                            std::to_string(k.values.size()) + ")");
      d.axes.push_back(std::move(a));
    }
  } else if (block) {
    d.axes = block->axes;
  }
  if (!target.empty()) {
    for (const auto& t : target) d.targets.push_back(parse_target_option(t));
  } else if (block) {
    d.targets = block->targets;
  }
  if (d.axes.empty())
    throw ConfigError("nothing to vary: give --vary key.path=v1,v2,... or a `sweep:` block in the scenario");
  std::set<std::string> seen;
  for (const auto& k : d.varied_keys()) {
    if (!seen.insert(k).second) throw ConfigError("sweep: the key '" + k + "' is varied twice");
    for (const auto& other : seen)
      if (other != k && (k.rfind(other + ".", 0) == 0 || other.rfind(k + ".", 0) == 0))
        throw ConfigError("sweep: the keys '" + other + "' and '" + k + "' overlap (one contains the other)");
  }
  for (const auto& a : d.axes)
    for (const auto& k : a.keys)
      if (k.values.empty()) throw ConfigError("sweep: the key '" + k.path + "' has no values");
  constexpr std::size_t kMaxPoints = 100000;
  double n = 1;
  for (const auto& a : d.axes) n *= static_cast<double>(a.size());
  if (n > static_cast<double>(kMaxPoints))
    throw ConfigError("sweep: " + fmt("%.6g", n) + " points; at most " + std::to_string(kMaxPoints));
  return d;
}

}  // namespace navmc::app
