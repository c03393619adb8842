// Readers of the quantity forms the section parsers share (sensors_config.cpp,
// vehicle_config.cpp): a quantity of one of several dimensions, a value that
// must not be negative, and the `{sigma, value}` terms of per-trial draws
// (value + sigma n). Defined in sensors_config.cpp. Errors are ConfigError
// "file:line: key.path: message" through Node::fail.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "config/node.hpp"
#include "sim/imu/imu_model.hpp"

namespace navmc::app {

/// A scalar quantity whose unit may have any of `allowed` dimensions; a plain
/// number is SI of the first. *which = index of the matched dimension.
double quantity_any(const Node& n, const std::vector<Dim>& allowed, int* which);

/// A scalar quantity of dimension d that must be >= 0 (error "must be >= 0").
double nonneg_scalar(const Node& n, const Dim& d);

/// vector3 (a value broadcast, or a list of three) whose elements are >= 0
/// (error "<what> must be >= 0").
Eigen::Vector3d nonneg_vector(const Node& n, const Dim& d, const char* what);

/// {sigma: v3, value: v3}, either key optional (0); sigma >= 0.
sim::VectorTerm vector_term(const Node& n, const Dim& d);

/// {sigma: s, value: s} of scalars, either key optional (the outputs keep
/// their values then); sigma >= 0.
void scalar_term(const Node& n, const Dim& d, double& value, double& sigma);

}  // namespace navmc::app
