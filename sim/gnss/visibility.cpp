#include "sim/gnss/visibility.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "nav/core/earth.hpp"
#include "nav/gnss/geometry.hpp"

namespace navmc::sim {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("VisibilitySpec: " + what);
}
}  // namespace

void check_visibility_spec(const VisibilitySpec& s) {
  require(std::isfinite(s.elevation_mask) && std::abs(s.elevation_mask) <= 0.5 * std::numbers::pi,
          "elevation_mask must be in [-90, 90] deg");
  if (!s.canyon) return;
  require(std::isfinite(s.street_width) && s.street_width > 0.0, "street_width must be > 0");
  require(std::isfinite(s.building_height) && s.building_height >= 0.0, "building_height must be >= 0");
}

bool visible(const VisibilitySpec& s, double elevation, double azimuth, double heading) {
  if (!(elevation >= s.elevation_mask)) return false;
  if (!s.canyon) return true;
  // Blocked when theta < atan(h / d), d = (w/2) / |sin(psi - psi_v)| (header comment).
  const double across = std::abs(std::sin(azimuth - heading));
  return 0.5 * s.street_width * std::sin(elevation) >= s.building_height * across * std::cos(elevation);
}

void visible_satellites(const VisibilitySpec& s, const Eigen::Vector3d& r_ea_e, double heading,
                        const nav::SatelliteSet& all, nav::SatelliteSet& out) {
  if (all.count < 0 || all.count > nav::kMaxSatellites)
    throw std::invalid_argument("visible_satellites: satellite count " + std::to_string(all.count) +
                                " outside 0.." + std::to_string(nav::kMaxSatellites));
  const nav::Geodetic g = nav::ecef_to_geodetic(r_ea_e);
  const Eigen::Matrix3d C_e_n = nav::C_e_n(g.latitude, g.longitude);
  const int n = all.count;
  int k = 0;
  for (int j = 0; j < n; ++j) {  // writes k <= j: safe when &out == &all
    const nav::SatelliteState& sat = all.sat[static_cast<std::size_t>(j)];
    const Eigen::Vector3d u_as_n = C_e_n * nav::line_of_sight(r_ea_e, sat.r_es_e);  // Groves (8.39)
    const nav::ElevationAzimuth ea = nav::elevation_azimuth_ned(u_as_n);
    if (visible(s, ea.elevation, ea.azimuth, heading)) {
      out.sat[static_cast<std::size_t>(k++)] = sat;
    }
  }
  out.count = k;
}

}  // namespace navmc::sim
