// The budget file of a covariance analysis (docs/COVARIANCE.md
// documents the layout) and its final budget table as CSV:
// what `navmc budget` writes, and each point of a covariance sweep.
#pragma once

#include <string>

#include "analysis/io/h5.hpp"
#include "engine/covariance.hpp"
#include "engine/scenario.hpp"

namespace navmc::app {

/// /time, /covariance/<q>/{true,filter,mean}, /covariance/expected_nees_*,
/// /budget/<q>/<source>, /outages and the root attributes, into `root`.
void write_budget_file(analysis::h5::Group& root, const engine::Scenario& s, const engine::CovarianceResult& r);

/// quantity,component,unit,source,variance,share_percent at the final epoch
/// (one row per source and a `total` row per component; position also horizontal).
std::string budget_csv(const engine::CovarianceResult& r);

}  // namespace navmc::app
