// The model lint: every error term that the scenario's truth (imu:, gnss:,
// initial_errors:) has but its filter neither estimates nor covers in its
// beliefs (filter.states, filter.bias_model, filter.model.*), one line each,
// naming the scenario key. `navmc check` and `navmc run` print them as
// warnings ("navmc: warning: <line>"); they never change the exit status.
// The lines say what differs and, where it is known, which way it biases the
// filter's covariance; the consistency gate (--check) measures the effect.
// `navmc check` puts first the line of the term the covariance analysis
// finds the largest cause of the filter's worst overconfidence
// (app::largest_cause).
#pragma once

#include <string>
#include <vector>

#include "config/scenario.hpp"

namespace navmc::app {

/// One line per mismatched term, "<key path>: <what differs>", in the order
/// imu.accel, imu.gyro, gnss, initial_errors. Empty for a matched filter.
std::vector<std::string> model_mismatches(const Scenario& s);

}  // namespace navmc::app
