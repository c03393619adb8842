// A smooth path from `start` through waypoints with speeds.
//
// Geodetic latitude, longitude and height are each a quintic Hermite
// polynomial of time on every leg, matching position, rate and second
// derivative at the waypoints, so the path passes through every waypoint and
// its velocity and acceleration (hence specific force) are continuous (C2).
//  - leg time: 2 d / (s_i + s_{i+1}), d the straight-line distance;
//  - velocity at a waypoint: its speed along the bisector of the unit chords
//    in and out (at the start: the start heading, level; at the last
//    waypoint: the incoming chord);
//  - acceleration at an interior waypoint: the central difference of the
//    neighbouring waypoint velocities; zero (in NED) at the start and at the
//    last waypoint, after which the body continues at constant velocity.
// Attitude: yaw along the horizontal velocity, pitch along the flight path,
// plus the start's roll and pitch offsets (constant). Speeds must be above
// zero (a stop leaves the heading undefined).
#pragma once

#include <vector>

#include "sim/trajectory/kinematics.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::sim {

class WaypointPath final : public KinematicSource {
 public:
  /// Throws TrajectoryError naming "start" or "waypoints[i]".
  WaypointPath(const StartSpec& start, const std::vector<Waypoint>& waypoints);
  KinematicSample sample(double t) const override;
  /// Time at the last waypoint [s].
  double end_time() const { return legs_.back().t0 + legs_.back().T; }
  /// Time at waypoint i (0-based, not counting the start) [s].
  double time_at(std::size_t i) const { return legs_[i].t0 + legs_[i].T; }
  /// Throws if the horizontal speed nearly vanishes anywhere on the path
  /// (checked at 20 Hz), naming the leg's waypoint.
  void check_horizontal_speed() const;

 private:
  struct Leg {
    double t0 = 0.0, T = 0.0;
    Vector3d c[6];  // (L, lambda, h) = sum c_j s^j, s = (t - t0)/T in [0, 1]
  };
  KinematicSample from_geodetic(const Vector3d& p, const Vector3d& p_dot, const Vector3d& p_ddot) const;
  std::vector<Leg> legs_;
  Vector3d v_end_n_;           // NED velocity after the last waypoint
  double roll_ = 0.0, pitch_ = 0.0;
};

}  // namespace navmc::sim
