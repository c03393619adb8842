// A scenario's trajectory description (plain structs, SI, no YAML) and the
// generator that turns it into the shared Truth. Segment semantics are
// documented in sim/trajectory/SEGMENTS.md; the YAML syntax is parsed by
// config/trajectory_config.hpp.
//
// Three mutually exclusive sources of motion:
//  - segments (possibly none): a kinematic description from `start`;
//    no segments and zero start speed = a body at rest at `start`;
//  - waypoints: a smooth (C2) path from `start` through positions with speeds;
//  - file: a CSV truth profile in Groves' format (start taken from its first row).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "sim/trajectory/truth.hpp"

namespace navmc::sim {

/// A trajectory description that cannot be flown. `where` is the spec path of
/// the offending element ("segments[2].repeat.segments[1]", "waypoints[3]",
/// "start", "file", or empty), so that the scenario parser can point at the
/// YAML line; what() = "<where>: <message>" (or the message alone).
struct TrajectoryError : std::runtime_error {
  TrajectoryError(std::string where_, std::string message_);
  std::string where;
  std::string message;
};

/// Initial state. The velocity is horizontal, along `heading`.
struct StartSpec {
  double latitude = 0.0;   // geodetic [rad]
  double longitude = 0.0;  // [rad]
  double height = 0.0;     // above the WGS-84 ellipsoid [m]
  double heading = 0.0;    // course of the velocity and body yaw, from north [rad]
  double pitch = 0.0;      // Euler pitch of the body (the velocity stays level) [rad]
  double roll = 0.0;       // Euler roll of the body [rad]
  double speed = 0.0;      // along the heading [m/s], >= 0
};

struct Segment;

/// Segment kinds. An unset optional is "not given"; which combinations are
/// valid is listed in SEGMENTS.md (exactly the end conditions that determine
/// the segment). Signs: rates/angles of turn, roll and pitch are signed (turn
/// right, roll right wing down, pitch nose up are positive); accelerations,
/// vertical rates and height changes are magnitudes (the kind gives the sign).
namespace seg {
struct Static {  // at rest
  double duration = 0.0;  // [s]
};
struct Cruise {  // constant velocity and attitude
  std::optional<double> duration = std::nullopt;  // [s]
  std::optional<double> distance = std::nullopt;  // [m]
};
struct SpeedChange {  // accelerate / decelerate along the path
  bool decelerate = false;
  std::optional<double> rate = std::nullopt;      // peak |dspeed/dt| [m/s^2], > 0
  std::optional<double> to_speed = std::nullopt;  // final speed [m/s], >= 0
  std::optional<double> duration = std::nullopt;  // [s], including the transitions
};
struct Turn {  // heading change; coordinated (banked) or flat
  std::optional<double> rate = std::nullopt;        // peak yaw rate about the local vertical [rad/s], signed
  std::optional<double> bank = std::nullopt;        // peak bank, coordinated turn [rad], signed; rate = g tan(bank)/speed
  bool coordinated = false;                         // with `rate`: bank the body as a coordinated turn
  std::optional<double> to_heading = std::nullopt;  // [rad]
  std::optional<double> angle = std::nullopt;       // heading change [rad], signed
  std::optional<double> duration = std::nullopt;    // [s]
};
struct VerticalChange {  // climb / descend, levelling off at the end
  bool descend = false;
  std::optional<double> rate = std::nullopt;       // peak vertical speed [m/s], > 0, below the speed
  std::optional<double> pitch = std::nullopt;      // peak flight-path angle [rad], > 0
  std::optional<double> to_height = std::nullopt;  // [m]
  std::optional<double> by = std::nullopt;         // height change [m], > 0
  std::optional<double> duration = std::nullopt;   // [s]
};
// Roll or pitch manoeuvre: changes the body's Euler roll (a rotation about the
// body x axis) or its Euler pitch offset above the flight path (a rotation
// about the horizontal axis across the heading; the body y axis when wings are
// level); the path is unchanged.
struct Rotation {
  enum class Axis { roll, pitch };
  Axis axis = Axis::roll;
  std::optional<double> rate = std::nullopt;      // peak rate [rad/s], signed
  std::optional<double> angle = std::nullopt;     // change [rad], signed
  std::optional<double> to = std::nullopt;        // final roll (or pitch offset) [rad]
  std::optional<double> duration = std::nullopt;  // [s]
};
struct Repeat {
  std::int64_t count = 1;  // >= 1
  // No default member initializer: `{}` here makes clang (C++20, constexpr
  // std::vector) instantiate vector<Segment>'s destructor while Segment is
  // still incomplete, a hard error; the implicit default constructor
  // value-initializes it the same way once Segment is complete.
  std::vector<Segment> segments;  // flown in order, count times
};
}  // namespace seg

struct Segment {
  std::variant<seg::Static, seg::Cruise, seg::SpeedChange, seg::Turn, seg::VerticalChange, seg::Rotation, seg::Repeat>
      motion;
  std::optional<double> transition = std::nullopt;  // overrides TrajectorySpec::transition for this segment [s]
};

struct Waypoint {
  double latitude = 0.0;   // [rad]
  double longitude = 0.0;  // [rad]
  double height = 0.0;     // [m]
  double speed = 0.0;      // speed when passing the waypoint [m/s], > 0
};

struct TrajectorySpec {
  StartSpec start;
  std::vector<Segment> segments;
  std::vector<Waypoint> waypoints;
  std::string file;         // Groves-format CSV profile (path as resolved by the parser); empty: none
  double transition = 1.0;  // duration of every ramp (smootherstep, kinematics.hpp) [s], > 0
};

/// Truth at imu_rate_hz over [0, duration_s]: epochs k = 0..K-1 with
/// K - 1 = round(duration * rate) (floor when duration is not a whole number
/// of IMU intervals). Segments longer than the duration are truncated; when
/// they end earlier, the body continues at its final velocity and attitude
/// (at rest if it had stopped). A file profile must cover the duration.
/// Throws TrajectoryError for descriptions that cannot be flown.
Truth generate_truth(const TrajectorySpec& spec, double imu_rate_hz, double duration_s);

/// All checks generate_truth makes before integrating (plans the segments up
/// to `horizon_s`, builds the waypoint path, reads the file), without the work.
void validate_trajectory(const TrajectorySpec& spec, double horizon_s = std::numeric_limits<double>::infinity());

/// The duration the description itself defines [s]: end of the last segment
/// (of the first 1,000,000 pieces of a huge repeat),
/// time at the last waypoint, span of the file; 0 for a body at rest.
double natural_duration(const TrajectorySpec& spec);

}  // namespace navmc::sim
