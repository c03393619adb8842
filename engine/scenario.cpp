#include "engine/scenario.hpp"

#include <cmath>
#include <cstdio>

namespace navmc::engine {

std::int64_t Scenario::imu_steps() const { return std::llround(duration * imu.rate_hz); }
std::int64_t Scenario::steps_per_output() const { return std::llround(imu.rate_hz / output.rate_hz); }
std::int64_t Scenario::steps_per_gnss() const { return std::llround(imu.rate_hz / gnss.rate_hz); }
std::int64_t Scenario::steps_per_aiding() const { return std::llround(imu.rate_hz / filter.aiding.rate_hz); }
std::int64_t Scenario::steps_per_odometer() const { return std::llround(imu.rate_hz / vehicle.odometer.rate_hz); }

std::string truth_key(const Scenario& s) {
  std::string k = s.trajectory_yaml;
  char buf[80];
  std::snprintf(buf, sizeof buf, "|%.17g|%.17g", s.imu.rate_hz, s.duration);
  k += buf;  // (not `k + buf`: GCC 12 warns falsely, -Wrestrict, on that form)
  return k;
}

}  // namespace navmc::engine
