// The scenario configuration tree: YAML parsed once into nodes that remember
// their source file and line, merged from presets, includes and --set
// overrides, and read strictly through Node: unknown keys, wrong types and
// bad units throw ConfigError "file:line: key.path: message".
// This is the only place (with config/*.cpp) where yaml-cpp is used.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "config/units.hpp"

namespace navmc::app {

/// One-line configuration error. what() = "file:line: key.path: message".
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Where a node came from.
struct Origin {
  std::string file;  // path as given, or "--set" for command-line overrides
  int line = 0;      // 1-based; 0 when unknown
};

/// A parsed configuration value: scalar, sequence or map (ordered keys).
struct Tree {
  enum class Kind { null, scalar, sequence, map };
  Kind kind = Kind::null;
  std::string scalar;                                    // text of a scalar
  std::vector<std::shared_ptr<Tree>> items;              // sequence
  std::vector<std::pair<std::string, std::shared_ptr<Tree>>> entries;  // map, in file order
  Origin origin;
  std::shared_ptr<Tree> clone() const;  // deep copy
};
using TreePtr = std::shared_ptr<Tree>;

/// Parse YAML text / a YAML file into a Tree (syntax errors -> ConfigError with file:line).
TreePtr parse_yaml_text(const std::string& text, const std::string& file_label);
TreePtr parse_yaml_file(const std::string& path);
/// Overlay: maps merge key by key (recursively), anything else in `over` replaces `base`.
void merge_into(Tree& base, const Tree& over);
/// Emit a Tree back as YAML text (block style).
std::string to_yaml(const Tree& t);
/// Set `value` (parsed as YAML flow text, e.g. "[100 ug, 0, 0]") at a dotted path,
/// creating maps as needed; Origin "--set".
void set_path(Tree& root, std::string_view dotted_path, std::string_view value_text);

/// Read-only strict view of a Tree node with its key path.
class Node {
 public:
  Node(TreePtr t, std::string path) : t_(std::move(t)), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const Origin& origin() const { return t_->origin; }
  bool is_map() const { return t_->kind == Tree::Kind::map; }
  bool is_sequence() const { return t_->kind == Tree::Kind::sequence; }
  bool is_scalar() const { return t_->kind == Tree::Kind::scalar; }
  bool is_null() const { return t_->kind == Tree::Kind::null; }
  const TreePtr& tree() const { return t_; }

  /// Throws ConfigError "file:line: path: message".
  [[noreturn]] void fail(const std::string& message) const;

  // --- maps ---
  bool has(std::string_view key) const;
  /// Required child; error "missing required key" naming the path.
  Node operator[](std::string_view key) const;
  std::optional<Node> get(std::string_view key) const;
  /// Keys in file order.
  std::vector<std::string> keys() const;
  /// Every key must be one of `allowed`; otherwise "unknown key 'x' (did you mean 'y'?)".
  void check_keys(std::initializer_list<std::string_view> allowed) const;
  void check_keys(const std::vector<std::string>& allowed) const;
  /// Requires this node to be a map (error otherwise).
  void expect_map() const;

  // --- sequences ---
  std::size_t size() const;
  Node at(std::size_t i) const;  // path "a.b[i]"

  // --- scalars ---
  std::string string() const;
  bool boolean() const;
  std::int64_t integer() const;  // rejects non-integers
  /// A physical quantity of dimension d ("2 m", plain number = SI); must be finite.
  double quantity(const Dim& d) const;
  /// quantity() with a range check: lo <= v (or lo < v when strict_lo), v <= hi.
  double quantity_in(const Dim& d, double lo, double hi, bool strict_lo = false) const;
  /// A 3-vector of quantities; a scalar is broadcast to all axes when allow_scalar.
  Eigen::Vector3d vector3(const Dim& d, bool allow_scalar = true) const;
  /// A 3x3 matrix: sequence of 3 rows of 3 quantities (or 9 numbers flat).
  Eigen::Matrix3d matrix3(const Dim& d) const;
  /// One of the given words; error lists the choices.
  std::string choice(std::initializer_list<std::string_view> choices) const;
  std::string choice(const std::vector<std::string_view>& choices) const;

 private:
  TreePtr t_;
  std::string path_;
};

/// Closest candidate by edit distance (for "did you mean"), or "" if none is close.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace navmc::app
