// Reading a static IMU log (`navmc allan --fit LOG`) into analysis::ImuLog.
//
// The log: text, one sample per line, fields separated by commas (CSV) or by
// whitespace; '#' starts a comment (to the end of the line); empty lines are
// skipped. The first non-comment line is a header when any of its fields is
// not a number. Columns: time [s], gyro x, y, z, accelerometer x, y, z, as
// rates or, with `increments`, as increments over the interval ending at the
// time stamp; gyro_si and accel_si are the SI value of one unit of their
// columns (config/imu_fit_config.hpp reads the units). Which fields hold them:
//   columns "time,wx,wy,wz,fx,fy,fz"   seven header names, in that role order, or
//   columns "1,5,6,7,2,3,4"            seven field numbers (1 = first field);
// with no columns, a header is searched for the role names below (case and
// the characters " _-." ignored, a trailing unit in () or [] dropped), and a
// file without header is read as fields 1..7 in role order.
//   time: t, time, timestamp, sec, seconds
//   gyro x: gx, gyrox, gyrx, gyroscopex, wx, omegax, wibx, angvelx, dthetax, dangx   (y, z alike)
//   accel x: ax, accx, accelx, accelerometerx, fx, fibx, dvx, dvelx                 (y, z alike)
// The rate is 1 / the median time step; time stamps must increase strictly.
// Steps outside [0.5, 1.5] x the median (gaps, jitter) are counted and
// reported; the Allan deviation assumes uniform sampling. Rates become
// increments with the median step. Memory: 56 bytes per sample (time and six
// increments).
#pragma once

#include <string>

#include "analysis/allan/imu_fit.hpp"
#include "analysis/io/format_error.hpp"

namespace navmc::analysis::io {

/// How to read a log's columns.
struct ImuLogLayout {
  std::string columns;    // "" : the header's role names, else fields 1..7 (see above)
  double gyro_si = 1.0;   // SI value of one unit of the gyro columns (rad/s, or rad with increments)
  double accel_si = 1.0;  // the same of the accelerometer columns (m/s^2, or m/s)
  bool increments = false;
};

/// Reads a log. Throws FormatError "file:line: message" naming the first bad
/// line (or "--columns: ..." when the columns do not fit the file) on any
/// problem, and when the log has fewer than kImuFitMinSamples samples.
ImuLog read_imu_log(const std::string& path, const ImuLogLayout& layout);

}  // namespace navmc::analysis::io
