// The scenario's land-vehicle blocks (issue 20): `vehicle:` -> sim::VehicleSpec
// (the truth: how the IMU sits in the car, how well the car obeys its motion
// constraints, its odometer; sim/vehicle/vehicle_model.hpp) and
// `filter.aiding:` -> engine::AidingSpec (which aids the filter uses; engine/
// scenario.hpp). `filter.model.vehicle:` takes the keys of `vehicle:` and
// defaults to it (a matched filter), merged key by key like filter.model.gnss.
// Engineering units in the file, SI inside; a plain number is SI. Strict:
// unknown keys, wrong units and negative sigmas throw ConfigError
// "file:line: key.path: message".
//
// vehicle:                              optional; absent = no vehicle (no aiding possible)
//   mounting: {sigma: v3, value: v3}    roll, pitch, yaw of the IMU body in the vehicle frame
//                                       (x forward, y right, z down); angles (deg, mrad; plain = rad);
//                                       a trial draws value + sigma .* n; default 0
//   constraint_noise:                   NHC violation (slip, suspension), white 1-sigma per update
//     lateral: s                        m/s, >= 0 (default 0)
//     vertical: s                       m/s, >= 0 (default 0)
//   stationary_noise:                   at standstill, white 1-sigma per axis and update
//     velocity: s                       ZUPT, m/s, >= 0 (default 0)
//     angular_rate: s                   ZARU, rad/s (deg/s, deg/h), >= 0 (default 0)
//   odometer:                           optional; present = the vehicle has one
//     rate: 10 Hz                       required; at most the IMU rate and dividing it
//     lever_arm: [x, y, z]              IMU to the wheel's contact point, body axes [m] (default 0)
//     scale_factor: {sigma: s, value: s}  dimensionless (%, ppm); value > -1; default 0
//     noise: s                          white speed noise per output, m/s, >= 0 (default 0)
//     quantization: s                   distance per pulse, m, >= 0 (default 0: none)
// v3 = a value (broadcast to roll, pitch, yaw) or a list of three.
//
// filter:
//   aiding:                             optional; every aid off by default
//     odometer: bool                    odometer speed at vehicle.odometer.rate; needs vehicle.odometer
//     nonholonomic: bool                lateral and vertical vehicle velocity zero, at `rate`
//     zero_velocity: bool               ZUPT while stationary
//     zero_angular_rate: bool           ZARU while stationary
//     rate: 10 Hz                       NHC, and ZUPT / ZARU with scenario detection; when used, at
//                                       most the IMU rate and dividing it (default 10 Hz)
//     stationary:
//       detection: scenario | imu       the truth's static periods (default), or the IMU threshold
//                                       test of nav/aiding/stationarity.hpp with:
//       window: 1 s                     > 0; with imu detection at least 2 IMU intervals
//       accel_std: 0.05 m/s^2           > 0
//       gyro_rate: 0.01 rad/s           > the Earth rate (a car at rest sees it); e.g. 0.5 deg/s
// Rules checked by the loader (filter_config.cpp), each at the key it names:
// an enabled aid needs a `vehicle:` block; odometer and nonholonomic add the
// 3 vehicle states (FilterOptions::vehicle_states) and are not offered with
// filter.integration: tightly_coupled; filter.model.vehicle needs `vehicle:`,
// and its odometer needs vehicle.odometer at the same rate.
#pragma once

#include "config/node.hpp"
#include "engine/scenario.hpp"
#include "sim/vehicle/vehicle_model.hpp"

namespace navmc::app {

/// A `vehicle:` block (or filter.model.vehicle); present = true. The odometer
/// rate is checked against the IMU rate by the loader.
sim::VehicleSpec parse_vehicle(const Node& vehicle);

/// A `filter.aiding:` block. Checks what the block alone decides (types,
/// units, thresholds > 0, the detection word); the loader checks the rest.
engine::AidingSpec parse_aiding(const Node& aiding);

}  // namespace navmc::app
