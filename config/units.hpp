// Unit strings at the edge: "0.1 deg/h", "25 ug/sqrt(Hz)", "300 ppm" -> SI.
// A plain number is SI. Angles are tracked as their own dimension so that
// "1 deg" is refused where a length is expected.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace navmc::app {

/// Dimension as exponents of metre, second and radian, stored doubled so
/// that square roots stay integral (sqrt(Hz) = s^-1/2 -> s2 = -1).
struct Dim {
  int m2 = 0, s2 = 0, rad2 = 0;
  friend bool operator==(const Dim&, const Dim&) = default;
};

namespace dims {
inline constexpr Dim none{0, 0, 0};
inline constexpr Dim length{2, 0, 0};                 // m
inline constexpr Dim time{0, 2, 0};                   // s
inline constexpr Dim frequency{0, -2, 0};             // Hz
inline constexpr Dim angle{0, 0, 2};                  // rad
inline constexpr Dim velocity{2, -2, 0};              // m/s
inline constexpr Dim acceleration{2, -4, 0};          // m/s^2
inline constexpr Dim jerk{2, -6, 0};                  // m/s^3
inline constexpr Dim angular_rate{0, -2, 2};          // rad/s
inline constexpr Dim angular_accel{0, -4, 2};         // rad/s^2
inline constexpr Dim angle_random_walk{0, -1, 2};     // rad/sqrt(s)   (gyro noise root-PSD)
inline constexpr Dim velocity_random_walk{2, -3, 0};  // m/s/sqrt(s)   (accel noise root-PSD)
inline constexpr Dim rate_random_walk{0, -3, 2};      // rad/s/sqrt(s) (gyro bias random walk)
inline constexpr Dim accel_random_walk{2, -5, 0};     // m/s^2/sqrt(s) (accel bias random walk)
inline constexpr Dim g_sensitivity{-2, 2, 2};         // rad/s per m/s^2
}  // namespace dims

/// Human-readable SI unit of a dimension ("m/s^2", "rad/sqrt(s)").
std::string si_unit(const Dim& d);

struct UnitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Quantity {
  double value = 0.0;  // SI
  Dim dim;
  bool had_unit = false;
};

/// Parses "<number> [unit expression]". Unit expression: products and
/// quotients of unit names, powers (^2, ^0.5) and sqrt(...), e.g.
/// "deg/sqrt(h)", "ug/sqrt(Hz)", "m/s/sqrt(h)", "deg/h/g", "mm/s^2".
/// Throws UnitError with a one-line reason on anything else (also NaN/inf).
Quantity parse_quantity(std::string_view text);

/// parse_quantity + dimension check; a plain number is taken as SI of `expected`.
/// Dimensionless values accept "ppm", "%", "ppb".
double parse_quantity_as(std::string_view text, const Dim& expected);

/// Formats an SI value with its SI unit, e.g. "1.2e-05 rad/s".
std::string format_si(double value, const Dim& d);

}  // namespace navmc::app
