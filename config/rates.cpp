// Rates against the IMU rate; see rates.hpp.
#include "config/rates.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace navmc::app {

std::int64_t rate_ratio(double rate_hi, double rate_lo, const Node& n, const char* what) {
  const double r = rate_hi / rate_lo;
  const std::int64_t k = std::llround(r);
  if (k < 1 || std::abs(r - static_cast<double>(k)) > 1e-9 * r)
    n.fail(std::string("the IMU rate must be an integer multiple of the ") + what + " rate (ratio " +
           std::to_string(r) + ")");
  return k;
}

void check_rate(double imu_rate_hz, double rate_hz, const Node& n, const char* what) {
  if (rate_hz > imu_rate_hz * (1.0 + 1e-9)) {
    std::ostringstream os;
    os << "the " << what << " rate " << rate_hz << " Hz is above the IMU rate " << imu_rate_hz << " Hz";
    n.fail(os.str());
  }
  rate_ratio(imu_rate_hz, rate_hz, n, what);
}

}  // namespace navmc::app
