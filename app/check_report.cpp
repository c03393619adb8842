// The consistency gate's report; see check_report.hpp.
#include "app/check_report.hpp"

#include <ostream>
#include <string>

#include "analysis/metrics/format.hpp"

namespace navmc::app {

bool report_checks(const std::vector<analysis::CheckResult>& results, std::ostream& out) {
  bool all = true;
  int failed = 0;
  for (const analysis::CheckResult& r : results) {
    all = all && r.pass;
    if (!r.pass) ++failed;
    out << "  " << (r.pass ? "PASS" : "FAIL") << "  " << r.spec.label << ": " << r.measured_text << " (required "
        << r.bound << ")\n";
    out << "        " << r.detail << "\n";
    if (!r.pass && !r.failing_times.empty()) {
      out << "        first failing epochs:";
      for (std::size_t i = 0; i < r.failing_times.size(); ++i)
        out << (i ? ", " : " ") << "t = " << analysis::format_seconds(r.failing_times[i]) << " ("
            << analysis::format_number(r.failing_values[i]) << ")";
      out << "\n";
    }
  }
  if (results.empty()) out << "  no checks declared\n";
  out << "  " << (all ? "all " + std::to_string(results.size()) + " checks passed"
                      : std::to_string(failed) + " of " + std::to_string(results.size()) + " checks FAILED")
      << "\n";
  return all;
}

}  // namespace navmc::app
