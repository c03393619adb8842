// GNSS constellations: where every satellite is, in ECEF, at scenario time t.
// Two kinds, one struct (Constellation) and one per-epoch function
// (satellites_at, no heap allocation).
//
// Nominal: Groves' 30-satellite constellation of circular orbits (Groves 2013,
// 2nd ed., chapter 8; the same model as his MATLAB function
// Satellite_positions_and_velocities). Radius r = 26,561,750 m, inclination
// i = 55 deg, six planes of five satellites. For satellite j = 1..30 at
// constellation time t_c = t + dt0:
//   w_is  = sqrt(mu / r^3)                                        (8.8)
//   u_j   = 2 pi (j - 1) / 30 + w_is t_c        argument of latitude
//   x = r cos u_j,  y = r sin u_j               orbital-plane position (8.14)
//   Omega_j = pi mod(j, 6) / 3 + dlambda0 - w_ie t_c   node longitude (8.16)
//   r_es_e = [x cos O - y cos i sin O,  x sin O + y cos i cos O,  y sin i]   (8.19)
// Velocity, the exact time derivative (8.25)-(8.26), with dO/dt = -w_ie:
//   x' = -r w_is sin u,  y' = r w_is cos u,
//   v_es_e = [x' cos O - y' cos i sin O + w_ie r_y,
//             x' sin O + y' cos i cos O - w_ie r_x,  y' sin i].
// dt0 (time_offset [s]) and dlambda0 (longitude_offset [rad]) default to 0.
//
// Almanac: a YUMA file (the GPS almanac format of navcen.uscg.gov), propagated
// with the Keplerian algorithm of IS-GPS-200 Table 20-IV without the
// ephemeris' harmonic corrections (an almanac has none):
//   A = sqrt(A)^2,  n = sqrt(mu / A^3),  M = M0 + n tk
//   M = E - e sin E            (Newton iteration until |dE| < 1e-13)
//   nu = atan2(sqrt(1 - e^2) sin E, cos E - e),  Phi = nu + omega
//   r = A (1 - e cos E),  x = r cos Phi,  y = r sin Phi
//   Omega = Omega0 + (Omegadot - w_ie) tk - w_ie toa,  i = i0
//   r_es_e as in (8.19) above.
// Velocity from the analytic derivatives:
//   E' = n / (1 - e cos E),  Phi' = sqrt(1 - e^2) E' / (1 - e cos E),
//   r' = A e sin E E',  x' = r' cos Phi - r Phi' sin Phi,
//   y' = r' sin Phi + r Phi' cos Phi,  Omega' = Omegadot - w_ie,
//   v_es_e = [x' cos O - y' cos i sin O - Omega' r_y,
//             x' sin O + y' cos i cos O + Omega' r_x,  y' sin i].
// Time: the scenario starts at the almanac's own epoch, the (week, toa) of its
// first healthy record, plus time_offset. Scenario time t is GPS time of week
// toa + t + time_offset of that week, and each satellite's tk is measured from
// its own (week, toa): tk = t + time_offset + (toa_0 - toa_j)
// + 604800 (week_0 - week_j), the week difference wrapped into [-512, 512)
// because YUMA weeks are often written modulo 1024. No +-302400 s wrap is
// applied: tk simply grows with t (an almanac is good for days, not months).
//
// YUMA parsing: blocks start with a line of asterisks ("******** Week 173
// almanac for PRN-01 ********") followed by the 13 lines "ID:", "Health:",
// "Eccentricity:", "Time of Applicability(s):", "Orbital Inclination(rad):",
// "Rate of Right Ascen(r/s):", "SQRT(A)  (m 1/2):", "Right Ascen at
// Week(rad):", "Argument of Perigee(rad):", "Mean Anom(rad):", "Af0(s):",
// "Af1(s/s):", "week:" (keys compared ignoring case and repeated blanks).
// Blank lines are ignored. Satellites with Health != 0 are skipped. Every
// error (unknown or repeated key, missing key, bad number, value out of range,
// text outside a block, duplicate healthy PRN, no healthy satellite, more than
// kMaxSatellites healthy ones) throws std::invalid_argument "FILE:LINE: ...".
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "nav/core/constants.hpp"
#include "nav/gnss/satellite.hpp"

namespace navmc::sim {

/// Groves' nominal constellation (see header comment).
namespace nominal_orbit {
inline constexpr int count = 30;                               // satellites, ids 1..30
inline constexpr int planes = 6;                               // orbital planes
inline constexpr double radius = 26561750.0;                   // [m]
inline constexpr double inclination = 55.0 * nav::units::deg;  // [rad]
}  // namespace nominal_orbit

inline constexpr double kSecondsPerWeek = 604800.0;  // [s]

/// One satellite of a YUMA almanac, as written in the file (SI).
struct AlmanacRecord {
  int prn = 0;                        // ID: PRN number
  int health = 0;                     // 0 = healthy
  double eccentricity = 0.0;          // e [-], 0 <= e < 1
  double toa = 0.0;                   // time of applicability, GPS time of week [s]
  double inclination = 0.0;           // i0 [rad]
  double right_ascension_rate = 0.0;  // Omegadot [rad/s]
  double sqrt_a = 0.0;                // square root of the semi-major axis [m^1/2]
  double right_ascension = 0.0;       // Omega0, node longitude at the start of the week [rad]
  double argument_of_perigee = 0.0;   // omega [rad]
  double mean_anomaly = 0.0;          // M0 at toa [rad]
  double af0 = 0.0;                   // clock bias [s]
  double af1 = 0.0;                   // clock drift [s/s]
  int week = 0;                       // GPS week of toa (as written, often modulo 1024)
};

/// A constellation of a scenario (plain struct, SI).
struct Constellation {
  enum class Kind { nominal, almanac };
  Kind kind = Kind::nominal;
  double time_offset = 0.0;            // [s] added to the scenario time (dt0; almanac: after its epoch)
  double longitude_offset = 0.0;       // [rad] nominal only: dlambda0 of (8.16)
  std::vector<AlmanacRecord> almanac;  // almanac only: the healthy records, in file order
};

/// Groves' nominal constellation with offsets dt0 [s] and dlambda0 [rad].
Constellation nominal_constellation(double time_offset = 0.0, double longitude_offset = 0.0);
/// Reads a YUMA almanac file (errors name "path:line").
Constellation read_yuma_almanac(const std::string& path, double time_offset = 0.0);
/// Parses YUMA text; `name` is the file name used in error messages.
Constellation parse_yuma_almanac(std::istream& in, const std::string& name, double time_offset = 0.0);

/// Positions and velocities of all satellites at scenario time t [s]
/// (out.count = 30 for nominal, the number of healthy records for almanac).
/// Throws std::invalid_argument for an almanac constellation that is empty or
/// larger than kMaxSatellites, or a record with e outside [0, 1).
void satellites_at(const Constellation& c, double t, nav::SatelliteSet& out);

/// Nominal satellite j (1..30) at constellation time t_c = t + dt0 [s] (see header comment).
nav::SatelliteState nominal_satellite(int j, double t_c, double longitude_offset);
/// Solution E of Kepler's equation M = E - e sin E (Newton, |dE| < 1e-13), 0 <= e < 1;
/// E is returned on the branch of M reduced to [-pi, pi].
double eccentric_anomaly(double mean_anomaly, double eccentricity);
/// Almanac satellite at tk [s] from its own (week, toa) (IS-GPS-200 Table 20-IV).
nav::SatelliteState almanac_satellite(const AlmanacRecord& a, double tk);

}  // namespace navmc::sim
