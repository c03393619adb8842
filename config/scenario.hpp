// Loading a scenario: YAML, presets, includes and --set overrides into the
// engine's plain structs (engine/scenario.hpp), in one place, strictly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config/node.hpp"
#include "engine/scenario.hpp"

namespace navmc::app {

// The scenario's types are the engine's input (engine/scenario.hpp); this
// header loads them.
using engine::FilterSpec;
using engine::InitialErrorSpec;
using engine::OutputSpec;
using engine::Scenario;
using engine::truth_key;

/// Where presets live: <scenario dir>/presets, <scenario dir>/../presets,
/// then the installed scenarios/presets.
std::vector<std::string> preset_search_path(const std::string& scenario_file);

/// Reads, merges and validates a scenario. Throws ConfigError (one line,
/// "file:line: key.path: message") on any problem, before any work starts.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& set_overrides = {});
/// Same, from an already merged tree (used by sweeps, which vary keys).
Scenario scenario_from_tree(const TreePtr& merged, const std::string& source_file);
/// The merged tree of a file (includes + --set), before presets are expanded.
TreePtr load_scenario_tree(const std::string& path, const std::vector<std::string>& set_overrides = {});

/// Human-readable resolved scenario for `navmc check` (units shown): the
/// resolved YAML as written, then describe_effective().
std::string describe(const Scenario& s);
/// Every key with the value navmc uses (absent keys: their defaults; presets
/// expanded), as scenario YAML in engineering units (effective.cpp).
std::string describe_effective(const Scenario& s);

}  // namespace navmc::app
