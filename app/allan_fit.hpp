// `navmc allan --fit LOG`: an IMU error model fitted to a user's static log.
//
// The log: text, one sample per line, fields separated by commas (CSV) or by
// whitespace; '#' starts a comment (to the end of the line); empty lines are
// skipped. The first non-comment line is a header when any of its fields is
// not a number. Columns: time [s], gyro x, y, z, accelerometer x, y, z, as
// rates (--gyro-unit, default rad/s; --accel-unit, default m/s^2) or, with
// --increments, as increments over the interval ending at the time stamp
// (default units rad and m/s; e.g. "deg", "g*s"). Which fields hold them:
//   --columns time,wx,wy,wz,fx,fy,fz   seven header names, in that role order, or
//   --columns 1,5,6,7,2,3,4            seven field numbers (1 = first field);
// without --columns, a header is searched for the role names below (case and
// the characters " _-." ignored, a trailing unit in () or [] dropped), and a
// file without header is read as fields 1..7 in role order.
//   time: t, time, timestamp, sec, seconds
//   gyro x: gx, gyrox, gyrx, gyroscopex, wx, omegax, wibx, angvelx, dthetax, dangx   (y, z alike)
//   accel x: ax, accx, accelx, accelerometerx, fx, fibx, dvx, dvelx                 (y, z alike)
// The rate is 1 / the median time step; time stamps must increase strictly.
// Steps outside [0.5, 1.5] x the median (gaps, jitter) are counted and
// reported; the Allan deviation assumes uniform sampling. Rates become
// increments with the median step. Each channel's mean is removed before the
// Allan deviation (a constant does not change it; the cumulative sums stay small).
// Memory: 56 bytes per sample (time and six increments).
//
// Outputs (nothing is written on bad input):
//  * OUTPUT (default results/<log stem>-imu.yaml): an `imu:` block in navmc's
//    keys and units, loaded with `include: FILE` in a scenario (include
//    paths are relative to the including file). A scenario's own `imu:` keys
//    override it; `imu: {preset: NAME}` beside the include takes the terms a
//    static log cannot show (turn-on bias, scale factor, ...) from a preset.
//  * the same stem with .h5: /tau (M) [s], /cluster_size (M), /gyro/{adev,
//    lower, upper, fit, edf} and /accel/{...} (M x 3, SI, `units` attributes),
//    the fitted parameters as attributes of /gyro and /accel (SI, with
//    <name>_units attributes), the YAML text as the root attribute imu_yaml.
//  * a plot (analysis/plot/navmc_plot.py, <stem>_plots/allan_{gyro,accel}.png)
//    when Python 3 with h5py and matplotlib is found.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/allan/allan_fit.hpp"

namespace navmc::app {

struct AllanFitCommand {
  std::string log;         // the static log
  std::string output;      // "" : results/<log stem>-imu.yaml (the HDF5 beside it, .h5)
  std::string columns;     // "" : the header's role names, else fields 1..7
  std::string gyro_unit;   // "" : rad/s (rad with increments)
  std::string accel_unit;  // "" : m/s^2 (m/s with increments)
  bool increments = false; // values are increments over the interval, not rates
  bool force = false;      // overwrite existing outputs
  bool quiet = false;      // no table, no plot file list
  bool plot = true;        // false: skip the plot (--no-plot)
};

/// How to read a log (the reading part of AllanFitCommand).
struct LogFormat {
  std::string columns;     // as AllanFitCommand::columns
  std::string gyro_unit;   // "" : rad/s, or rad with increments
  std::string accel_unit;  // "" : m/s^2, or m/s with increments
  bool increments = false;
};

/// A static log in SI.
struct ImuLog {
  double dt = 0.0;                     // median time step [s]
  std::int64_t samples = 0;            // data lines
  std::vector<double> time;            // [s], one per sample
  std::vector<double> increments;      // samples x 6, row-major: dtheta x, y, z [rad], dv x, y, z [m/s]
  std::int64_t irregular_steps = 0;    // steps outside [0.5, 1.5] dt
  int first_irregular_line = 0;        // line of the first one (0: none)
  std::vector<std::string> columns;    // the seven fields used, as "name" or "#k"
};

/// Reads a log. Throws ConfigError "file:line: message" naming the first bad
/// line (or "--columns: ...", "--gyro-unit: ...") on any problem.
ImuLog read_imu_log(const std::string& path, const LogFormat& format);

/// The Allan deviations of a log and the fits of both triads.
struct ImuAllanFit {
  double dt = 0.0;                         // [s]
  std::int64_t samples = 0;
  std::vector<double> tau;                 // octave taus [s]
  std::vector<std::int64_t> cluster_size;  // m
  Eigen::MatrixXd gyro_adev, accel_adev;   // M x 3 [rad/s], [m/s^2]
  analysis::AllanFit gyro, accel;
};

/// Overlapping ADEV at octave taus (analysis::AllanAccumulator) and fit_allan
/// of each triad (one correlation time per triad). Needs >= 64 samples;
/// throws std::invalid_argument ("gyro axis 0 ...") when a triad cannot be fitted.
ImuAllanFit fit_imu_log(const ImuLog& log, const analysis::AllanFitOptions& options = {});

/// The `imu:` YAML block of a fit, preceded by `header` (comment lines, each
/// starting with '#'). Values in display units (deg/sqrt(h), deg/h, ug/sqrt(Hz), ...);
/// the rate ramp, IEEE B and the ADEV minimum as comments.
std::string fitted_imu_yaml(const ImuAllanFit& fit, const std::string& header);

/// The subcommand; exit status as in commands.hpp (0, 2 bad input, 3 runtime).
int cmd_allan_fit(const AllanFitCommand& c);

}  // namespace navmc::app
