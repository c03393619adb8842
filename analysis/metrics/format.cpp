// Number formats of the verdicts and reports; see format.hpp.
#include "analysis/metrics/format.hpp"

#include <cstdio>

namespace navmc::analysis {

std::string format_number(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

std::string format_percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * share);
  return buf;
}

std::string format_seconds(double t) { return format_number(t, 6) + " s"; }

}  // namespace navmc::analysis
