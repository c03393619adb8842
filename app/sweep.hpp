// `navmc sweep`: a parameter sweep (trade study) from the command line. The
// sweep itself (files, resume, points, table) is study/sweep_runner.hpp; this
// is the command: its options, the progress on stderr, the table on stdout
// and the exit status.
#pragma once

#include "study/sweep_point.hpp"
#include "study/sweep_runner.hpp"

namespace navmc::app {

struct SweepCommand : SweepOptions {
  bool quiet = false;  // no progress on the terminal
};

/// Runs (or with `resume` completes) a sweep; returns the exit status of commands.hpp
/// (0 ok, 2 bad input, 3 runtime failure, 130 interrupted).
int cmd_sweep(const SweepCommand& c);

}  // namespace navmc::app
