// libFuzzer target for the scenario loader and the unit parser.
//
// The input bytes are used three ways:
//   1. the first line is a unit string for parse_quantity / parse_quantity_as
//      (against a dimension picked by the first byte);
//   2. the first line, split at '=', is a --set override applied to a small
//      valid scenario tree (set_path, then the scenario is built from it);
//   3. the whole input is YAML text: parse_yaml_text, scenario_from_tree (as if
//      the file lay in scenarios/, so presets resolve), describe, and the
//      trajectory checks navmc check makes (validate_trajectory, and
//      generate_truth when the run is short).
// What `navmc check` turns into "exit 2, one line" is expected here:
// ConfigError, UnitError (from the direct unit calls) and TrajectoryError.
// Any other exception would escape cmd_check and abort navmc, so it is a
// finding: the target reports it and aborts (set NAVMC_FUZZ_LENIENT=1 to
// accept every std::exception). Crashes, hangs, leaks and sanitizer reports
// are findings through libFuzzer itself.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "config/node.hpp"
#include "config/units.hpp"
#include "config/scenario.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace {

using namespace navmc;

// At most this many IMU samples of truth per input: keeps each run in
// milliseconds (the trajectory integrator is not what is fuzzed for speed).
constexpr std::int64_t kMaxTruthSamples = 4'000;

const std::string& scenario_path() {
  static const std::string p = std::string(NAVMC_SOURCE_DIR) + "/scenarios/fuzz.yaml";
  return p;
}

// The valid scenario the --set overrides are applied to (tests/fuzz/base.yaml).
const std::string& base_text() {
  static const std::string text = [] {
    const std::string path = std::string(NAVMC_SOURCE_DIR) + "/tests/fuzz/base.yaml";
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "fuzz_scenario: cannot read %s\n", path.c_str());
      std::abort();
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  return text;
}

bool lenient() {
  static const bool l = [] {
    const char* e = std::getenv("NAVMC_FUZZ_LENIENT");
    return e != nullptr && *e != '\0' && *e != '0';
  }();
  return l;
}

[[noreturn]] void finding(const char* where, const char* what) {
  std::fprintf(stderr, "fuzz_scenario: unexpected exception in %s: %s\n", where, what);
  std::abort();
}

// Runs f; the loader's documented errors are fine, anything else is a finding.
template <class F>
void guarded(const char* where, F&& f) {
  try {
    f();
  } catch (const app::ConfigError&) {
  } catch (const app::UnitError&) {
  } catch (const sim::TrajectoryError&) {
  } catch (const std::exception& e) {
    if (!lenient()) finding(where, e.what());
  } catch (...) {
    finding(where, "(not a std::exception)");
  }
}

// What navmc check does with a tree, short of printing.
void build_and_check(const app::TreePtr& tree) {
  const app::Scenario s = app::scenario_from_tree(tree, scenario_path());
  (void)app::describe(s);
  sim::validate_trajectory(s.trajectory, s.duration);
  if (s.imu_steps() <= kMaxTruthSamples) (void)sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
}

constexpr app::Dim kDims[] = {app::dims::none,          app::dims::length,         app::dims::time,
                              app::dims::frequency,     app::dims::angle,          app::dims::velocity,
                              app::dims::acceleration,  app::dims::angular_rate,   app::dims::angle_random_walk,
                              app::dims::velocity_random_walk, app::dims::rate_random_walk,
                              app::dims::accel_random_walk,    app::dims::g_sensitivity};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;  // scenario files are small; keep executions fast
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string_view first_line = std::string_view(text).substr(0, std::min(text.find('\n'), text.size()));

  // 1. The unit parser.
  if (first_line.size() <= 256) {
    const app::Dim& d = kDims[size > 0 ? data[0] % (sizeof kDims / sizeof kDims[0]) : 0];
    guarded("parse_quantity", [&] {
      const app::Quantity q = app::parse_quantity(first_line);
      (void)app::format_si(q.value, q.dim);
      (void)app::si_unit(q.dim);
    });
    guarded("parse_quantity_as", [&] { (void)app::parse_quantity_as(first_line, d); });
  }

  // 2. A --set override on a valid scenario.
  if (const std::size_t eq = first_line.find('='); eq != std::string_view::npos && first_line.size() <= 512) {
    guarded("set_path", [&] {
      const app::TreePtr base = app::parse_yaml_text(base_text(), "base.yaml");
      app::set_path(*base, first_line.substr(0, eq), first_line.substr(eq + 1));
      build_and_check(base);
    });
  }

  // 3. The whole input as a scenario file.
  guarded("scenario", [&] {
    const app::TreePtr tree = app::parse_yaml_text(text, scenario_path());
    (void)app::to_yaml(*tree);
    build_and_check(tree);
  });
  return 0;
}
