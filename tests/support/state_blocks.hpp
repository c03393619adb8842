// The first index of every block of an error-state layout, and its size at
// the end: the blocks the F and H tests compare one by one.
#pragma once

#include <algorithm>
#include <vector>

#include "nav/ins/error_state.hpp"

namespace navmc::test {

inline std::vector<int> block_starts(const nav::StateLayout& L) {
  std::vector<int> b = {nav::ix::att, nav::ix::vel, nav::ix::pos, nav::ix::ba, nav::ix::bg};
  for (const int at : {L.sa, L.sg, L.ma, L.mg, L.gg, L.gma, L.gmg, L.clk})
    if (at >= 0) b.push_back(at);
  if (L.veh >= 0) {  // the odometer scale factor, then the two mounting angles
    b.push_back(L.veh);
    b.push_back(L.veh + 1);
  }
  std::sort(b.begin(), b.end());
  b.push_back(L.size);
  return b;
}

}  // namespace navmc::test
