// Stationarity detection from the IMU alone (issue 20), for zero-velocity and
// zero-angular-rate updates when a navigation program is not told when the
// vehicle stands still: a block threshold test on the raw increments, in the
// spirit of the moving-variance / angular-rate-energy detectors of Skog et
// al. (IEEE TBME 57(11), 2010), without their sliding window so that it needs
// no sample buffer (no heap, O(1) per IMU step).
//
// The IMU stream is cut into consecutive windows of `window` seconds. At the
// end of each window the test declares it stationary when both
//   std(|f~|) over the window <= accel_std   (specific-force magnitude: a car
//                                            at rest sees gravity alone)
//   |mean(w~)| over the window <= gyro_rate  (mean angular rate vector)
// with f~ = dv~ / dt and w~ = dtheta~ / dt of each raw increment. The mean
// rate, not its magnitude per sample, so that white gyro noise (ARW / sqrt(dt)
// per sample, far above a tactical bias) averages out; the Earth rate
// (7.3e-5 rad/s) must be below gyro_rate. A window is all or nothing: the
// updates of a detected window follow it (the caller applies them at the
// window end), so a real standstill is detected up to one window late and a
// stop shorter than two windows may be missed.
#pragma once

#include <Eigen/Core>

#include "nav/ins/mechanization.hpp"

namespace navmc::nav {

struct StationarityThresholds {
  double window = 1.0;      // detection window [s] (> 0)
  double accel_std = 0.05;  // max std of |f~| over a window [m/s^2] (> 0)
  double gyro_rate = 0.01;  // max |mean w~| over a window [rad/s] (> 0)
};

class StationarityDetector {
 public:
  /// Throws std::invalid_argument unless every threshold is finite and > 0.
  explicit StationarityDetector(const StationarityThresholds& t);
  /// Adds one raw IMU increment over dt [s] (> 0). Returns true when this
  /// increment completes a window (the window's verdict is then stationary()).
  bool add(const ImuIncrement& measured, double dt);
  /// The verdict of the last completed window (false before the first).
  bool stationary() const { return stationary_; }
  /// The statistics of the last completed window (for tests and diagnostics).
  double last_accel_std() const { return last_accel_std_; }   // [m/s^2]
  double last_mean_rate() const { return last_mean_rate_; }   // [rad/s]

 private:
  StationarityThresholds t_;
  // Running sums of the current window (Welford would be overkill: |f| ~ 9.8
  // and a window holds at most ~1e5 samples, so the sum of squares loses at
  // most 1e-9 relative; the test centres |f| on g first to keep it exact).
  double time_ = 0.0;
  long samples_ = 0;
  double sum_f_ = 0.0, sum_f2_ = 0.0;  // of |f~| - 9.8 [m/s^2], [m^2/s^4]
  Vector3d sum_dtheta_ = Vector3d::Zero();  // [rad]
  bool stationary_ = false;
  double last_accel_std_ = 0.0, last_mean_rate_ = 0.0;
};

}  // namespace navmc::nav
