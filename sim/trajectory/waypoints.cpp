#include "sim/trajectory/waypoints.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"

namespace navmc::sim {

namespace {

using nav::wgs84::e2;
using nav::wgs84::R0;

struct Radii {
  double RN, RE, dRN, dRE;  // meridian / transverse radius plus height, and their derivatives in latitude
};
Radii radii(double L, double h) {
  const double s = std::sin(L), c = std::cos(L);
  const double D = 1.0 - e2 * s * s;
  const double sqD = std::sqrt(D);
  Radii r;
  r.RN = nav::meridian_radius(L) + h;
  r.RE = nav::transverse_radius(L) + h;
  r.dRN = 3.0 * R0 * (1.0 - e2) * e2 * s * c / (D * D * sqD);  // d/dL of R0 (1-e2) / D^1.5
  r.dRE = R0 * e2 * s * c / (D * sqD);                          // d/dL of R0 / D^0.5
  return r;
}

// Groves (2.111): geodetic rates of a NED velocity, and back.
Vector3d geodetic_rate(const Vector3d& p, const Vector3d& v_n) {
  const Radii r = radii(p.x(), p.z());
  return {v_n.x() / r.RN, v_n.y() / (r.RE * std::cos(p.x())), -v_n.z()};
}
Vector3d ned_velocity(const Vector3d& p, const Vector3d& pd) {
  const Radii r = radii(p.x(), p.z());
  return {r.RN * pd.x(), r.RE * std::cos(p.x()) * pd.y(), -pd.z()};
}
// d/dt of ned_velocity along the path.
Vector3d ned_acceleration(const Vector3d& p, const Vector3d& pd, const Vector3d& pdd) {
  const Radii r = radii(p.x(), p.z());
  const double cL = std::cos(p.x()), sL = std::sin(p.x());
  return {pdd.x() * r.RN + pd.x() * (r.dRN * pd.x() + pd.z()),
          pdd.y() * r.RE * cL + pd.y() * cL * (r.dRE * pd.x() + pd.z()) - pd.y() * r.RE * sL * pd.x(), -pdd.z()};
}
// Second geodetic derivatives that give the NED acceleration a_n.
Vector3d geodetic_second(const Vector3d& p, const Vector3d& pd, const Vector3d& a_n) {
  const Radii r = radii(p.x(), p.z());
  const double cL = std::cos(p.x()), sL = std::sin(p.x());
  return {(a_n.x() - pd.x() * (r.dRN * pd.x() + pd.z())) / r.RN,
          (a_n.y() - pd.y() * cL * (r.dRE * pd.x() + pd.z()) + pd.y() * r.RE * sL * pd.x()) / (r.RE * cL), -a_n.z()};
}

std::string wp_path(std::size_t knot) { return knot == 0 ? "start" : "waypoints[" + std::to_string(knot - 1) + "]"; }

}  // namespace

WaypointPath::WaypointPath(const StartSpec& start, const std::vector<Waypoint>& wps) {
  roll_ = start.roll;
  pitch_ = start.pitch;
  if (wps.empty()) throw TrajectoryError("waypoints", "no waypoints");
  if (!(start.speed > 0.0))
    throw TrajectoryError("start.speed", "a waypoint path needs a start speed above zero (a stop leaves the heading undefined)");
  const std::size_t n = wps.size() + 1;  // knots, the start first
  std::vector<Vector3d> P(n), r(n);
  std::vector<double> S(n);
  P[0] = Vector3d(start.latitude, start.longitude, start.height);
  S[0] = start.speed;
  for (std::size_t i = 1; i < n; ++i) {
    const Waypoint& w = wps[i - 1];
    if (!(w.speed > 0.0))
      throw TrajectoryError(wp_path(i), "waypoint speed must be above zero (a stop leaves the heading undefined)");
    if (!(std::abs(w.latitude) < 89.9 * nav::units::deg)) throw TrajectoryError(wp_path(i), "latitude beyond +-89.9 deg");
    P[i] = Vector3d(w.latitude, w.longitude, w.height);
    S[i] = w.speed;
  }
  for (std::size_t i = 0; i < n; ++i) r[i] = nav::geodetic_to_ecef({P[i].x(), P[i].y(), P[i].z()});
  // Keep longitudes continuous across +-180 deg.
  for (std::size_t i = 1; i < n; ++i) {
    while (P[i].y() - P[i - 1].y() > nav::units::pi) P[i].y() -= 2.0 * nav::units::pi;
    while (P[i].y() - P[i - 1].y() < -nav::units::pi) P[i].y() += 2.0 * nav::units::pi;
  }
  std::vector<double> T(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double d = (r[i + 1] - r[i]).norm();
    if (d < 1e-3) throw TrajectoryError(wp_path(i + 1), "waypoint coincides with the previous point");
    T[i] = 2.0 * d / (S[i] + S[i + 1]);
  }
  // NED velocity at each knot.
  auto chord_n = [&](std::size_t at, std::size_t from, std::size_t to) {
    return Vector3d(nav::C_e_n(P[at].x(), P[at].y()) * (r[to] - r[from])).normalized();
  };
  std::vector<Vector3d> V(n), G1(n), G2(n);
  V[0] = S[0] * Vector3d(std::cos(start.heading), std::sin(start.heading), 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vector3d sum = chord_n(i, i - 1, i) + chord_n(i, i, i + 1);
    if (sum.norm() < 1e-3) throw TrajectoryError(wp_path(i), "the path turns back on itself at this waypoint");
    V[i] = S[i] * sum.normalized();
  }
  V[n - 1] = S[n - 1] * chord_n(n - 1, n - 2, n - 1);
  for (std::size_t i = 0; i < n; ++i) G1[i] = geodetic_rate(P[i], V[i]);
  // Second derivatives: zero NED acceleration at both ends, central differences inside.
  G2[0] = geodetic_second(P[0], G1[0], Vector3d::Zero());
  G2[n - 1] = geodetic_second(P[n - 1], G1[n - 1], Vector3d::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i)
    G2[i] = geodetic_second(P[i], G1[i], (V[i + 1] - V[i - 1]) / (T[i - 1] + T[i]));
  // Quintic Hermite legs in s = (t - t0)/T.
  double t0 = 0.0;
  legs_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    Leg& g = legs_[i];
    g.t0 = t0;
    g.T = T[i];
    const Vector3d v0 = G1[i] * T[i], v1 = G1[i + 1] * T[i];
    const Vector3d a0 = G2[i] * (T[i] * T[i]), a1 = G2[i + 1] * (T[i] * T[i]);
    const Vector3d Pd = P[i + 1] - P[i] - v0 - 0.5 * a0, Vd = v1 - v0 - a0, Ad = a1 - a0;
    g.c[0] = P[i];
    g.c[1] = v0;
    g.c[2] = 0.5 * a0;
    g.c[3] = 10.0 * Pd - 4.0 * Vd + 0.5 * Ad;
    g.c[4] = -15.0 * Pd + 7.0 * Vd - Ad;
    g.c[5] = 6.0 * Pd - 3.0 * Vd + 0.5 * Ad;
    t0 += T[i];
  }
  v_end_n_ = V[n - 1];
}

KinematicSample WaypointPath::from_geodetic(const Vector3d& p, const Vector3d& pd, const Vector3d& pdd) const {
  KinematicSample out;
  const Vector3d v = ned_velocity(p, pd);
  const Vector3d a = ned_acceleration(p, pd, pdd);
  const double vh2 = v.x() * v.x() + v.y() * v.y();
  const double vh = std::sqrt(vh2);
  if (!(vh > 1e-9)) throw TrajectoryError("waypoints", "the horizontal speed vanishes on the waypoint path");
  const double chi = std::atan2(v.y(), v.x());
  const double gamma = std::atan2(-v.z(), vh);
  const double chi_dot = (v.x() * a.y() - v.y() * a.x()) / vh2;
  const double vh_dot = (v.x() * a.x() + v.y() * a.y()) / vh;
  const double gamma_dot = (vh * (-a.z()) + v.z() * vh_dot) / (vh2 + v.z() * v.z());
  attitude_and_rate(chi, chi_dot, gamma + pitch_, gamma_dot, roll_, 0.0, out.C_b_n, out.w_nb_b);
  out.v_eb_n = v;
  out.a_eb_n = a;
  return out;
}

KinematicSample WaypointPath::sample(double t) const {
  if (t >= end_time()) {
    // Constant NED velocity after the last waypoint.
    KinematicSample out;
    out.v_eb_n = v_end_n_;
    attitude_and_rate(std::atan2(v_end_n_.y(), v_end_n_.x()), 0.0,
                      std::atan2(-v_end_n_.z(), std::hypot(v_end_n_.x(), v_end_n_.y())) + pitch_, 0.0, roll_, 0.0,
                      out.C_b_n, out.w_nb_b);
    return out;
  }
  const auto it = std::upper_bound(legs_.begin(), legs_.end(), t, [](double x, const Leg& g) { return x < g.t0; });
  const Leg& g = it == legs_.begin() ? legs_.front() : *(it - 1);
  const double s = std::clamp((t - g.t0) / g.T, 0.0, 1.0);
  const Vector3d* c = g.c;
  const Vector3d p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
  const Vector3d ps = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
  const Vector3d pss = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
  return from_geodetic(p, ps / g.T, pss / (g.T * g.T));
}

void WaypointPath::check_horizontal_speed() const {
  const double step = 0.05;
  const auto n = static_cast<std::int64_t>(std::ceil(end_time() / step));
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = std::min(end_time(), static_cast<double>(k) * step);
    const auto it = std::upper_bound(legs_.begin(), legs_.end(), t, [](double x, const Leg& g) { return x < g.t0; });
    const std::size_t leg = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - legs_.begin()) - 1));
    const Leg& g = legs_[leg];
    const double s = std::clamp((t - g.t0) / g.T, 0.0, 1.0);
    const Vector3d* c = g.c;
    const Vector3d p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
    const Vector3d ps = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
    const Vector3d v = ned_velocity(p, ps / g.T);
    if (std::hypot(v.x(), v.y()) < 0.01)
      throw TrajectoryError("waypoints[" + std::to_string(leg) + "]",
                            "the smooth path nearly stops (horizontal speed below 0.01 m/s) on the leg to this waypoint; "
                            "space the waypoints further apart or raise their speeds");
  }
}

}  // namespace navmc::sim
