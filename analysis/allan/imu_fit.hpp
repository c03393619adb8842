// An IMU error model fitted to a static log (`navmc allan --fit LOG`): the
// log in SI (analysis/io/imu_log.hpp reads it), its overlapping Allan
// deviation at octave taus and the fit of both triads (allan_fit.hpp).
// Eigen only; the log's file format is analysis/io's, its units and the
// fitted `imu:` block are config/'s (config/imu_fit_config.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/allan/allan_fit.hpp"

namespace navmc::analysis {

/// Samples a log needs for the fit: 6 octave taus, enough for the five terms.
inline constexpr std::int64_t kImuFitMinSamples = 64;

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

/// The Allan deviations of a log and the fits of both triads.
struct ImuAllanFit {
  double dt = 0.0;                         // [s]
  std::int64_t samples = 0;
  std::vector<double> tau;                 // octave taus [s]
  std::vector<std::int64_t> cluster_size;  // m
  Eigen::MatrixXd gyro_adev, accel_adev;   // M x 3 [rad/s], [m/s^2]
  AllanFit gyro, accel;
};

/// Overlapping ADEV at octave taus (AllanAccumulator) and fit_allan of each
/// triad (one correlation time per triad), each channel's mean removed first.
/// Needs >= kImuFitMinSamples samples; throws std::invalid_argument ("gyro
/// axis 0 ...") when a triad cannot be fitted.
ImuAllanFit fit_imu_log(const ImuLog& log, const AllanFitOptions& options = {});

}  // namespace navmc::analysis
