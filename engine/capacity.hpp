// The run-time state size -> the compile-time capacity of the filter
// (nav/ins/error_state.hpp, capacities): the one dispatch of the engine.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>

#include "nav/ins/error_state.hpp"

namespace navmc::engine {

/// Calls f(std::integral_constant<int, N>{}) with N the smallest capacity that
/// holds `states`; throws std::invalid_argument when none does.
template <class F>
decltype(auto) with_capacity(int states, F&& f) {
  switch (nav::state_capacity(states)) {
#define NAVMC_CAPACITY_CASE(N) \
  case N:                      \
    return f(std::integral_constant<int, N>{});
    NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_CAPACITY_CASE)
#undef NAVMC_CAPACITY_CASE
    default:
      break;
  }
  throw std::invalid_argument("the filter has " + std::to_string(states) + " states; navmc's largest capacity is " +
                              std::to_string(nav::kMaxStateCapacity) +
                              " (nav/ins/error_state.hpp, NAVMC_FOR_EACH_STATE_CAPACITY)");
}

}  // namespace navmc::engine
