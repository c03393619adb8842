// WGS-84 and Earth-rotation constants, and named unit conversions to SI.
// Sources: docs/EQUATIONS.md "Frames and symbols"; Groves (2013) Table 2.1.
#pragma once

#include <numbers>

namespace navmc::nav {

namespace wgs84 {
inline constexpr double R0 = 6378137.0;                // equatorial radius [m]
inline constexpr double f = 1.0 / 298.257223563;       // flattening [-]
inline constexpr double e2 = f * (2.0 - f);            // first eccentricity squared [-]
inline constexpr double RP = R0 * (1.0 - f);           // polar radius [m]
inline constexpr double mu = 3.986004418e14;           // gravitational constant [m^3/s^2]
inline constexpr double J2 = 1.082627e-3;              // second zonal harmonic [-]
inline constexpr double omega_ie = 7.292115e-5;        // Earth rotation rate [rad/s]
inline constexpr double gamma_equator = 9.7803253359;  // Somigliana normal gravity, equator [m/s^2]
inline constexpr double gamma_pole = 9.8321849378;     // Somigliana normal gravity, poles [m/s^2]
}  // namespace wgs84

/// Named unit conversions: multiply a value in the named unit to get SI.
namespace units {
inline constexpr double pi = std::numbers::pi;
inline constexpr double deg = pi / 180.0;           // [rad]
inline constexpr double mrad = 1e-3;                // [rad]
inline constexpr double urad = 1e-6;                // [rad]
inline constexpr double arcmin = deg / 60.0;        // [rad]
inline constexpr double arcsec = deg / 3600.0;      // [rad]
inline constexpr double second = 1.0;               // [s]
inline constexpr double minute = 60.0;              // [s]
inline constexpr double hour = 3600.0;              // [s]
inline constexpr double g0 = 9.80665;               // standard gravity [m/s^2]
inline constexpr double mg = 1e-3 * g0;             // [m/s^2]
inline constexpr double ug = 1e-6 * g0;             // [m/s^2]
inline constexpr double ppm = 1e-6;                 // [-]
inline constexpr double deg_per_hour = deg / hour;  // [rad/s]
inline constexpr double deg_per_sqrt_hour = deg / 60.0;  // [rad/sqrt(s)] : deg/sqrt(h) = deg/sqrt(3600 s)
}  // namespace units

}  // namespace navmc::nav
