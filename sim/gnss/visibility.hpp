// Which satellites the antenna sees: an elevation mask and, optionally, an
// urban canyon (a plain geometric model of signal blockage). Elevation and
// azimuth come from nav/gnss/geometry.hpp (Groves 8.39, 8.41, 8.57).
//
// Mask: a satellite is visible when its elevation theta >= elevation_mask.
//
// Urban canyon: two walls of height h parallel to the vehicle's heading psi_v,
// one on each side of a straight street of width w; the antenna is in the
// middle of the street at the walls' base (height 0). Along azimuth psi the
// horizontal distance to a wall is
//   d(psi) = (w / 2) / |sin(psi - psi_v)|
// (infinite along the street), and the wall top is seen at elevation
// atan(h / d). A satellite is blocked when
//   theta < atan(h / d(psi))  <=>  (w / 2) sin(theta) < h |sin(psi - psi_v)| cos(theta)
// (the right form is used: no division, exact along the street). So a
// satellite along the street is never blocked by the walls and one across it
// needs theta >= atan(2 h / w). The walls are infinitely long (no
// intersections) and reflect nothing (no multipath, no NLOS signals).
#pragma once

#include <Eigen/Core>

#include "nav/core/constants.hpp"
#include "nav/gnss/satellite.hpp"

namespace navmc::sim {

/// Visibility of a scenario (plain struct, SI).
struct VisibilitySpec {
  double elevation_mask = 10.0 * nav::units::deg;  // [rad], in [-pi/2, pi/2]
  bool canyon = false;                             // urban canyon on
  double street_width = 20.0;                      // w [m], > 0 (canyon only)
  double building_height = 20.0;                   // h [m], >= 0 (canyon only)
};

/// Checks a VisibilitySpec (finite mask in [-pi/2, pi/2]; with a canyon, w > 0
/// and h >= 0, both finite); throws std::invalid_argument.
void check_visibility_spec(const VisibilitySpec& spec);

/// True when a satellite at elevation and azimuth [rad] clears the mask and,
/// with a canyon, the walls along heading [rad] (see header comment).
bool visible(const VisibilitySpec& spec, double elevation, double azimuth, double heading);

/// Copies the satellites of `all` visible from the antenna at r_ea_e (ECEF)
/// with the vehicle heading [rad] into `out`, keeping their order. No heap
/// allocation; `out` may be `all`.
void visible_satellites(const VisibilitySpec& spec, const Eigen::Vector3d& r_ea_e, double heading,
                        const nav::SatelliteSet& all, nav::SatelliteSet& out);

}  // namespace navmc::sim
