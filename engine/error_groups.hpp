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
  gyro_g_sensitivity,
  odometer_scale_factor,  // land vehicle (StateLayout::veh)
  mounting,               // land vehicle: mounting pitch and yaw, vehicle axes
};
inline constexpr int kErrorGroupCount = 12;
/// ErrorGroupInfo::term of the land-vehicle groups (recorded when the layout has vehicle states).
inline constexpr unsigned kVehicleGroupTerm = 1u << 8;

/// What a group's numbers are, for unit parsing and axis names.
enum class GroupQuantity { length, velocity, angle, acceleration, angular_rate, dimensionless, g_sensitivity };
/// Its components: N/E/D (local level), x/y/z (body axes), the six
/// off-diagonal elements xy..zy of a cross-coupling matrix, or the nine
/// elements xx..zz of a matrix, row-major.
enum class GroupAxes { ned, xyz, offdiagonal, matrix, odometer, pitch_yaw };

struct ErrorGroupInfo {
  ErrorGroup group;
  std::string_view name;        // dataset name, as in /errors/<name>
  std::string_view unit;        // SI unit written to the file
  GroupQuantity quantity;
  GroupAxes axes;
  int dim;                      // components
  unsigned term;                // the nav::SensorTerms it belongs to (kNoTerms: every filter has it)
};

inline constexpr std::array<ErrorGroupInfo, kErrorGroupCount> kErrorGroups{{
    {ErrorGroup::position_ned, "position_ned", "m", GroupQuantity::length, GroupAxes::ned, 3, nav::kNoTerms},
    {ErrorGroup::velocity_ned, "velocity_ned", "m/s", GroupQuantity::velocity, GroupAxes::ned, 3, nav::kNoTerms},
    {ErrorGroup::attitude_ned, "attitude_ned", "rad", GroupQuantity::angle, GroupAxes::ned, 3, nav::kNoTerms},
    {ErrorGroup::accel_bias, "accel_bias", "m/s^2", GroupQuantity::acceleration, GroupAxes::xyz, 3,
     nav::kNoTerms},
    {ErrorGroup::gyro_bias, "gyro_bias", "rad/s", GroupQuantity::angular_rate, GroupAxes::xyz, 3,
     nav::kNoTerms},
    {ErrorGroup::accel_scale_factor, "accel_scale_factor", "1", GroupQuantity::dimensionless, GroupAxes::xyz, 3,
     nav::kScaleFactorTerms},
    {ErrorGroup::gyro_scale_factor, "gyro_scale_factor", "1", GroupQuantity::dimensionless, GroupAxes::xyz, 3,
     nav::kScaleFactorTerms},
    {ErrorGroup::accel_cross_coupling, "accel_cross_coupling", "1", GroupQuantity::dimensionless,
     GroupAxes::offdiagonal, 6, nav::kCrossCouplingTerms},
    {ErrorGroup::gyro_cross_coupling, "gyro_cross_coupling", "1", GroupQuantity::dimensionless,
     GroupAxes::offdiagonal, 6, nav::kCrossCouplingTerms},
    {ErrorGroup::gyro_g_sensitivity, "gyro_g_sensitivity", "rad*s/m", GroupQuantity::g_sensitivity, GroupAxes::matrix, 9,
     nav::kGSensitivityTerms},
    {ErrorGroup::odometer_scale_factor, "odometer_scale_factor", "1", GroupQuantity::dimensionless,
     GroupAxes::odometer, 1, kVehicleGroupTerm},
    {ErrorGroup::mounting, "mounting", "rad", GroupQuantity::angle, GroupAxes::pitch_yaw, 2, kVehicleGroupTerm},
}};

constexpr const ErrorGroupInfo& info(ErrorGroup g) { return kErrorGroups[static_cast<std::size_t>(g)]; }

/// The group of a name ("position_ned"), if any.
constexpr std::optional<ErrorGroup> find_error_group(std::string_view name) {
  for (const ErrorGroupInfo& g : kErrorGroups)
    if (g.name == name) return g.group;
  return std::nullopt;
}

/// True when a filter of this layout has states for the group, estimated or
/// considered (and so records it).
constexpr bool recorded(ErrorGroup g, const nav::StateLayout& L) {
  switch (info(g).term) {
    case nav::kScaleFactorTerms:
      return L.sa >= 0;
    case nav::kCrossCouplingTerms:
      return L.ma >= 0;
    case nav::kGSensitivityTerms:
      return L.gg >= 0;
    case kVehicleGroupTerm:
      return L.veh >= 0;
    default:
      return true;
  }
}
/// The same for a plain state set.
constexpr bool recorded(ErrorGroup g, nav::StateSet states) { return recorded(g, nav::state_layout(states)); }

/// Component labels of a group's axes.
constexpr std::array<std::string_view, 9> axis_labels(GroupAxes a) {
  switch (a) {
    case GroupAxes::ned:
      return {"N", "E", "D", "", "", "", "", "", ""};
    case GroupAxes::xyz:
      return {"x", "y", "z", "", "", "", "", "", ""};
    case GroupAxes::offdiagonal:
      return {"xy", "xz", "yx", "yz", "zx", "zy", "", "", ""};
    case GroupAxes::odometer:
      return {"s", "", "", "", "", "", "", "", ""};
    case GroupAxes::pitch_yaw:
      return {"pitch", "yaw", "", "", "", "", "", "", ""};
    case GroupAxes::matrix:
      break;
  }
  return {"xx", "xy", "xz", "yx", "yy", "yz", "zx", "zy", "zz"};
}

/// The NEES blocks of a run, in order (/consistency/<name>).
enum class NeesBlock : int { position, velocity, attitude, full };
inline constexpr std::array<std::string_view, 4> kNeesBlockNames{"nees_position", "nees_velocity", "nees_attitude",
                                                                 "nees"};

}  // namespace navmc::engine
