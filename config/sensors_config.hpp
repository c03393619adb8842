// The scenario's `imu:` and `gnss:` blocks -> sim::ImuSpec, sim::GnssSpec.
// Engineering units in the file ("0.1 deg/h", "25 ug/sqrt(Hz)", "300 ppm",
// "1 mrad", "deg/h/g"), SI inside; a plain number is SI. Strict: unknown keys,
// wrong units, negative sigmas and out-of-range values throw ConfigError
// "file:line: key.path: message".
//
// imu:
//   rate: 100 Hz                      required; (0, 2 kHz]
//   preset: tactical                  accepted and ignored (the caller merges the preset file first)
//   accel: / gyro:                    each optional (absent = no error of that triad)
//     bias:             {sigma: v3, value: v3}   turn-on bias; accel m/s^2 (ug, mg), gyro rad/s (deg/h)
//     bias_instability: {sigma: v3, correlation_time: s}   first-order Gauss-Markov; T required when sigma > 0
//     random_walk: v3                 bias random walk root-PSD: accel m/s^2/sqrt(s) (e.g. ug/sqrt(h)),
//                                     gyro rad/s/sqrt(s) (e.g. deg/h/sqrt(h))
//     noise: v3                       white-noise root-PSD: VRW m/s/sqrt(s) (ug/sqrt(Hz), m/s/sqrt(h)),
//                                     ARW rad/sqrt(s) (deg/sqrt(h))
//     scale_factor:     {sigma: v3, value: v3}   dimensionless (ppm, %)
//     cross_coupling:   {sigma: s|m3, value: m3} off-diagonal part of M, dimensionless or an angle
//                                     (mrad, deg); the diagonal must be zero; a scalar sigma
//                                     applies to the six off-diagonal elements
//     quantization: v3                step of the output increment: accel m/s, gyro rad; or the
//                                     step of a rate output (m/s^2, rad/s), converted with the
//                                     IMU interval (step = value / rate)
//     range: v3                       max |specific force| (m/s^2, g) / |rate| (rad/s, deg/s); 0 = none
//   gyro.g_sensitivity: {sigma: s|m3, value: m3}  G_g, rows = gyros, rad/s per m/s^2 (deg/h/g)
// v3 = a value (broadcast to x, y, z) or a list of three; m3 = three rows of three (or nine values).
// Each {sigma, value} term: the trial's error is value + sigma .* n; either key may be omitted.
//
// gnss:
//   enabled: true                     false = no fixes (free inertial); other keys optional then
//   rate: 1 Hz                        required when enabled
//   position_noise: v3                white, NED 1-sigma [m]; required when enabled
//   velocity: true                    whether fixes carry velocity
//   velocity_noise: v3                NED 1-sigma [m/s]; required when enabled and velocity
//   lever_arm: [x, y, z]              IMU to antenna, body axes [m] (default 0)
//   correlated_position_error: {sigma: v3 (NED, m), correlation_time: s}
//   outages: [{start: s, duration: s}, ...]
#pragma once

#include "config/node.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/imu/imu_model.hpp"

namespace navmc::app {

sim::ImuSpec parse_imu(const Node& imu);
sim::GnssSpec parse_gnss(const Node& gnss, const std::string& scenario_dir = "");

/// Checks that need the rest of the scenario, reported at the gnss keys: the
/// GNSS rate at most the IMU rate and dividing it (integer IMU steps per fix),
/// every outage starting inside the run [0, duration), no two outages
/// overlapping. Does nothing when GNSS is disabled.
void validate_gnss(const sim::GnssSpec& spec, const Node& gnss, double imu_rate_hz, double duration_s);

}  // namespace navmc::app
