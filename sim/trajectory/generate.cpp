#include <cmath>
#include <cstdio>
#include <string>
#include <limits>

#include "nav/core/constants.hpp"
#include "sim/trajectory/kinematics.hpp"
#include "sim/trajectory/profile.hpp"
#include "sim/trajectory/segments.hpp"
#include "sim/trajectory/trajectory.hpp"
#include "sim/trajectory/waypoints.hpp"

namespace navmc::sim {

TrajectoryError::TrajectoryError(std::string where_, std::string message_)
    : std::runtime_error(where_.empty() ? message_ : where_ + ": " + message_),
      where(std::move(where_)),
      message(std::move(message_)) {}

namespace {

using nav::units::deg;

void check_start(const TrajectorySpec& spec) {
  const StartSpec& s = spec.start;
  if (!(std::abs(s.latitude) <= 89.9 * deg))
    throw TrajectoryError("start.latitude", "latitude beyond +-89.9 deg (the local NED frame is singular at the poles)");
  if (!std::isfinite(s.longitude) || !std::isfinite(s.height) || !std::isfinite(s.heading) || !std::isfinite(s.pitch) ||
      !std::isfinite(s.roll))
    throw TrajectoryError("start", "non-finite value");
  if (!(s.speed >= 0.0) || !std::isfinite(s.speed)) throw TrajectoryError("start.speed", "speed below zero");
}

enum class Kind { segments, waypoints, file };
Kind kind_of(const TrajectorySpec& spec) {
  const bool f = !spec.file.empty(), w = !spec.waypoints.empty(), s = !spec.segments.empty();
  if ((f && (w || s)) || (w && s)) throw TrajectoryError("", "give only one of segments, waypoints, file");
  return f ? Kind::file : (w ? Kind::waypoints : Kind::segments);
}

std::int64_t epoch_count(double rate, double duration) {
  if (!(rate > 0.0) || !std::isfinite(rate)) throw TrajectoryError("", "the IMU rate must be above zero");
  if (!(duration >= 0.0) || !std::isfinite(duration)) throw TrajectoryError("", "the duration must not be negative");
  const double n = duration * rate;
  if (n > 1e10) throw TrajectoryError("", "too many IMU epochs");
  const double r = std::round(n);
  const std::int64_t intervals =
      std::abs(n - r) <= 1e-6 * std::max(1.0, n) ? static_cast<std::int64_t>(r) : static_cast<std::int64_t>(std::floor(n));
  return intervals + 1;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

void check_span(const Profile& p, double duration) {
  if (duration > p.span() + 1e-9 * std::max(1.0, p.span()))
    throw TrajectoryError("file", p.path + ": the profile covers " + num(p.span()) + " s but the scenario lasts " +
                                      num(duration) + " s");
}

}  // namespace

Truth generate_truth(const TrajectorySpec& spec, double imu_rate_hz, double duration_s) {
  const std::int64_t K = epoch_count(imu_rate_hz, duration_s);
  const double dt = 1.0 / imu_rate_hz;
  const double covered = static_cast<double>(K - 1) * dt;
  switch (kind_of(spec)) {
    case Kind::file: {
      const Profile p = load_profile_csv(spec.file);
      check_span(p, covered);
      const ProfileSource src(p);
      return integrate_truth(src, src.start(), dt, K);
    }
    case Kind::waypoints: {
      check_start(spec);
      const WaypointPath path(spec.start, spec.waypoints);
      path.check_horizontal_speed();
      return integrate_truth(path, {spec.start.latitude, spec.start.longitude, spec.start.height}, dt, K);
    }
    case Kind::segments:
      break;
  }
  check_start(spec);
  const SegmentSource src(plan_segments(spec, covered));
  return integrate_truth(src, {spec.start.latitude, spec.start.longitude, spec.start.height}, dt, K);
}

void validate_trajectory(const TrajectorySpec& spec, double horizon_s) {
  switch (kind_of(spec)) {
    case Kind::file: {
      const Profile p = load_profile_csv(spec.file);
      if (std::isfinite(horizon_s)) check_span(p, horizon_s);
      const ProfileSource src(p);  // checks the attitude steps
      return;
    }
    case Kind::waypoints: {
      check_start(spec);
      const WaypointPath path(spec.start, spec.waypoints);
      path.check_horizontal_speed();
      return;
    }
    case Kind::segments:
      check_start(spec);
      (void)plan_segments(spec, horizon_s);
      return;
  }
}

double natural_duration(const TrajectorySpec& spec) {
  switch (kind_of(spec)) {
    case Kind::file:
      return load_profile_csv(spec.file).span();
    case Kind::waypoints:
      return WaypointPath(spec.start, spec.waypoints).end_time();
    case Kind::segments:
      break;
  }
  return plan_segments(spec, std::numeric_limits<double>::infinity()).t_end;
}

}  // namespace navmc::sim
