// What a result file says of a Monte-Carlo run besides its statistics:
// version, resolved scenario, seed, completeness, outages and, when the
// receiver uses satellites, the sky of the truth (/gnss). One definition for
// `navmc run` and each sweep point (analysis/io/run_file.hpp has the layout).
#pragma once

#include "analysis/io/run_file.hpp"
#include "engine/ensemble.hpp"
#include "engine/scenario.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::app {

analysis::h5::RunMetadata run_metadata(const engine::Scenario& s, const sim::Truth& truth, const engine::RunResult& r);

}  // namespace navmc::app
