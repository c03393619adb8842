// What a sweep varies: axes of a Cartesian product, each axis one key (`vary`)
// or several keys that change together (`zip`), with values given as lists,
// as ranges ("0.01 deg/h .. 10 deg/h, 7 log points") or as preset names; and
// the optional targets. Parsed from the scenario's `sweep:` block and from the
// command line (--vary / --zip / --target). Pure: no files, no runs.
//
// Point order: the last axis changes fastest (nested loops in the order the
// axes are written: `vary` keys in file order, then the `zip` groups).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/node.hpp"

namespace navmc::app {

/// How the values of a key were given (for interpolating a target crossing).
enum class SweepSpacing { list, linear, log };

/// One varied key and its values.
struct SweepKey {
  std::string path;                  ///< dotted key path, e.g. imu.gyro.bias_instability.sigma
  std::vector<std::string> values;   ///< YAML text set at the key (set_path), one per step
  std::vector<std::string> labels;   ///< one-line display text, one per step
  std::vector<Origin> origins;       ///< where each value was written (file:line or "--vary key")
  SweepSpacing spacing = SweepSpacing::list;
};

/// One axis of the Cartesian product: one key, or several zipped keys of equal length.
struct SweepAxis {
  std::vector<SweepKey> keys;
  [[nodiscard]] std::size_t size() const { return keys.empty() ? 0 : keys.front().values.size(); }
};

/// Which way a metric is better.
enum class TargetSense { at_most, at_least };

/// `metric=value`: a point meets it when metric <= value (errors) or >= value (shares).
struct SweepTarget {
  std::string metric;  ///< a column of the sweep table, e.g. max_outage_horizontal_error
  std::string text;    ///< the value as written, e.g. "10 m"
  double value = 0.0;  ///< SI
  TargetSense sense = TargetSense::at_most;
  [[nodiscard]] bool met_by(double metric_value) const;  ///< NaN never meets
  [[nodiscard]] std::string describe() const;            ///< "metric <= 10 m"
};

/// One point's assignment: (key path, YAML value text, label, origin) for every varied key.
struct SweepAssignment {
  std::string path, value, label;
  Origin origin;
};

/// How each point is evaluated (`sweep.method`, --method).
enum class SweepMethod {
  monte_carlo,  ///< the scenario's trials (navmc run), the default
  covariance,   ///< one covariance analysis (navmc budget): no trials, the dominant source per point
};

struct SweepDefinition {
  std::vector<SweepAxis> axes;
  std::vector<SweepTarget> targets;
  SweepMethod method = SweepMethod::monte_carlo;

  [[nodiscard]] std::size_t point_count() const;
  /// All varied key paths, axis by axis.
  [[nodiscard]] std::vector<std::string> varied_keys() const;
  /// The key of that path, or nullptr.
  [[nodiscard]] const SweepKey* key(std::string_view path) const;
  /// The step index on each axis of point p (last axis fastest).
  [[nodiscard]] std::vector<std::size_t> indices(std::size_t p) const;
  /// The values of point p, in varied_keys() order.
  [[nodiscard]] std::vector<SweepAssignment> assignment(std::size_t p) const;
  /// Canonical text of the axes (keys, spacing and value texts; not the targets):
  /// a resumed sweep must have the same.
  [[nodiscard]] std::string canonical() const;
};

/// Sweep metric names that can be targets and their SI dimension; outage_<i>_horizontal_error
/// is accepted for any i. Returns nullopt for an unknown or non-target metric.
std::optional<Dim> target_metric_dim(std::string_view metric);
/// The names (for "did you mean").
std::vector<std::string> target_metric_names();

/// "lo .. hi, N log points" / "N linear points" / "N points" (linear). Returns nullopt
/// when the text is not a range (no ".."); throws ConfigError (prefixed with `where`)
/// when it is a malformed one. Values are written in the unit of `lo`.
std::optional<SweepKey> parse_range(const std::string& text, const std::string& where);

/// --vary / --zip option text: "key.path=v1,v2,..." (commas inside [], {} or quotes do not
/// split) or "key.path=lo .. hi, N log points". `flag` names the option in errors.
SweepKey parse_key_option(const std::string& option, const std::string& flag);

/// --target text "metric=value" (value with its unit).
SweepTarget parse_target_option(const std::string& option);

/// The scenario's `sweep:` block:
///   sweep:
///     vary:   {key.path: [v1, v2, ...] | "lo .. hi, N log points", ...}   # Cartesian product
///     zip:    {key.path: [...], key.path: [...]}  # or a list of such maps: keys varied together
///     target: {metric: value, ...}
///     method: monte_carlo | covariance
SweepDefinition parse_sweep_block(const Node& sweep);

/// "monte_carlo" / "covariance" (nullopt for anything else).
std::optional<SweepMethod> sweep_method_from(std::string_view word);

/// The sweep to run: the block's axes unless the command line gives --vary/--zip (then those
/// alone: all --zip keys form one axis, after the --vary axes); the block's targets unless
/// --target is given. Checks: at least one axis, no key twice, no key inside `sweep`,
/// zipped keys of equal length, at least one value per key.
/// `method` (--method, "" : the block's or monte_carlo) overrides the block's.
SweepDefinition combine_sweep(const std::optional<SweepDefinition>& block, const std::vector<std::string>& vary,
                              const std::vector<std::string>& zip, const std::vector<std::string>& target,
                              const std::string& method = "");

/// Splits "a, [b, c], {d: e}" at top-level commas (trimmed). Exposed for tests.
std::vector<std::string> split_top_level(std::string_view text);

/// "0.01 deg/h" -> {0.01, "deg/h"}; nullopt if the text does not start with a number.
std::optional<std::pair<double, std::string>> split_number_unit(std::string_view text);

}  // namespace navmc::app
