// The consistency gate's report on the command line (`navmc run --check`, the
// scenario's `checks:` block): one PASS/FAIL line per check with the measured
// value and the bound, what was compared, and the first failing epochs.
#pragma once

#include <iosfwd>
#include <vector>

#include "analysis/metrics/checks.hpp"

namespace navmc::app {

/// Prints one line per check (PASS/FAIL, measured value, bound, first failing
/// epochs); returns true when all pass.
bool report_checks(const std::vector<analysis::CheckResult>& results, std::ostream& out);

}  // namespace navmc::app
