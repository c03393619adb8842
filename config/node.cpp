#include "config/node.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace navmc::app {
namespace {

std::string where(const Origin& o) {
  if (o.file.empty()) return "<input>";
  if (o.line <= 0) return o.file;
  return o.file + ":" + std::to_string(o.line);
}

TreePtr convert(const YAML::Node& y, const std::string& file) {
  auto t = std::make_shared<Tree>();
  t->origin.file = file;
  const YAML::Mark m = y.Mark();
  t->origin.line = m.line >= 0 ? m.line + 1 : 0;
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      t->kind = Tree::Kind::null;
      break;
    case YAML::NodeType::Scalar:
      t->kind = Tree::Kind::scalar;
      t->scalar = y.Scalar();
      break;
    case YAML::NodeType::Sequence:
      t->kind = Tree::Kind::sequence;
      for (const auto& item : y) t->items.push_back(convert(item, file));
      break;
    case YAML::NodeType::Map:
      t->kind = Tree::Kind::map;
      for (const auto& kv : y) {
        if (!kv.first.IsScalar()) {
          throw ConfigError(where({file, kv.first.Mark().line + 1}) + ": map keys must be plain words");
        }
        const std::string key = kv.first.Scalar();
        for (const auto& e : t->entries) {
          if (e.first == key) {
            throw ConfigError(where({file, kv.first.Mark().line + 1}) + ": duplicate key '" + key + "'");
          }
        }
        t->entries.emplace_back(key, convert(kv.second, file));
      }
      break;
  }
  return t;
}

void emit(YAML::Emitter& out, const Tree& t) {
  switch (t.kind) {
    case Tree::Kind::null:
      out << YAML::Null;
      break;
    case Tree::Kind::scalar:
      out << t.scalar;
      break;
    case Tree::Kind::sequence: {
      const bool flat = std::all_of(t.items.begin(), t.items.end(),
                                    [](const TreePtr& i) { return i->kind == Tree::Kind::scalar; });
      if (flat) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& i : t.items) emit(out, *i);
      out << YAML::EndSeq;
      break;
    }
    case Tree::Kind::map:
      out << YAML::BeginMap;
      for (const auto& [k, v] : t.entries) {
        out << YAML::Key << k << YAML::Value;
        emit(out, *v);
      }
      out << YAML::EndMap;
      break;
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

TreePtr find_entry(const Tree& t, std::string_view key) {
  if (t.kind != Tree::Kind::map) return nullptr;
  for (const auto& [k, v] : t.entries)
    if (k == key) return v;
  return nullptr;
}

}  // namespace

TreePtr Tree::clone() const {
  auto t = std::make_shared<Tree>(*this);
  for (auto& i : t->items) i = i->clone();
  for (auto& e : t->entries) e.second = e.second->clone();
  return t;
}

TreePtr parse_yaml_text(const std::string& text, const std::string& file_label) {
  try {
    const YAML::Node y = YAML::Load(text);
    return convert(y, file_label);
  } catch (const YAML::Exception& e) {
    throw ConfigError(where({file_label, e.mark.line >= 0 ? e.mark.line + 1 : 0}) + ": YAML syntax error: " + e.msg);
  }
}

TreePtr parse_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_yaml_text(ss.str(), path);
}

void merge_into(Tree& base, const Tree& over) {
  if (base.kind == Tree::Kind::map && over.kind == Tree::Kind::map) {
    for (const auto& [k, v] : over.entries) {
      TreePtr existing = find_entry(base, k);
      if (existing) {
        merge_into(*existing, *v);
      } else {
        base.entries.emplace_back(k, v->clone());
      }
    }
    return;
  }
  const TreePtr c = over.clone();
  base = *c;
}

std::string to_yaml(const Tree& t) {
  YAML::Emitter out;
  emit(out, t);
  return std::string(out.c_str()) + "\n";
}

void set_path(Tree& root, std::string_view dotted, std::string_view value_text) {
  if (dotted.empty()) throw ConfigError("--set: empty key path");
  TreePtr value = parse_yaml_text(std::string(value_text), "--set " + std::string(dotted));
  std::function<void(Tree&)> stamp = [&](Tree& t) {
    t.origin = {"--set " + std::string(dotted), 0};
    for (auto& i : t.items) stamp(*i);
    for (auto& e : t.entries) stamp(*e.second);
  };
  stamp(*value);
  Tree* cur = &root;
  std::size_t pos = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', pos);
    std::string part(dotted.substr(pos, dot == std::string_view::npos ? std::string_view::npos : dot - pos));
    // optional index: name[3]
    long index = -1;
    if (const auto lb = part.find('['); lb != std::string::npos) {
      const auto rb = part.find(']', lb);
      if (rb == std::string::npos || rb != part.size() - 1)
        throw ConfigError("--set " + std::string(dotted) + ": malformed index in '" + part + "'");
      try {
        index = std::stol(part.substr(lb + 1, rb - lb - 1));
      } catch (...) {
        throw ConfigError("--set " + std::string(dotted) + ": malformed index in '" + part + "'");
      }
      part = part.substr(0, lb);
    }
    if (part.empty()) throw ConfigError("--set " + std::string(dotted) + ": empty key in path");
    if (cur->kind == Tree::Kind::null) cur->kind = Tree::Kind::map;
    if (cur->kind != Tree::Kind::map)
      throw ConfigError("--set " + std::string(dotted) + ": '" + part + "' is inside a value that is not a map");
    TreePtr child = find_entry(*cur, part);
    const bool last = dot == std::string_view::npos;
    if (!child) {
      child = std::make_shared<Tree>();
      child->origin = {"--set " + std::string(dotted), 0};
      cur->entries.emplace_back(part, child);
    }
    if (index >= 0) {
      if (child->kind != Tree::Kind::sequence || index >= static_cast<long>(child->items.size()))
        throw ConfigError("--set " + std::string(dotted) + ": no element [" + std::to_string(index) + "] in '" +
                          part + "'");
      child = child->items[static_cast<std::size_t>(index)];
    }
    if (last) {
      *child = *value;
      return;
    }
    cur = child.get();
    pos = dot + 1;
  }
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

// ---------------------------------------------------------------- Node

void Node::fail(const std::string& message) const { throw ConfigError(where(t_->origin) + ": " + path_ + ": " + message); }

void Node::expect_map() const {
  if (t_->kind != Tree::Kind::map) fail("expected a map of keys");
}

bool Node::has(std::string_view key) const { return find_entry(*t_, key) != nullptr; }

std::optional<Node> Node::get(std::string_view key) const {
  if (t_->kind == Tree::Kind::null) return std::nullopt;
  expect_map();
  TreePtr c = find_entry(*t_, key);
  if (!c) return std::nullopt;
  return Node(c, path_.empty() ? std::string(key) : path_ + "." + std::string(key));
}

Node Node::operator[](std::string_view key) const {
  if (t_->kind != Tree::Kind::map) fail("expected a map with the key '" + std::string(key) + "'");
  auto n = get(key);
  if (!n) fail("missing required key '" + std::string(key) + "'");
  return *n;
}

std::vector<std::string> Node::keys() const {
  std::vector<std::string> k;
  for (const auto& e : t_->entries) k.push_back(e.first);
  return k;
}

void Node::check_keys(const std::vector<std::string>& allowed) const {
  if (t_->kind == Tree::Kind::null) return;
  expect_map();
  for (const auto& [k, v] : t_->entries) {
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    const std::string near = closest_match(k, allowed);
    std::string msg = "unknown key '" + k + "'";
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    Node(v, path_.empty() ? k : path_ + "." + k).fail(msg);
  }
}

void Node::check_keys(std::initializer_list<std::string_view> allowed) const {
  std::vector<std::string> a;
  for (auto s : allowed) a.emplace_back(s);
  check_keys(a);
}

std::size_t Node::size() const {
  if (t_->kind != Tree::Kind::sequence) fail("expected a list");
  return t_->items.size();
}

Node Node::at(std::size_t i) const {
  if (t_->kind != Tree::Kind::sequence) fail("expected a list");
  if (i >= t_->items.size()) fail("index " + std::to_string(i) + " out of range");
  return Node(t_->items[i], path_ + "[" + std::to_string(i) + "]");
}

std::string Node::string() const {
  if (t_->kind != Tree::Kind::scalar) fail("expected a single value");
  return t_->scalar;
}

bool Node::boolean() const {
  const std::string s = string();
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail("expected true or false, got '" + s + "'");
}

std::int64_t Node::integer() const {
  const std::string s = string();
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used);
  } catch (...) {
    fail("expected an integer, got '" + s + "'");
  }
  if (used != s.size()) fail("expected an integer, got '" + s + "'");
  return v;
}

double Node::quantity(const Dim& d) const {
  if (t_->kind != Tree::Kind::scalar) fail("expected a value in " + si_unit(d) + " (or with a unit)");
  try {
    return parse_quantity_as(t_->scalar, d);
  } catch (const UnitError& e) {
    fail(e.what());
  }
}

double Node::quantity_in(const Dim& d, double lo, double hi, bool strict_lo) const {
  const double v = quantity(d);
  const bool low_bad = strict_lo ? !(v > lo) : !(v >= lo);
  if (low_bad || !(v <= hi)) {
    fail("value " + format_si(v, d) + " out of range " + (strict_lo ? "(" : "[") + format_si(lo, d) + ", " +
         format_si(hi, d) + "]");
  }
  return v;
}

Eigen::Vector3d Node::vector3(const Dim& d, bool allow_scalar) const {
  if (t_->kind == Tree::Kind::scalar) {
    if (!allow_scalar) fail("expected a list of 3 values");
    const double v = quantity(d);
    return Eigen::Vector3d::Constant(v);
  }
  if (t_->kind != Tree::Kind::sequence || t_->items.size() != 3)
    fail(allow_scalar ? "expected a value or a list of 3 values" : "expected a list of 3 values");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out(i) = at(static_cast<std::size_t>(i)).quantity(d);
  return out;
}

Eigen::Matrix3d Node::matrix3(const Dim& d) const {
  if (t_->kind != Tree::Kind::sequence) fail("expected a 3x3 matrix (3 rows of 3 values)");
  Eigen::Matrix3d M;
  if (t_->items.size() == 9) {
    for (int i = 0; i < 9; ++i) M(i / 3, i % 3) = at(static_cast<std::size_t>(i)).quantity(d);
    return M;
  }
  if (t_->items.size() != 3) fail("expected a 3x3 matrix (3 rows of 3 values)");
  for (int r = 0; r < 3; ++r) {
    const Node row = at(static_cast<std::size_t>(r));
    if (!row.is_sequence() || row.size() != 3) row.fail("expected a row of 3 values");
    for (int c = 0; c < 3; ++c) M(r, c) = row.at(static_cast<std::size_t>(c)).quantity(d);
  }
  return M;
}

std::string Node::choice(std::initializer_list<std::string_view> choices) const {
  return choice(std::vector<std::string_view>(choices));
}

std::string Node::choice(const std::vector<std::string_view>& choices) const {
  const std::string s = string();
  std::vector<std::string> all;
  for (auto c : choices) {
    if (s == c) return s;
    all.emplace_back(c);
  }
  std::string list;
  for (const auto& c : all) list += (list.empty() ? "" : ", ") + c;
  const std::string near = closest_match(s, all);
  fail("'" + s + "' is not one of: " + list + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

}  // namespace navmc::app
