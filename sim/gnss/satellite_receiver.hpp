// The receiver of gnss.solution: least_squares (issue 19): at each epoch it
// measures the pseudorange and pseudo-range rate of every visible satellite
// (sim/gnss/ranging_errors.hpp: the true range and rate at the antenna plus
// the per-satellite errors and the receiver clock) and solves its own
// position, velocity and clock by iterated least squares
// (nav/gnss/least_squares.hpp, Groves 9.4.1). The fix it hands the filter
// carries the covariance the receiver computes, (H^T W H)^-1 (Groves (9.38)),
// position and velocity blocks in ECEF, with the weights W of the ranging
// errors the receiver BELIEVES (filter.model.gnss, matched by default):
// sigma_j^2 = pseudorange_variance(believed, el_j), el_j the satellite's
// elevation (at the true antenna: the receiver's own elevation differs by
// its position error over the range, < 1e-5 rad).
// Below 4 satellites, when the solution does not converge, or when the PDOP
// of the receiver's own solution exceeds GnssSpec::pdop_mask (as receivers
// do: u-blox's default PDOP mask is 25), there is no fix. Without the mask,
// a near-singular geometry (PDOP in the thousands in an urban canyon) gives
// fixes whose error the linear covariance no longer describes: measured on
// the 20 m x 25 m canyon, NIS of 1e3-4e4 after such fixes.
// Each solve starts from the previous fix (the first from the Earth's centre
// and a zero clock), as a receiver does.
#pragma once

#include <array>

#include "nav/gnss/least_squares.hpp"
#include "nav/gnss/satellite.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/gnss/ranging_errors.hpp"
#include "sim/random/rng.hpp"

namespace navmc::sim {

class SatelliteFixReceiver {
 public:
  /// `truth` is the receiver's real error model, `believed` the one its
  /// weights and covariance assume; `noise` the trial's own stream
  /// (stream::gnss_satellites).
  SatelliteFixReceiver(const GnssSpec& truth, const RangingErrorSpec& believed, const Rng& noise);

  /// The fix at time t [s] of the truth state and true angular rate, from the
  /// visible satellites `sats` with their elevations. False: no fix.
  bool measure(double t, const nav::NavState& truth, const Vector3d& w_ib_b, const nav::SatelliteSet& sats,
               const std::array<double, nav::kMaxSatellites>& elevations, GnssFix& out);

  /// The raw pseudoranges and pseudo-range rates of `sats` at time t (what a
  /// tightly coupled filter takes), without a fix.
  const nav::RangingMeasurements& measure_ranges(double t, const nav::NavState& truth, const Vector3d& w_ib_b,
                                                 const nav::SatelliteSet& sats,
                                                 const std::array<double, nav::kMaxSatellites>& elevations);

  const nav::LeastSquaresFix& last_solution() const { return last_; }
  const RangingReceiver& ranging() const { return ranging_; }

 private:
  Vector3d lever_arm_b_;
  double pdop_mask_;
  RangingErrorSpec believed_;
  RangingReceiver ranging_;
  nav::RangingMeasurements meas_;
  nav::RangingVariances var_;
  nav::LeastSquaresGuess guess_;
  nav::LeastSquaresFix last_;
};

}  // namespace navmc::sim
