// Engineering display units of the scenario's quantities, shared by `navmc
// check`'s effective values (effective.cpp) and the model lint (lint.cpp):
// each quantity is printed as "<number> <unit>", a form the scenario loader
// reads back. SI inside; these factors exist only for display.
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <string>

namespace navmc::app::display {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;
inline constexpr double kG0 = 9.80665;  // the unit "g" of units.cpp [m/s^2]

// One quantity: SI value / unit factor, shortest round-trip-safe text.
inline std::string q(double si, double factor, const char* unit) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", si / factor);
  std::string s = buf;
  if (unit[0] != '\0') s += std::string(" ") + unit;
  return s;
}

inline std::string v3(const Eigen::Vector3d& v, double factor, const char* unit) {
  // Appended, not `"[" + q(...)`: GCC 12's -Wrestrict false positive on
  // operator+(const char*, std::string&&) (see tests/engine/test_engine.cpp).
  std::string s = "[";
  s += q(v(0), factor, unit) + ", " + q(v(1), factor, unit) + ", " + q(v(2), factor, unit) + "]";
  return s;
}

inline std::string m3(const Eigen::Matrix3d& m, double factor, const char* unit) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) {
    s += i ? ", [" : "[";
    for (int j = 0; j < 3; ++j) s += (j ? ", " : "") + q(m(i, j), factor, unit);
    s += "]";
  }
  return s + "]";
}

inline const char* yes(bool b) { return b ? "true" : "false"; }

// The display units of one triad.
struct TriadUnits {
  double bias;
  const char* bias_unit;
  double rw;
  const char* rw_unit;
  double noise;
  const char* noise_unit;
  double increment;
  const char* increment_unit;
  double range;
  const char* range_unit;
};

inline constexpr TriadUnits kAccelUnits{kG0 * 1e-6, "ug", kG0 * 1e-6 / 3600.0 * 60.0, "ug/sqrt(h)", kG0 * 1e-6, "ug/sqrt(Hz)",
                                 1.0, "m/s", kG0, "g"};
// Gyro: bias deg/h, rate random walk deg/h/sqrt(h), ARW deg/sqrt(h).
inline constexpr TriadUnits kGyroUnits{kDeg / 3600.0, "deg/h", kDeg / 3600.0 / 60.0, "deg/h/sqrt(h)", kDeg / 60.0, "deg/sqrt(h)",
                                kDeg, "deg", kDeg, "deg/s"};

}  // namespace navmc::app::display
