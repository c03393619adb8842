// The error groups of a run: what each trial records at each statistics
// epoch (estimated minus true, with the filter's variance), in the order the
// HDF5 layout (/errors/<name>), the consistency checks (`rms: <name>`) and the
// plots (analysis/plot/navmc_plot.py reads the names from the file) use them.
// One table, so that the trial, make_layout and the check parser cannot
// disagree on an index.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "nav/ins/error_state.hpp"

namespace navmc::engine {

/// Error groups, in state order (the first nine entries of nav::ix).
enum class ErrorGroup : int {
  position_ned,
  velocity_ned,
  attitude_ned,
  accel_bias,
  gyro_bias,
  accel_scale_factor,
  gyro_scale_factor,
  accel_cross_coupling,
  gyro_cross_coupling,
};
inline constexpr int kErrorGroupCount = 9;

/// What a group's numbers are, for unit parsing and axis names.
enum class GroupQuantity { length, velocity, angle, acceleration, angular_rate, dimensionless };
/// Its components: N/E/D (local level), x/y/z (body axes), or the six
/// off-diagonal elements xy..zy of a cross-coupling matrix.
enum class GroupAxes { ned, xyz, offdiagonal };

struct ErrorGroupInfo {
  ErrorGroup group;
  std::string_view name;        // dataset name, as in /errors/<name>
  std::string_view unit;        // SI unit written to the file
  GroupQuantity quantity;
  GroupAxes axes;
  int dim;                      // components
  nav::StateSet min_states;     // the smallest state set that estimates it
};

inline constexpr std::array<ErrorGroupInfo, kErrorGroupCount> kErrorGroups{{
    {ErrorGroup::position_ned, "position_ned", "m", GroupQuantity::length, GroupAxes::ned, 3, nav::StateSet::biases},
    {ErrorGroup::velocity_ned, "velocity_ned", "m/s", GroupQuantity::velocity, GroupAxes::ned, 3, nav::StateSet::biases},
    {ErrorGroup::attitude_ned, "attitude_ned", "rad", GroupQuantity::angle, GroupAxes::ned, 3, nav::StateSet::biases},
    {ErrorGroup::accel_bias, "accel_bias", "m/s^2", GroupQuantity::acceleration, GroupAxes::xyz, 3,
     nav::StateSet::biases},
    {ErrorGroup::gyro_bias, "gyro_bias", "rad/s", GroupQuantity::angular_rate, GroupAxes::xyz, 3,
     nav::StateSet::biases},
    {ErrorGroup::accel_scale_factor, "accel_scale_factor", "1", GroupQuantity::dimensionless, GroupAxes::xyz, 3,
     nav::StateSet::scale_factors},
    {ErrorGroup::gyro_scale_factor, "gyro_scale_factor", "1", GroupQuantity::dimensionless, GroupAxes::xyz, 3,
     nav::StateSet::scale_factors},
    {ErrorGroup::accel_cross_coupling, "accel_cross_coupling", "1", GroupQuantity::dimensionless,
     GroupAxes::offdiagonal, 6, nav::StateSet::cross_couplings},
    {ErrorGroup::gyro_cross_coupling, "gyro_cross_coupling", "1", GroupQuantity::dimensionless,
     GroupAxes::offdiagonal, 6, nav::StateSet::cross_couplings},
}};

constexpr const ErrorGroupInfo& info(ErrorGroup g) { return kErrorGroups[static_cast<std::size_t>(g)]; }
/// Index of the group in a run's statistics (the groups a run has are a prefix of the table).
constexpr int index(ErrorGroup g) { return static_cast<int>(g); }

/// The group of a name ("position_ned"), if any.
constexpr std::optional<ErrorGroup> find_error_group(std::string_view name) {
  for (const ErrorGroupInfo& g : kErrorGroups)
    if (g.name == name) return g.group;
  return std::nullopt;
}

/// True when a filter with these states estimates (hence records) the group.
constexpr bool recorded(ErrorGroup g, nav::StateSet states) {
  return nav::state_count(states) >= nav::state_count(info(g).min_states);
}

/// Component labels of a group's axes.
constexpr std::array<std::string_view, 6> axis_labels(GroupAxes a) {
  switch (a) {
    case GroupAxes::ned:
      return {"N", "E", "D", "", "", ""};
    case GroupAxes::xyz:
      return {"x", "y", "z", "", "", ""};
    case GroupAxes::offdiagonal:
      break;
  }
  return {"xy", "xz", "yx", "yz", "zx", "zy"};
}

/// The NEES blocks of a run, in order (/consistency/<name>).
enum class NeesBlock : int { position, velocity, attitude, full };
inline constexpr std::array<std::string_view, 4> kNeesBlockNames{"nees_position", "nees_velocity", "nees_attitude",
                                                                 "nees"};

}  // namespace navmc::engine
