// Placeholder until the consistency gate lands (being written now).
#include "app/checks.hpp"

#include <ostream>

namespace navmc::app {
std::vector<CheckSpec> parse_checks(const Node& checks) { checks.fail("checks are not implemented yet"); }
std::vector<CheckSpec> default_checks(bool) { return {}; }
std::vector<CheckResult> evaluate_checks(const std::vector<CheckSpec>&, const analysis::EnsembleAccumulator&) {
  return {};
}
bool report_checks(const std::vector<CheckResult>&, std::ostream& out) {
  out << "checks are not implemented yet\n";
  return false;
}
}  // namespace navmc::app
