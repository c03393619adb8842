#include "nav/aiding/stationarity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace navmc::nav {

namespace {
// Centre of the specific-force magnitude: a nominal gravity, so that the sums
// of |f| - kCentre stay small and the one-pass variance keeps its digits.
// Any constant near |g| would do (the std does not depend on it).
constexpr double kCentre = 9.8;  // [m/s^2]

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

StationarityDetector::StationarityDetector(const StationarityThresholds& t) : t_(t) {
  if (!positive(t.window) || !positive(t.accel_std) || !positive(t.gyro_rate))
    throw std::invalid_argument("StationarityThresholds: window, accel_std and gyro_rate must be finite and > 0");
}

// Block version of the acceleration-moving-variance and angular-rate tests of
// Skog, Handel, Nilsson, Rantakokko, "Zero-velocity detection - an algorithm
// evaluation", IEEE TBME 57(11), 2010, sec. III: accel std of |f~| over the
// window; gyro test on the window-mean rate vector (header comment).
bool StationarityDetector::add(const ImuIncrement& measured, double dt) {
  if (!positive(dt)) throw std::invalid_argument("StationarityDetector::add: dt must be > 0");
  const double x = measured.dv_ib_b.norm() / dt - kCentre;  // |f~| - 9.8
  sum_f_ += x;
  sum_f2_ += x * x;
  sum_dtheta_ += measured.dtheta_ib_b;
  time_ += dt;
  ++samples_;
  // Relative tolerance: a window of n samples of dt sums to n dt only to rounding.
  if (time_ < t_.window - 1e-9 * t_.window) return false;

  const double n = static_cast<double>(samples_);
  const double mean = sum_f_ / n;
  last_accel_std_ = std::sqrt(std::max(0.0, sum_f2_ / n - mean * mean));  // population std
  last_mean_rate_ = sum_dtheta_.norm() / time_;
  stationary_ = last_accel_std_ <= t_.accel_std && last_mean_rate_ <= t_.gyro_rate;

  time_ = 0.0;
  samples_ = 0;
  sum_f_ = sum_f2_ = 0.0;
  sum_dtheta_.setZero();
  return true;
}

}  // namespace navmc::nav
