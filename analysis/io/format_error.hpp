// The error of analysis/io's text readers (IMU logs, KF-GINS and CSV files):
// one line, "file:line: message" (or "file: message"; "--option: message" for
// a reading option that does not fit the file). The configuration layer
// reports it as its ConfigError, with the same text.
#pragma once

#include <stdexcept>

namespace navmc::analysis::io {

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace navmc::analysis::io
