#include "config/trajectory_config.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "nav/core/constants.hpp"

namespace navmc::app {

namespace {

using nav::units::deg;
using namespace sim;

constexpr double kMaxDuration = 1e7;  // [s] (115 days)

std::string deg_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g deg", v);
  return b;
}

double angle_in(const Node& n, double lo_deg, double hi_deg, bool strict = false) {
  const double v = n.quantity(dims::angle);
  const bool bad = strict ? !(v > lo_deg * deg && v < hi_deg * deg) : !(v >= lo_deg * deg && v <= hi_deg * deg);
  if (bad)
    n.fail("angle " + deg_text(v / deg) + " out of range " + (strict ? "(" : "[") + deg_text(lo_deg) + ", " +
           deg_text(hi_deg) + (strict ? ")" : "]"));
  return v;
}
double any_angle(const Node& n) { return angle_in(n, -1e6, 1e6); }
double duration_of(const Node& n) { return n.quantity_in(dims::time, 0.0, kMaxDuration, true); }
double speed_of(const Node& n) {
  const double v = n.quantity(dims::velocity);
  if (v < 0.0) n.fail("speed below zero");
  if (v > 1e4) n.fail("speed above 10 km/s");
  return v;
}
double positive(const Node& n, const Dim& d, double hi) { return n.quantity_in(d, 0.0, hi, true); }

std::optional<double> opt(const Node& m, std::string_view key, double (*read)(const Node&)) {
  if (auto c = m.get(key)) return read(*c);
  return std::nullopt;
}

// `duration` or its alias `over`.
std::optional<double> duration_key(const Node& m) {
  const auto d = m.get("duration"), o = m.get("over");
  if (d && o) o->fail("give duration or over (the same thing), not both");
  if (d) return duration_of(*d);
  if (o) return duration_of(*o);
  return std::nullopt;
}

const std::vector<std::string> kKinds = {"static", "cruise", "accelerate", "decelerate", "turn",
                                         "climb",  "descend", "roll",      "pitch",      "repeat"};

Segment parse_segment(const Node& item);

std::vector<Segment> parse_segments(const Node& list) {
  if (!list.is_sequence()) list.fail("expected a list of segments (each '- kind: ...')");
  std::vector<Segment> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(parse_segment(list.at(i)));
  return out;
}

Segment parse_segment(const Node& item) {
  if (!item.is_map())
    item.fail("a segment is a map with one key naming its kind (static, cruise, accelerate, decelerate, turn, climb, "
              "descend, roll, pitch, repeat)");
  item.check_keys(kKinds);
  const std::vector<std::string> keys = item.keys();
  if (keys.size() != 1) item.fail("a segment has exactly one kind; found " + std::to_string(keys.size()));
  const std::string kind = keys.front();
  const Node v = item[kind];
  Segment s;
  // A scalar is the duration shorthand of static and cruise ("- static: 60 s").
  if (v.is_scalar()) {
    if (kind == "static") {
      s.motion = seg::Static{duration_of(v)};
    } else if (kind == "cruise") {
      s.motion = seg::Cruise{.duration = duration_of(v)};
    } else {
      v.fail("'" + kind + "' needs a map of parameters (see SEGMENTS.md)");
    }
    return s;
  }
  if (!v.is_map()) v.fail("expected a duration or a map of parameters");
  if (auto tr = v.get("transition")) s.transition = positive(*tr, dims::time, 3600.0);
  if (kind == "static") {
    v.check_keys({"duration", "over", "transition"});
    const auto d = duration_key(v);
    if (!d) v.fail("static needs a duration");
    s.motion = seg::Static{*d};
  } else if (kind == "cruise") {
    v.check_keys({"duration", "over", "distance", "transition"});
    seg::Cruise c;
    c.duration = duration_key(v);
    if (auto d = v.get("distance")) c.distance = positive(*d, dims::length, 1e9);
    if (c.duration.has_value() == c.distance.has_value()) v.fail("cruise needs exactly one of duration, distance");
    s.motion = c;
  } else if (kind == "accelerate" || kind == "decelerate") {
    v.check_keys({"rate", "to_speed", "duration", "over", "transition"});
    seg::SpeedChange c;
    c.decelerate = kind == "decelerate";
    if (auto r = v.get("rate")) c.rate = positive(*r, dims::acceleration, 1e4);
    c.to_speed = opt(v, "to_speed", speed_of);
    c.duration = duration_key(v);
    if (int(c.rate.has_value()) + int(c.to_speed.has_value()) + int(c.duration.has_value()) != 2)
      v.fail(kind + " needs exactly two of rate, to_speed, duration (or over)");
    s.motion = c;
  } else if (kind == "turn") {
    v.check_keys({"rate", "bank", "coordinated", "to_heading", "angle", "duration", "over", "transition"});
    seg::Turn c;
    if (auto r = v.get("rate")) c.rate = r->quantity_in(dims::angular_rate, -100.0, 100.0);
    if (auto b = v.get("bank")) c.bank = angle_in(*b, -85.0, 85.0);
    if (auto co = v.get("coordinated")) {
      if (c.bank) co->fail("a turn with bank is always coordinated; coordinated applies to a turn with rate");
      c.coordinated = co->boolean();
    }
    c.to_heading = opt(v, "to_heading", any_angle);
    c.angle = opt(v, "angle", any_angle);
    c.duration = duration_key(v);
    if (c.rate && c.bank) v.fail("give rate or bank, not both");
    const int ends = int(c.to_heading.has_value()) + int(c.angle.has_value()) + int(c.duration.has_value());
    if ((c.rate || c.bank) ? ends != 1 : !(c.duration && ends == 2))
      v.fail("turn needs rate or bank and one of to_heading, angle, duration; or a duration and one of to_heading, angle");
    s.motion = c;
  } else if (kind == "climb" || kind == "descend") {
    v.check_keys({"rate", "pitch", "to_height", "by", "duration", "over", "transition"});
    seg::VerticalChange c;
    c.descend = kind == "descend";
    if (auto r = v.get("rate")) c.rate = positive(*r, dims::velocity, 1e4);
    if (auto p = v.get("pitch")) c.pitch = angle_in(*p, 0.0, 89.0, true);
    if (auto h = v.get("to_height")) c.to_height = h->quantity_in(dims::length, -1e4, 1e6);
    if (auto b = v.get("by")) c.by = positive(*b, dims::length, 1e6);
    c.duration = duration_key(v);
    if (c.rate && c.pitch) v.fail("give rate or pitch, not both");
    const int ends = int(c.to_height.has_value()) + int(c.by.has_value()) + int(c.duration.has_value());
    if ((c.rate || c.pitch) ? ends != 1 : !(c.duration && ends == 2))
      v.fail(kind + " needs rate or pitch and one of to_height, by, duration; or a duration and one of to_height, by");
    s.motion = c;
  } else if (kind == "roll" || kind == "pitch") {
    v.check_keys({"rate", "angle", "to", "duration", "over", "transition"});
    seg::Rotation c;
    c.axis = kind == "roll" ? seg::Rotation::Axis::roll : seg::Rotation::Axis::pitch;
    if (auto r = v.get("rate")) c.rate = r->quantity_in(dims::angular_rate, -100.0, 100.0);
    c.angle = opt(v, "angle", any_angle);
    c.to = opt(v, "to", any_angle);
    c.duration = duration_key(v);
    const int ends = int(c.angle.has_value()) + int(c.to.has_value()) + int(c.duration.has_value());
    if (c.rate ? ends != 1 : !(c.duration && ends == 2))
      v.fail(kind + " needs a rate and one of angle, to, duration; or a duration and one of angle, to");
    s.motion = c;
  } else {  // repeat
    v.check_keys({"count", "segments", "transition"});
    seg::Repeat c;
    const Node n = v["count"];
    c.count = n.integer();
    if (c.count < 1 || c.count > 1'000'000) n.fail("count must be between 1 and 1000000");
    c.segments = parse_segments(v["segments"]);
    if (c.segments.empty()) v["segments"].fail("repeat has no segments");
    s.motion = std::move(c);
  }
  return s;
}

StartSpec parse_start(const Node& n) {
  n.expect_map();
  n.check_keys({"latitude", "longitude", "height", "heading", "pitch", "roll", "speed"});
  StartSpec s;
  s.latitude = angle_in(n["latitude"], -89.9, 89.9);
  s.longitude = angle_in(n["longitude"], -360.0, 360.0);
  s.height = n["height"].quantity_in(dims::length, -1e4, 1e6);
  s.heading = angle_in(n["heading"], -360.0, 360.0);
  if (auto p = n.get("pitch")) s.pitch = angle_in(*p, -89.9, 89.9);
  if (auto r = n.get("roll")) s.roll = angle_in(*r, -180.0, 180.0);
  if (auto v = n.get("speed")) s.speed = speed_of(*v);
  return s;
}

std::vector<Waypoint> parse_waypoints(const Node& list) {
  if (!list.is_sequence()) list.fail("expected a list of waypoints {latitude, longitude, height, speed}");
  if (list.size() == 0) list.fail("no waypoints");
  std::vector<Waypoint> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Node w = list.at(i);
    w.expect_map();
    w.check_keys({"latitude", "longitude", "height", "speed"});
    Waypoint p;
    p.latitude = angle_in(w["latitude"], -89.9, 89.9);
    p.longitude = angle_in(w["longitude"], -360.0, 360.0);
    p.height = w["height"].quantity_in(dims::length, -1e4, 1e6);
    p.speed = speed_of(w["speed"]);
    if (!(p.speed > 0.0)) w["speed"].fail("waypoint speed must be above zero (a stop leaves the heading undefined)");
    out.push_back(p);
  }
  return out;
}

// The node a TrajectoryError's path names ("segments[2].repeat.segments[1]",
// "start.speed", "waypoints[0]"); the deepest existing one.
Node locate(const Node& root, const std::string& where) {
  Node cur = root;
  std::size_t pos = 0;
  while (pos < where.size()) {
    std::size_t dot = where.find('.', pos);
    if (dot == std::string::npos) dot = where.size();
    const std::string part = where.substr(pos, dot - pos);
    pos = dot + 1;
    const std::size_t br = part.find('[');
    const std::string name = part.substr(0, br);
    if (!cur.is_map()) break;
    const auto child = cur.get(name);
    if (!child) break;
    cur = *child;
    if (br != std::string::npos) {
      const std::size_t idx = std::stoul(part.substr(br + 1));
      if (!cur.is_sequence() || idx >= cur.size()) break;
      cur = cur.at(idx);
    }
  }
  return cur;
}

}  // namespace

sim::TrajectorySpec parse_trajectory(const Node& t, const std::string& scenario_dir, double duration_s) {
  t.expect_map();
  t.check_keys({"start", "segments", "waypoints", "file", "transition"});
  TrajectorySpec spec;
  const auto segs = t.get("segments"), wps = t.get("waypoints"), file = t.get("file"), start = t.get("start");
  if (int(segs.has_value()) + int(wps.has_value()) + int(file.has_value()) > 1)
    t.fail("give only one of segments, waypoints, file");
  if (auto tr = t.get("transition")) spec.transition = positive(*tr, dims::time, 3600.0);
  if (file) {
    if (start) start->fail("a file profile starts at its first row; remove start");
    if (t.get("transition")) t["transition"].fail("transition applies to segments only");
    std::filesystem::path p(file->string());
    if (p.empty()) file->fail("empty file name");
    if (p.is_relative() && !scenario_dir.empty()) p = std::filesystem::path(scenario_dir) / p;
    spec.file = p.lexically_normal().string();
  } else {
    if (!start) t.fail("missing required key 'start' (latitude, longitude, height, heading)");
    spec.start = parse_start(*start);
    if (segs) spec.segments = parse_segments(*segs);
    if (wps) {
      spec.waypoints = parse_waypoints(*wps);
      if (!(spec.start.speed > 0.0))
        (*start).fail("a waypoint path needs start.speed above zero (a stop leaves the heading undefined)");
    }
  }
  // The description itself: planned, built or read now, so that nothing fails later.
  try {
    sim::validate_trajectory(spec, duration_s);
  } catch (const TrajectoryError& e) {
    if (e.where == "file" && file) file->fail(e.message);
    locate(t, e.where).fail(e.message);
  }
  return spec;
}

}  // namespace navmc::app
