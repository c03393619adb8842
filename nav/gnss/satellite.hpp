// Satellites as a receiver sees them at one epoch: the plain types shared by
// the constellation (sim/gnss/constellation.hpp), the geometry and DOP
// (nav/gnss/geometry.hpp), the ranging model and least-squares fix
// (nav/gnss/ranging.hpp, nav/gnss/least_squares.hpp). Fixed capacity: no heap
// allocation per epoch. SI, ECEF (Groves 2nd ed. notation: s = satellite,
// a = antenna, e = ECEF).
#pragma once

#include <Eigen/Core>
#include <array>

namespace navmc::nav {

/// Capacity of every per-epoch satellite array (a YUMA almanac holds <= 32 GPS
/// satellites; the nominal constellation has 30).
inline constexpr int kMaxSatellites = 40;

/// One satellite at one time: position and velocity in ECEF.
struct SatelliteState {
  int id = 0;                                          // PRN (almanac) or 1..30 (nominal)
  Eigen::Vector3d r_es_e = Eigen::Vector3d::Zero();    // [m]
  Eigen::Vector3d v_es_e = Eigen::Vector3d::Zero();    // [m/s]
};

/// The satellites of one epoch (the first `count` entries are valid).
struct SatelliteSet {
  int count = 0;
  std::array<SatelliteState, kMaxSatellites> sat{};
};

}  // namespace navmc::nav
