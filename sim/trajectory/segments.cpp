#include "sim/trajectory/segments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <type_traits>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"

namespace navmc::sim {

namespace {

using nav::units::deg;
constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr std::size_t kMaxPieces = 1'000'000;  // ~100 MB of plan

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string in_deg(double rad) { return num(rad / deg) + " deg"; }
std::string in_deg_s(double rad_s) { return num(rad_s / deg) + " deg/s"; }
std::string in_mps(double v) { return num(v) + " m/s"; }
std::string in_m(double v) { return num(v) + " m"; }
std::string in_s(double v) { return num(v) + " s"; }

/// x wrapped to [0, 2 pi).
double wrap_positive(double x) {
  double w = std::fmod(x, two_pi);
  if (w < 0.0) w += two_pi;
  if (w >= two_pi) w = 0.0;
  return w;
}
/// x wrapped to (-pi, pi].
double wrap_shortest(double x) {
  double w = wrap_positive(x);
  if (w > std::numbers::pi) w -= two_pi;
  return w;
}
/// Change from `from` to the angle `to` going in the direction of `sign`: [0, 2 pi) or (-2 pi, 0].
double directed_change(double from, double to, double sign) {
  const double d = wrap_positive(to - from);
  if (d < 1e-12 || two_pi - d < 1e-12) return 0.0;
  return sign > 0.0 ? d : d - two_pi;
}

/// Duration, transition and peak rate of a smooth pulse (kinematics.hpp).
struct Shape {
  double D, tau, peak;
};
// A change at a given peak rate (same sign, both nonzero): the rate reaches its
// peak when |change/rate| >= tau, otherwise the pulse is shortened to 2|change/rate|.
Shape by_rate(double change, double rate, double tau) {
  const double x = std::abs(change / rate);
  const double peak = std::copysign(std::abs(rate), change);
  if (x >= tau) return {x + tau, tau, peak};
  return {2.0 * x, x, peak};
}
// A change over a given duration.
Shape by_duration(double change, double D, double tau) {
  const double t = std::min(tau, 0.5 * D);
  return {D, t, change / (D - t)};
}
// A given peak rate held for a given duration.
Shape for_duration(double rate, double D, double tau) { return {D, std::min(tau, 0.5 * D), rate}; }
double change_of(const Shape& s) { return s.peak * (s.D - s.tau); }

int given(std::initializer_list<bool> flags) {
  int n = 0;
  for (bool f : flags) n += f ? 1 : 0;
  return n;
}

class Planner {
 public:
  Planner(const TrajectorySpec& spec, double horizon) : spec_(spec), horizon_(horizon) {
    st_.speed = spec.start.speed;
    st_.heading = spec.start.heading;
    st_.roll = spec.start.roll;
    st_.pitch = spec.start.pitch;
    st_.height = spec.start.height;
    const nav::Geodetic p{spec.start.latitude, spec.start.longitude, spec.start.height};
    plan_.g = nav::gravity_ecef(nav::geodetic_to_ecef(p)).norm();
  }

  SegmentPlan run() {
    if (!(spec_.transition > 0.0) || !std::isfinite(spec_.transition))
      throw TrajectoryError("transition", "the transition time must be above zero");
    if (spec_.start.speed < 0.0) throw TrajectoryError("start.speed", "speed below zero");
    list(spec_.segments, "", spec_.transition, "");
    plan_.end = st_;
    plan_.t_end = t_;
    return std::move(plan_);
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& rep, const std::string& msg) const {
    std::string m = msg;
    if (!rep.empty()) m += " (" + rep + ")";
    m += " [segment starts at t = " + in_s(t_) + "]";
    throw TrajectoryError(path, m);
  }

  void add(const std::string& path, const std::string& rep, Channel ch, const Shape& s, bool coordinated,
           const KinState& end) {
    if (s.D > 0.0) {
      if (plan_.pieces.size() >= kMaxPieces) {
        // Without a horizon (validation before the duration is known) a huge
        // repeat is only checked this far; with one it is an error.
        if (!std::isfinite(horizon_)) {
          stop_ = true;
          return;
        }
        fail(path, rep, "the segments expand to more than 1,000,000 pieces before the scenario ends");
      }
      Piece p;
      p.t0 = t_;
      p.duration = s.D;
      p.channel = ch;
      p.peak = s.peak;
      p.tau = s.tau;
      p.coordinated = coordinated;
      p.s0 = st_;
      plan_.pieces.push_back(p);
      t_ += s.D;
    }
    st_ = end;
  }

  void list(const std::vector<Segment>& segs, const std::string& prefix, double tau, const std::string& rep) {
    for (std::size_t i = 0; i < segs.size() && !stop_; ++i)
      one(segs[i], prefix + "segments[" + std::to_string(i) + "]", tau, rep);
  }

  void need_duration(const std::string& path, const std::string& rep, double D) const {
    if (!(D > 0.0) || !std::isfinite(D)) fail(path, rep, "duration must be above zero");
  }

  void one(const Segment& seg, const std::string& path, double tau_in, const std::string& rep) {
    if (t_ >= horizon_) {
      stop_ = true;
      return;
    }
    const double tau = seg.transition ? *seg.transition : tau_in;
    if (!(tau > 0.0) || !std::isfinite(tau)) fail(path, rep, "transition must be above zero");
    const double s = st_.speed;
    std::visit(
        [&](const auto& m) {
          using T = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<T, seg::Static>) {
            if (s > 1e-9) fail(path, rep, "static: the body is moving at " + in_mps(s) + "; decelerate to 0 m/s first");
            need_duration(path, rep, m.duration);
            KinState e = st_;
            e.speed = 0.0;
            st_.speed = 0.0;
            add(path, rep, Channel::hold, for_duration(0.0, m.duration, tau), false, e);
          } else if constexpr (std::is_same_v<T, seg::Cruise>) {
            if (given({m.duration.has_value(), m.distance.has_value()}) != 1)
              fail(path, rep, "cruise needs exactly one of duration or distance");
            double D = 0.0;
            if (m.distance) {
              if (!(*m.distance > 0.0)) fail(path, rep, "cruise distance must be above zero");
              if (!(s > 0.0)) fail(path, rep, "cruise: a distance of " + in_m(*m.distance) + " is never covered at speed 0 m/s");
              D = *m.distance / s;
            } else {
              D = *m.duration;
              need_duration(path, rep, D);
            }
            add(path, rep, Channel::hold, for_duration(0.0, D, tau), false, st_);
          } else if constexpr (std::is_same_v<T, seg::SpeedChange>) {
            speed_change(m, path, rep, tau);
          } else if constexpr (std::is_same_v<T, seg::Turn>) {
            turn(m, path, rep, tau);
          } else if constexpr (std::is_same_v<T, seg::VerticalChange>) {
            vertical(m, path, rep, tau);
          } else if constexpr (std::is_same_v<T, seg::Rotation>) {
            rotation(m, path, rep, tau);
          } else if constexpr (std::is_same_v<T, seg::Repeat>) {
            if (m.count < 1) fail(path, rep, "repeat count must be at least 1");
            if (m.segments.empty()) fail(path, rep, "repeat has no segments");
            for (std::int64_t r = 0; r < m.count && !stop_; ++r) {
              const std::string label = "repetition " + std::to_string(r + 1) + " of " + std::to_string(m.count);
              list(m.segments, path + ".repeat.", tau, rep.empty() ? label : rep + ", " + label);
            }
          }
        },
        seg.motion);
  }

  void speed_change(const seg::SpeedChange& m, const std::string& path, const std::string& rep, double tau) {
    const char* name = m.decelerate ? "decelerate" : "accelerate";
    const double sigma = m.decelerate ? -1.0 : 1.0;
    const double s = st_.speed;
    if (given({m.rate.has_value(), m.to_speed.has_value(), m.duration.has_value()}) != 2)
      fail(path, rep, std::string(name) + " needs exactly two of rate, to_speed, duration");
    if (m.rate && !(*m.rate > 0.0)) fail(path, rep, std::string(name) + ": rate must be above zero (the kind gives the sign)");
    if (m.to_speed && *m.to_speed < 0.0) fail(path, rep, std::string(name) + ": to_speed is below zero");
    if (m.duration) need_duration(path, rep, *m.duration);
    KinState e = st_;
    Shape sh{0.0, tau, 0.0};
    if (m.to_speed) {
      const double change = *m.to_speed - s;
      if (sigma * change < 0.0)
        fail(path, rep, std::string(name) + " to " + in_mps(*m.to_speed) + " from " + in_mps(s) + " can never be met (use " +
                            (m.decelerate ? "accelerate" : "decelerate") + ")");
      if (m.duration) {
        sh = change == 0.0 ? for_duration(0.0, *m.duration, tau) : by_duration(change, *m.duration, tau);
      } else if (change != 0.0) {
        sh = by_rate(change, sigma * *m.rate, tau);
      }
      e.speed = *m.to_speed;
    } else {
      sh = for_duration(sigma * *m.rate, *m.duration, tau);
      const double end = s + change_of(sh);
      if (end < -1e-9)
        fail(path, rep, "decelerating at " + num(*m.rate) + " m/s^2 for " + in_s(*m.duration) + " from " + in_mps(s) +
                            " takes the speed below zero (" + in_mps(end) + ")");
      e.speed = std::max(0.0, end);
    }
    add(path, rep, Channel::speed, sh, false, e);
  }

  void turn(const seg::Turn& m, const std::string& path, const std::string& rep, double tau) {
    const double s = st_.speed;
    if (m.rate && m.bank) fail(path, rep, "turn: give rate or bank, not both");
    bool coordinated = m.coordinated;
    std::optional<double> rate = m.rate;
    if (m.bank) {
      if (!(s > 0.0)) fail(path, rep, "turn: a banked (coordinated) turn needs a speed above zero");
      if (!(std::abs(*m.bank) < 85.0 * deg)) fail(path, rep, "turn: bank must be within +-85 deg");
      rate = plan_.g * std::tan(*m.bank) / s;  // coordinated turn: yaw rate = g tan(bank) / speed
      coordinated = true;
    }
    const int ends = given({m.to_heading.has_value(), m.angle.has_value(), m.duration.has_value()});
    if (m.duration) need_duration(path, rep, *m.duration);
    double change = 0.0;
    Shape sh{0.0, tau, 0.0};
    if (rate) {
      if (ends != 1) fail(path, rep, "turn with a rate or bank needs exactly one of to_heading, angle, duration");
      const double r = *rate;
      if (m.duration) {
        sh = for_duration(r, *m.duration, tau);
        change = change_of(sh);
      } else if (r == 0.0) {
        fail(path, rep, "turn: the yaw rate is zero, so the " + std::string(m.to_heading ? "heading" : "angle") +
                            " is never reached");
      } else if (m.to_heading) {
        change = directed_change(st_.heading, *m.to_heading, r);
        if (change != 0.0) sh = by_rate(change, r, tau);
      } else {
        change = *m.angle;
        if (change != 0.0 && change * r < 0.0)
          fail(path, rep, "turn: a yaw rate of " + in_deg_s(r) + " never turns by " + in_deg(change) + " (opposite signs)");
        if (change != 0.0) sh = by_rate(change, r, tau);
      }
    } else {
      if (!m.duration || given({m.to_heading.has_value(), m.angle.has_value()}) != 1)
        fail(path, rep, "turn needs rate or bank and one end condition, or a duration and one of to_heading, angle");
      change = m.angle ? *m.angle : wrap_shortest(*m.to_heading - st_.heading);
      sh = change == 0.0 ? for_duration(0.0, *m.duration, tau) : by_duration(change, *m.duration, tau);
    }
    if (coordinated && std::atan(s * std::abs(sh.peak) / plan_.g) > 85.0 * deg)
      fail(path, rep, "turn: a coordinated turn at " + in_deg_s(sh.peak) + " and " + in_mps(s) +
                          " would bank beyond 85 deg");
    KinState e = st_;
    e.heading = st_.heading + change;
    add(path, rep, Channel::heading, sh, coordinated, e);
  }

  void vertical(const seg::VerticalChange& m, const std::string& path, const std::string& rep, double tau) {
    const char* name = m.descend ? "descend" : "climb";
    const double sigma = m.descend ? -1.0 : 1.0;
    const double s = st_.speed;
    if (m.rate && m.pitch) fail(path, rep, std::string(name) + ": give rate or pitch, not both");
    if (!(s > 0.0)) fail(path, rep, std::string(name) + ": needs a speed above zero (the vertical speed is part of it)");
    std::optional<double> V;
    if (m.rate) {
      if (!(*m.rate > 0.0)) fail(path, rep, std::string(name) + ": rate must be above zero (the kind gives the sign)");
      V = *m.rate;
    }
    if (m.pitch) {
      if (!(*m.pitch > 0.0 && *m.pitch < 89.0 * deg))
        fail(path, rep, std::string(name) + ": pitch must be between 0 and 89 deg (the kind gives the sign)");
      V = s * std::sin(*m.pitch);
    }
    if (m.duration) need_duration(path, rep, *m.duration);
    if (m.by && !(*m.by > 0.0)) fail(path, rep, std::string(name) + ": by must be above zero (the kind gives the sign)");
    const int ends = given({m.to_height.has_value(), m.by.has_value(), m.duration.has_value()});
    double change = 0.0;
    Shape sh{0.0, tau, 0.0};
    auto target_change = [&]() {
      const double c = m.to_height ? *m.to_height - st_.height : sigma * *m.by;
      if (sigma * c < 0.0)
        fail(path, rep, std::string(name) + " to " + in_m(*m.to_height) + " from " + in_m(st_.height) +
                            " can never be met (use " + (m.descend ? "climb" : "descend") + ")");
      return c;
    };
    if (V) {
      if (ends != 1) fail(path, rep, std::string(name) + " with a rate or pitch needs exactly one of to_height, by, duration");
      if (m.duration) {
        sh = for_duration(sigma * *V, *m.duration, tau);
        change = change_of(sh);
      } else {
        change = target_change();
        if (std::abs(change) > 1e-9) sh = by_rate(change, sigma * *V, tau);
      }
    } else {
      if (!m.duration || given({m.to_height.has_value(), m.by.has_value()}) != 1)
        fail(path, rep, std::string(name) + " needs rate or pitch and one end condition, or a duration and one of to_height, by");
      change = target_change();
      sh = std::abs(change) > 1e-9 ? by_duration(change, *m.duration, tau) : for_duration(0.0, *m.duration, tau);
    }
    if (!(std::abs(sh.peak) < s))
      fail(path, rep, std::string(name) + ": the vertical speed " + in_mps(std::abs(sh.peak)) + " is not below the speed " +
                          in_mps(s));
    KinState e = st_;
    e.height = m.to_height ? *m.to_height : st_.height + change;
    add(path, rep, Channel::vertical, sh, false, e);
  }

  void rotation(const seg::Rotation& m, const std::string& path, const std::string& rep, double tau) {
    const bool roll = m.axis == seg::Rotation::Axis::roll;
    const std::string name = roll ? "roll" : "pitch";
    const double x = roll ? st_.roll : st_.pitch;
    const int ends = given({m.angle.has_value(), m.to.has_value(), m.duration.has_value()});
    if (m.duration) need_duration(path, rep, *m.duration);
    double change = 0.0;
    Shape sh{0.0, tau, 0.0};
    if (m.rate) {
      const double r = *m.rate;
      if (ends != 1) fail(path, rep, name + " with a rate needs exactly one of angle, to, duration");
      if (m.duration) {
        sh = for_duration(r, *m.duration, tau);
        change = change_of(sh);
      } else if (r == 0.0) {
        fail(path, rep, name + ": the rate is zero, so the " + (m.to ? "target angle" : "angle") + " is never reached");
      } else if (m.to) {
        change = directed_change(x, *m.to, r);
        if (change != 0.0) sh = by_rate(change, r, tau);
      } else {
        change = *m.angle;
        if (change != 0.0 && change * r < 0.0)
          fail(path, rep, name + ": a rate of " + in_deg_s(r) + " never rotates by " + in_deg(change) + " (opposite signs)");
        if (change != 0.0) sh = by_rate(change, r, tau);
      }
    } else {
      if (!m.duration || given({m.angle.has_value(), m.to.has_value()}) != 1)
        fail(path, rep, name + " needs a rate and one end condition, or a duration and one of angle, to");
      change = m.angle ? *m.angle : wrap_shortest(*m.to - x);
      sh = change == 0.0 ? for_duration(0.0, *m.duration, tau) : by_duration(change, *m.duration, tau);
    }
    KinState e = st_;
    (roll ? e.roll : e.pitch) = x + change;
    add(path, rep, roll ? Channel::roll : Channel::pitch, sh, false, e);
  }

  const TrajectorySpec& spec_;
  double horizon_;
  SegmentPlan plan_;
  KinState st_;
  double t_ = 0.0;
  bool stop_ = false;
};

}  // namespace

SegmentPlan plan_segments(const TrajectorySpec& spec, double horizon_s) { return Planner(spec, horizon_s).run(); }

SegmentSource::SegmentSource(SegmentPlan plan) : plan_(std::move(plan)) {}

KinematicSample SegmentSource::sample(double t) const {
  // The piece containing t (the last one starting at or before t).
  const auto& P = plan_.pieces;
  const auto it = std::upper_bound(P.begin(), P.end(), t, [](double x, const Piece& p) { return x < p.t0; });
  KinState st = plan_.end;
  double s_dot = 0.0, chi_dot = 0.0, chi_ddot = 0.0, v_up = 0.0, v_up_dot = 0.0, phi_dot = 0.0, alpha_dot = 0.0;
  bool coordinated = false;
  if (it != P.begin()) {
    const Piece& p = *(it - 1);
    const double u = t - p.t0;
    if (u < p.duration) {
      st = p.s0;
      const Pulse S = smooth_pulse(u, p.tau, p.duration);
      switch (p.channel) {
        case Channel::hold:
          break;
        case Channel::speed:
          st.speed = std::max(0.0, st.speed + p.peak * S.integral);
          s_dot = p.peak * S.value;
          break;
        case Channel::heading:
          st.heading += p.peak * S.integral;
          chi_dot = p.peak * S.value;
          chi_ddot = p.peak * S.slope;
          coordinated = p.coordinated;
          break;
        case Channel::vertical:
          v_up = p.peak * S.value;
          v_up_dot = p.peak * S.slope;
          break;
        case Channel::roll:
          st.roll += p.peak * S.integral;
          phi_dot = p.peak * S.value;
          break;
        case Channel::pitch:
          st.pitch += p.peak * S.integral;
          alpha_dot = p.peak * S.value;
          break;
      }
    }
  } else if (!P.empty()) {
    st = P.front().s0;  // t before the first piece (t < 0)
  }
  const double s = st.speed;
  // Flight-path angle from the vertical speed (speed is constant in climbs).
  double gamma = 0.0, gamma_dot = 0.0;
  if (v_up != 0.0 || v_up_dot != 0.0) {
    gamma = std::asin(v_up / s);
    gamma_dot = v_up_dot / (s * std::cos(gamma));
  }
  // Coordinated turn: bank = atan(speed * yaw rate / g), its rate by the chain rule.
  double phi = st.roll, phi_dot_total = phi_dot;
  if (coordinated) {
    const double k = s / plan_.g;
    phi += std::atan(k * chi_dot);
    phi_dot_total += k * chi_ddot / (1.0 + k * k * chi_dot * chi_dot);
  }
  KinematicSample out;
  // Euler attitude: yaw = heading, pitch = flight path + pitch offset, roll = roll + coordinated bank.
  attitude_and_rate(st.heading, chi_dot, gamma + st.pitch, gamma_dot + alpha_dot, phi, phi_dot_total, out.C_b_n,
                    out.w_nb_b);
  const double cg = std::cos(gamma), sg = std::sin(gamma), cc = std::cos(st.heading), sc = std::sin(st.heading);
  const Vector3d u(cg * cc, cg * sc, -sg);        // unit velocity direction, NED
  const Vector3d u_chi(-cg * sc, cg * cc, 0.0);   // d u / d chi
  const Vector3d u_gam(-sg * cc, -sg * sc, -cg);  // d u / d gamma
  out.v_eb_n = s * u;
  out.a_eb_n = s_dot * u + s * (chi_dot * u_chi + gamma_dot * u_gam);
  return out;
}

}  // namespace navmc::sim
