// Placeholder until the sweep engine lands (being written now).
#include "app/sweep.hpp"

#include <cstdio>

#include "app/commands.hpp"

namespace navmc::app {
int cmd_sweep(const SweepCommand&) {
  std::fprintf(stderr, "navmc: error: sweep is not implemented yet\n");
  return kExitRuntime;
}
}  // namespace navmc::app
