// Numbers in the text of verdicts and check reports: one format for each kind
// of number, so that a value reads the same in every message.
#pragma once

#include <string>

namespace navmc::analysis {

/// `digits` significant digits, printf "%.*g": format_number(2.54321) is "2.543".
[[nodiscard]] std::string format_number(double value, int digits = 4);

/// A share as a percentage with one decimal, printf "%.1f%%": 0.85 is "85.0%".
[[nodiscard]] std::string format_percent(double share);

/// A time in seconds, six significant digits and the unit: 300 is "300 s".
[[nodiscard]] std::string format_seconds(double t);

}  // namespace navmc::analysis
