// The sky of a run (issue 19): at every GNSS epoch of the scenario, the
// satellites of the constellation that the TRUE antenna sees (elevation mask,
// urban canyon), their elevation and azimuth, and the DOP of that geometry.
// Geometry does not depend on the trial, so it is computed once per run, on
// the truth, and shared read-only by every trial (TrialContext) and by the
// result file (/gnss, analysis/io/run_file.hpp).
//
// Epochs: GNSS epoch j = 1, 2, ... at IMU step k = j * steps_per_gnss (the
// trial's fix steps; step 0 is never fused), outages included (the geometry
// exists; the receiver is off there). Heading for the canyon: the truth's
// yaw, atan2(C_b_n(1,0), C_b_n(0,0)), Groves (2.23).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/scenario.hpp"
#include "nav/gnss/geometry.hpp"
#include "nav/gnss/satellite.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::engine {

struct GnssSky {
  std::vector<double> time;          // (M) epoch times [s]
  std::vector<std::int64_t> step;    // (M) IMU step of each epoch
  std::vector<int> first;            // (M + 1) epoch j's visible satellites are [first[j], first[j+1])
  std::vector<nav::SatelliteState> satellite;  // visible satellites, epoch after epoch
  std::vector<double> elevation, azimuth;      // of each visible satellite, at the true antenna [rad]
  std::vector<nav::Dop> dop;         // (M) DOP of the visible satellites (NaN below 4)
  std::vector<int> ids;              // every satellite of the constellation (sorted)

  bool empty() const { return time.empty(); }
  int epochs() const { return static_cast<int>(time.size()); }
  int visible_count(int j) const { return first[static_cast<std::size_t>(j) + 1] - first[static_cast<std::size_t>(j)]; }
  /// Epoch j's visible satellites and their elevations into fixed-size storage (no heap).
  void visible(int j, nav::SatelliteSet& out, std::array<double, nav::kMaxSatellites>& elevations) const;
  /// Smallest visible count and largest PDOP (NaN PDOPs, below 4 satellites,
  /// count as infinite) over the epochs outside the scenario's outages.
  int min_satellites(const sim::GnssSpec& g) const;
  double max_pdop(const sim::GnssSpec& g) const;
};

/// The sky of a scenario whose receiver uses satellites (gnss.uses_satellites());
/// empty otherwise.
GnssSky make_gnss_sky(const Scenario& s, const sim::Truth& truth);

}  // namespace navmc::engine
