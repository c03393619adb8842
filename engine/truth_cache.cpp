// The kept truth; see truth_cache.hpp.
#include "engine/truth_cache.hpp"

#include "sim/trajectory/trajectory.hpp"

namespace navmc::engine {

const sim::Truth& TruthCache::truth_for(const Scenario& s) {
  std::string key = truth_key(s);
  if (!truth_ || key != key_) {
    truth_ = sim::generate_truth(s.trajectory, s.imu.rate_hz, s.duration);
    key_ = std::move(key);
  }
  return *truth_;
}

}  // namespace navmc::engine
