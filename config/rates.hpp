// The rates of a scenario against its IMU rate: every sensor, update and
// output epoch falls on an IMU sample, so each rate divides the IMU rate.
// Errors are ConfigError "file:line: key.path: message" at the rate's key.
#pragma once

#include <cstdint>

#include "config/node.hpp"

namespace navmc::app {

/// rate_hi / rate_lo as an integer >= 1 (1e-9 relative slack); otherwise
/// "the IMU rate must be an integer multiple of the <what> rate (ratio r)" at n.
std::int64_t rate_ratio(double rate_hi, double rate_lo, const Node& n, const char* what);

/// A sensor or update rate: at most the IMU rate, and dividing it.
void check_rate(double imu_rate_hz, double rate_hz, const Node& n, const char* what);

}  // namespace navmc::app
