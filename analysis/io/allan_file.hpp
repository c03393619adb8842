// The datasets of an IMU model fitted to a static log (`navmc allan --fit`):
//   /tau (M) [s], /cluster_size (M) int64,
//   /gyro/{adev, lower, upper, fit} (M x 3, rad/s) and /gyro/edf (M x 3),
//   /accel/{...} likewise (m/s^2), each with a `units` attribute; the fitted
//   parameters as attributes of /gyro and /accel (SI per axis, with
//   <name>_units attributes): noise, noise_se, gm_sigma, gm_sigma_se,
//   random_walk, random_walk_se, quantization, ramp, bias_instability,
//   min_adev, taus_inside, taus_used, correlation_time, correlation_time_log_se.
// The root attributes (version, log, dt, ...) are the command's.
#pragma once

#include "analysis/allan/imu_fit.hpp"
#include "analysis/io/h5.hpp"

namespace navmc::analysis::h5 {

void write_imu_fit(Group& root, const ImuAllanFit& fit);

}  // namespace navmc::analysis::h5
