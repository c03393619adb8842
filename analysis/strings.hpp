// The string helpers the rooms above share (analysis/io's readers, config/,
// study/, app/): one definition each. Header only; no navmc types.
#pragma once

#include <cctype>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace navmc::analysis {

/// `s` without its leading and trailing white space (std::isspace).
[[nodiscard]] inline std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// One number in a printf format of one double: fmt("%.4g", 0.0123456) is "0.01235".
[[nodiscard]] inline std::string fmt(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

/// The items with `sep` between them: join({"a", "b"}, ", ") is "a, b".
[[nodiscard]] inline std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) s += sep;
    s += items[i];
  }
  return s;
}

}  // namespace navmc::analysis
