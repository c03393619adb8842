// The scenario's `filter:` block -> engine::FilterSpec: the filter's
// structure, its land-vehicle aids and the models it believes in. Strict like
// every section: unknown keys, unknown words and settings that do not fit the
// rest of the scenario throw ConfigError "file:line: key.path: message".
//
// filter:
//   architecture: closed_loop | open_loop            (default closed_loop)
//   states: biases | scale_factors | cross_couplings | g_sensitivity   the estimated eq. (4) terms
//   consider: [scale_factors, cross_couplings, g_sensitivity]   terms kept as consider states
//                                                    (a list or one word; none estimated by `states`)
//   discretization: first_order | trapezoidal | van_loan   (van_loan up to 33 states)
//   gravity_gradient: full | radial
//   bias_model: random_walk | gauss_markov
//   integration: loosely_coupled | tightly_coupled   (tight: gnss.solution least_squares, no consider list)
//   covariance_interval: k                           IMU steps per covariance propagation, 1..1000
//   use_velocity: true                               fuse GNSS velocity as well as position
//   gate: {probability: p}                           chi-square innovation gate, 0 < p < 1
//   aiding: {...}                                    land-vehicle aids (vehicle_config.hpp); they need
//                                                    a vehicle: block, the odometer its vehicle.odometer
//   model: {imu, gnss, initial_errors, vehicle}      the filter's beliefs; the loader fills each from
//                                                    the truth's block first (a matched filter), the
//                                                    keys given here on top; the IMU rate (and the
//                                                    odometer's) must equal the truth's
// The words are those of filter_words.hpp.
#pragma once

#include "config/node.hpp"
#include "engine/scenario.hpp"

namespace navmc::app {

/// The filter of a scenario whose other sections (imu, gnss, vehicle, source
/// file) are already in `s`; `filter` is the block after the loader has given
/// it its models (scenario.cpp).
engine::FilterSpec parse_filter(const Node& filter, const engine::Scenario& s);

}  // namespace navmc::app
