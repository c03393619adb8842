// The `checks:` block; see checks_config.hpp.
#include "config/checks_config.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

#include "config/filter_words.hpp"
#include "config/units.hpp"
#include "engine/error_groups.hpp"

namespace navmc::app {
namespace {

using analysis::CheckSpec;
using engine::ErrorGroupInfo;

// ------------------------------------------------------------ what may be checked

// The unit of a group's `below:` limit.
Dim dim_of(engine::GroupQuantity q) {
  switch (q) {
    case engine::GroupQuantity::length:
      return dims::length;
    case engine::GroupQuantity::velocity:
      return dims::velocity;
    case engine::GroupQuantity::angle:
      return dims::angle;
    case engine::GroupQuantity::acceleration:
      return dims::acceleration;
    case engine::GroupQuantity::angular_rate:
      return dims::angular_rate;
    case engine::GroupQuantity::g_sensitivity:
      return dims::g_sensitivity;
    case engine::GroupQuantity::dimensionless:
      break;
  }
  return dims::none;
}

bool is_ned(const ErrorGroupInfo& g) { return g.axes == engine::GroupAxes::ned; }

std::vector<std::string> component_labels(const ErrorGroupInfo& g) {
  const auto labels = engine::axis_labels(g.axes);
  return {labels.begin(), labels.begin() + g.dim};
}

// Why a run may lack the group: "estimated only with filter.states: <the state
// sets that estimate it>, or considered with filter.consider: [<term>]", or ""
// when every filter estimates it.
std::string absent_hint(const ErrorGroupInfo& g) {
  std::string sets;
  bool every = true;
  for (const auto& [states, name] : words::kStates) {  // smallest first
    if (engine::recorded(g.group, states))
      sets += (sets.empty() ? "" : " or ") + std::string(name);
    else
      every = false;
  }
  if (every) return "";
  return "estimated only with filter.states: " + sets + ", or considered with filter.consider: [" +
         std::string(words::text_of(g.term, words::kConsiderTerms)) + "]";
}

std::string where_of(const Node& n) {
  const Origin& o = n.origin();
  std::string w = o.file.empty() ? std::string("<input>") : o.file;
  if (o.line > 0) {  // appended, not `":" + ...`: GCC 12's -Wrestrict false positive
    w += ':';
    w += std::to_string(o.line);
  }
  return w + ": " + n.path();
}

// ------------------------------------------------------------ parsing

void parse_window(const Node& item, CheckSpec& c) {
  const auto w = item.get("window");
  if (!w) return;
  w->expect_map();
  w->check_keys({"start", "end"});
  if (auto s = w->get("start")) c.window_start = s->quantity_in(dims::time, 0.0, 30 * 86400.0);
  if (auto e = w->get("end")) {
    c.window_end = e->quantity_in(dims::time, 0.0, 30 * 86400.0);
    if (!(c.window_end > c.window_start)) e->fail("window end must be after its start");
  }
}

void parse_confidence(const Node& item, CheckSpec& c, double fallback) {
  c.confidence = fallback;
  if (auto k = item.get("confidence")) {
    c.confidence = k->quantity_in(dims::none, 0.0, 1.0, true);
    if (!(c.confidence < 1.0)) k->fail("confidence must be below 1");
  }
}

void parse_axis(const Node& item, const ErrorGroupInfo& g, CheckSpec& c) {
  const auto a = item.get("axis");
  if (!a) return;  // each
  const std::string word = a->string();
  const std::vector<std::string> labels = component_labels(g);
  std::vector<std::string> choices = labels;
  if (is_ned(g)) {
    choices.emplace_back("horizontal");
    choices.emplace_back("vertical");
  }
  choices.emplace_back("norm");
  choices.emplace_back("each");
  c.axis_name = word;
  c.axis = -1;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (word == labels[i]) {
      c.axis_mode = CheckSpec::Axis::component;
      c.axis = static_cast<int>(i);
      return;
    }
  if (is_ned(g) && word == "horizontal") {
    c.axis_mode = CheckSpec::Axis::horizontal;
  } else if (is_ned(g) && word == "vertical") {
    c.axis_mode = CheckSpec::Axis::vertical;
  } else if (word == "norm") {
    c.axis_mode = CheckSpec::Axis::norm;
  } else if (word == "each") {
    c.axis_mode = CheckSpec::Axis::each;
  } else {
    std::string list;
    for (const auto& ch : choices) list += (list.empty() ? "" : ", ") + ch;
    const std::string near = closest_match(word, choices);
    a->fail("'" + word + "' is not an axis of " + std::string(g.name) + ": " + list +
            (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
}

const ErrorGroupInfo& parse_group(const Node& n) {
  const std::string name = n.string();
  if (const auto g = engine::find_error_group(name)) return engine::info(*g);
  std::vector<std::string> all;
  for (const ErrorGroupInfo& g : engine::kErrorGroups) all.emplace_back(g.name);
  std::string list;
  for (const auto& a : all) list += (list.empty() ? "" : ", ") + a;
  std::string near = closest_match(name, all);
  for (const auto& a : all)  // "position" for "position_ned"
    if (near.empty() && !name.empty() && a.rfind(name, 0) == 0) near = a;
  n.fail("unknown error group '" + name + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
         "; groups: " + list);
}

// The group of an rms / rms_over_sigma check: name, axis, and why a run may lack it.
const ErrorGroupInfo& parse_group_check(const Node& item, const char* key, CheckSpec& c) {
  const ErrorGroupInfo& g = parse_group(item[key]);
  c.quantity = g.name;
  c.absent_hint = absent_hint(g);
  parse_axis(item, g, c);
  return g;
}

double parse_share(const Node& item) {
  return item["inside_share"].quantity_in(dims::none, 0.0, 1.0);
}

CheckSpec parse_one(const Node& item) {
  if (!item.is_map()) item.fail("a check is a map, e.g. {nees: position, inside_share: 0.9}");
  static const std::vector<std::string> kinds{"nees", "nis", "mean_nis", "rms", "rms_over_sigma"};
  std::vector<std::string> present;
  for (const auto& k : item.keys())
    if (std::find(kinds.begin(), kinds.end(), k) != kinds.end()) present.push_back(k);
  if (present.size() != 1) {
    if (present.empty()) {
      // An unknown key is the likelier mistake ("nee: position"): name it.
      item.check_keys({"nees", "nis", "mean_nis", "rms", "rms_over_sigma", "inside_share", "confidence", "axis",
                       "below", "within", "window", "name"});
      item.fail("a check needs one of the keys nees, nis, mean_nis, rms, rms_over_sigma");
    }
    item.fail("a check has exactly one of the keys nees, nis, mean_nis, rms, rms_over_sigma; this one has " +
              present[0] + " and " + present[1]);
  }
  const std::string kind = present[0];
  CheckSpec c;
  c.where = where_of(item);
  if (kind == "nees") {
    item.check_keys({"nees", "inside_share", "confidence", "window", "name"});
    c.kind = CheckSpec::Kind::nees_share;
    c.quantity = item["nees"].choice({"position", "velocity", "attitude", "full"});
    c.min_share = parse_share(item);
    parse_confidence(item, c, analysis::kShareConfidence);
  } else if (kind == "nis") {
    item.check_keys({"nis", "inside_share", "confidence", "window", "name"});
    c.kind = CheckSpec::Kind::nis_share;
    if (!item["nis"].boolean()) item["nis"].fail("nis: false declares no check; remove the item");
    c.quantity = "nis";
    c.min_share = parse_share(item);
    parse_confidence(item, c, analysis::kShareConfidence);
  } else if (kind == "mean_nis") {
    item.check_keys({"mean_nis", "confidence", "window", "name"});
    c.kind = CheckSpec::Kind::mean_nis;
    (void)item["mean_nis"].choice({"inside"});
    c.quantity = "nis";
    parse_confidence(item, c, analysis::kMeanNisConfidence);
  } else if (kind == "rms") {
    item.check_keys({"rms", "axis", "below", "window", "name"});
    c.kind = CheckSpec::Kind::rms_below;
    const ErrorGroupInfo& g = parse_group_check(item, "rms", c);
    c.limit = item["below"].quantity_in(dim_of(g.quantity), 0.0, std::numeric_limits<double>::max(), true);
  } else {
    item.check_keys({"rms_over_sigma", "axis", "within", "window", "name"});
    c.kind = CheckSpec::Kind::rms_sigma_ratio;
    (void)parse_group_check(item, "rms_over_sigma", c);
    const Node w = item["within"];
    if (!w.is_sequence() || w.size() != 2) w.fail("within is a list of two ratios [low, high], e.g. [0.7, 1.3]");
    c.ratio_lo = w.at(0).quantity_in(dims::none, 0.0, 1e6);
    c.ratio_hi = w.at(1).quantity_in(dims::none, 0.0, 1e6, true);
    if (!(c.ratio_hi > c.ratio_lo)) w.fail("within: the high ratio must exceed the low one");
  }
  parse_window(item, c);
  if (auto n = item.get("name")) {
    c.label = n->string();
    if (c.label.empty()) n->fail("name must not be empty");
  } else {
    c.label = analysis::default_label(c);
  }
  return c;
}

}  // namespace

std::vector<CheckSpec> parse_checks(const Node& checks) {
  if (!checks.is_sequence())
    checks.fail("checks is a list, e.g. [{nees: position, inside_share: 0.9}, {mean_nis: inside}]");
  if (checks.size() == 0) checks.fail("checks is empty: declare at least one check or remove the key");
  std::vector<CheckSpec> out;
  out.reserve(checks.size());
  for (std::size_t i = 0; i < checks.size(); ++i) out.push_back(parse_one(checks.at(i)));
  return out;
}

void validate_checks(const std::vector<CheckSpec>& checks, const analysis::EnsembleLayout& layout) {
  for (const CheckSpec& c : checks) {
    const std::string why = analysis::unavailable_reason(c, layout);
    if (!why.empty()) throw ConfigError((c.where.empty() ? std::string("default checks") : c.where) + ": " + why);
  }
}

}  // namespace navmc::app
