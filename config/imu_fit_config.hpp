// `navmc allan --fit LOG` at the edge of the configuration language: the
// units of the log's columns (--gyro-unit, --accel-unit) read with the
// scenario's unit parser, and the fitted model written back as an `imu:`
// block in navmc's keys and units, loaded with `include: FILE` in a scenario
// (include paths are relative to the including file). A scenario's own
// `imu:` keys override it; `imu: {preset: NAME}` beside the include takes the
// terms a static log cannot show (turn-on bias, scale factor, ...) from a
// preset. The log's format: analysis/io/imu_log.hpp; the fit:
// analysis/allan/imu_fit.hpp.
#pragma once

#include <string>

#include "analysis/allan/imu_fit.hpp"
#include "config/node.hpp"

namespace navmc::app {

using analysis::ImuAllanFit;
using analysis::ImuLog;

/// How to read a log (the reading options of `navmc allan --fit`).
struct LogFormat {
  std::string columns;     // "" : the header's role names, else fields 1..7
  std::string gyro_unit;   // "" : rad/s, or rad with increments
  std::string accel_unit;  // "" : m/s^2, or m/s with increments
  bool increments = false;
};

/// Reads a log (analysis::io::read_imu_log with the SI factors of the units).
/// Throws ConfigError "file:line: message" naming the first bad line (or
/// "--columns: ...", "--gyro-unit: ...") on any problem.
ImuLog read_imu_log(const std::string& path, const LogFormat& format);

/// The display units of one triad's fitted terms (as the presets write them).
struct FitUnits {
  const char* noise;
  Dim noise_dim;
  const char* sigma;
  Dim sigma_dim;
  const char* random_walk;
  Dim random_walk_dim;
  const char* quantization;
  Dim quantization_dim;
  const char* ramp;
  Dim ramp_dim;
};
inline constexpr FitUnits kGyroFitUnits{"deg/sqrt(h)", dims::angle_random_walk, "deg/h",  dims::angular_rate,
                             "deg/h/sqrt(h)", dims::rate_random_walk, "rad",  dims::angle,
                             "deg/h^2",     dims::angular_accel};
inline constexpr FitUnits kAccelFitUnits{"ug/sqrt(Hz)", dims::velocity_random_walk, "ug",  dims::acceleration,
                              "ug/sqrt(h)",  dims::accel_random_walk,    "m/s", dims::velocity,
                              "ug/h",        dims::jerk};

/// The SI value of one `unit` of dimension d (e.g. "deg/h").
double per_unit(const char* unit, const Dim& d);

/// "name a-b; c-d; e-f" for each term that dominates somewhere (tau [s], x; y; z), one line each after `prefix`.
std::string dominance_lines(const analysis::AllanFit& f, const std::string& prefix);

/// The `imu:` YAML block of a fit, preceded by `header` (comment lines, each
/// starting with '#'). Values in display units (deg/sqrt(h), deg/h, ug/sqrt(Hz), ...);
/// the rate ramp, IEEE B and the ADEV minimum as comments.
std::string fitted_imu_yaml(const ImuAllanFit& fit, const std::string& header);

}  // namespace navmc::app
