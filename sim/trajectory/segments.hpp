// Segment planning: the ordered segment list (with nested repeats) expanded
// into timed pieces, each changing one kinematic channel with a smooth pulse
// of its rate (kinematics.hpp smooth_pulse), and the kinematic source that
// evaluates them. Semantics in SEGMENTS.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/trajectory/kinematics.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::sim {

/// The planned kinematic state between pieces (all rates are zero there and
/// the flight-path angle and turn bank are zero).
struct KinState {
  double speed = 0.0;    // [m/s]
  double heading = 0.0;  // course and body yaw, unwrapped [rad]
  double roll = 0.0;     // Euler roll (without a coordinated turn's bank), unwrapped [rad]
  double pitch = 0.0;    // Euler pitch offset above the flight path, unwrapped [rad]
  double height = 0.0;   // planned height (for to_height) [m]
};

/// Which quantity a piece shapes: the channel's value follows
/// x(u) = x0 + peak * integral(S), its rate peak * S(u); for `vertical` the
/// vertical speed itself is peak * S(u) (the body climbs and levels off).
enum class Channel { hold, speed, heading, vertical, roll, pitch };

struct Piece {
  double t0 = 0.0;        // start [s]
  double duration = 0.0;  // [s], > 0
  Channel channel = Channel::hold;
  double peak = 0.0;      // peak rate: m/s^2 (speed), rad/s (heading, roll, pitch), m/s (vertical, signed up)
  double tau = 1.0;       // transition used (<= duration / 2) [s]
  bool coordinated = false;  // heading pieces: bank = atan(speed * yaw rate / g)
  KinState s0;            // state at t0
};

struct SegmentPlan {
  std::vector<Piece> pieces;  // in time order, contiguous
  KinState end;               // state after the last piece (held for ever)
  double t_end = 0.0;         // end of the last piece [s]
  double g = 9.80665;         // gravity magnitude at the start, for coordinated turns [m/s^2]
};

/// Expands the segments up to `horizon_s` (segments starting at or after it are
/// not planned). Throws TrajectoryError naming the segment path. At most
/// 1,000,000 pieces: beyond, an error for a finite horizon; with an infinite
/// horizon the plan silently stops there (t_end is then not the natural end).
SegmentPlan plan_segments(const TrajectorySpec& spec, double horizon_s);

class SegmentSource final : public KinematicSource {
 public:
  explicit SegmentSource(SegmentPlan plan);
  KinematicSample sample(double t) const override;
  const SegmentPlan& plan() const { return plan_; }

 private:
  SegmentPlan plan_;
};

}  // namespace navmc::sim
