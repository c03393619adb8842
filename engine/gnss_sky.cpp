#include "engine/gnss_sky.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nav/core/earth.hpp"
#include "sim/gnss/constellation.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/gnss/visibility.hpp"

namespace navmc::engine {

void GnssSky::visible(int j, nav::SatelliteSet& out, std::array<double, nav::kMaxSatellites>& elevations) const {
  const int a = first[static_cast<std::size_t>(j)], b = first[static_cast<std::size_t>(j) + 1];
  out.count = b - a;
  for (int i = a; i < b; ++i) {
    out.sat[static_cast<std::size_t>(i - a)] = satellite[static_cast<std::size_t>(i)];
    elevations[static_cast<std::size_t>(i - a)] = elevation[static_cast<std::size_t>(i)];
  }
}

int GnssSky::min_satellites(const sim::GnssSpec& g) const {
  int m = std::numeric_limits<int>::max();
  for (int j = 0; j < epochs(); ++j)
    if (!g.in_outage(time[static_cast<std::size_t>(j)])) m = std::min(m, visible_count(j));
  return m == std::numeric_limits<int>::max() ? 0 : m;
}

double GnssSky::max_pdop(const sim::GnssSpec& g) const {
  double m = 0.0;
  for (int j = 0; j < epochs(); ++j) {
    if (g.in_outage(time[static_cast<std::size_t>(j)])) continue;
    const double p = dop[static_cast<std::size_t>(j)].pdop;
    m = std::isfinite(p) ? std::max(m, p) : std::numeric_limits<double>::infinity();
  }
  return m;
}

GnssSky make_gnss_sky(const Scenario& s, const sim::Truth& truth) {
  GnssSky sky;
  if (!s.gnss.enabled || !s.gnss.uses_satellites()) return sky;
  const std::int64_t every = s.steps_per_gnss(), steps = s.imu_steps();
  nav::SatelliteSet all, seen;
  satellites_at(s.gnss.constellation, 0.0, all);
  for (int i = 0; i < all.count; ++i) sky.ids.push_back(all.sat[static_cast<std::size_t>(i)].id);
  std::sort(sky.ids.begin(), sky.ids.end());
  sky.first.push_back(0);
  for (std::int64_t k = every; k <= steps; k += every) {
    const double t = static_cast<double>(k) / s.imu.rate_hz;
    const nav::NavState T = truth.state(k);
    const Eigen::Vector3d r_ea_e = sim::antenna_position(T, s.gnss.lever_arm_b);
    const nav::Geodetic g = nav::ecef_to_geodetic(r_ea_e);
    const Eigen::Matrix3d C_b_n = nav::C_e_n(g.latitude, g.longitude) * T.C_b_e;
    const double heading = std::atan2(C_b_n(1, 0), C_b_n(0, 0));  // Groves (2.23)
    satellites_at(s.gnss.constellation, t, all);
    sim::visible_satellites(s.gnss.visibility, r_ea_e, heading, all, seen);
    sky.time.push_back(t);
    sky.step.push_back(k);
    for (int i = 0; i < seen.count; ++i) {
      const nav::SatelliteState& sat = seen.sat[static_cast<std::size_t>(i)];
      const nav::ElevationAzimuth ea = nav::elevation_azimuth(r_ea_e, sat.r_es_e);
      sky.satellite.push_back(sat);
      sky.elevation.push_back(ea.elevation);
      sky.azimuth.push_back(ea.azimuth);
    }
    sky.first.push_back(static_cast<int>(sky.satellite.size()));
    sky.dop.push_back(nav::dop(r_ea_e, seen));
  }
  return sky;
}

}  // namespace navmc::engine
