// The GNSS update of a trial's filter, shared by the trial (trial_impl.hpp)
// and the covariance analysis (covariance.cpp): the fix fused with the noise
// the filter believes, resolved in ECEF at the filter's own position.
#pragma once

#include <Eigen/Core>

#include "engine/beliefs.hpp"
#include "nav/core/earth.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "sim/gnss/gnss_model.hpp"

namespace navmc::engine {

template <int N>
nav::UpdateResult fuse_gnss_fix(nav::InsGnssFilter<N>& filter, const FilterBeliefs& beliefs,
                                const Eigen::Vector3d& r_ea_e, const Eigen::Vector3d& v_ea_e) {
  const nav::Geodetic ge = nav::ecef_to_geodetic(filter.solution().r_eb_e);
  const Eigen::Matrix3d C_e_n = nav::C_e_n(ge.latitude, ge.longitude);
  if (beliefs.fuse_velocity) {
    Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Zero();
    R.block<3, 3>(0, 0) = ned_to_ecef_covariance(C_e_n, beliefs.gnss_position_var_ned);
    R.block<3, 3>(3, 3) = ned_to_ecef_covariance(C_e_n, beliefs.gnss_velocity_var_ned);
    return filter.update_position_velocity(r_ea_e, v_ea_e, R);
  }
  return filter.update_position(r_ea_e, ned_to_ecef_covariance(C_e_n, beliefs.gnss_position_var_ned));
}

/// A receiver's own fix (gnss.solution: least_squares) fused with the
/// covariance the receiver reports with it (ECEF).
template <int N>
nav::UpdateResult fuse_receiver_fix(nav::InsGnssFilter<N>& filter, const FilterBeliefs& beliefs,
                                    const sim::GnssFix& fix) {
  if (beliefs.fuse_velocity) {
    Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Zero();
    R.block<3, 3>(0, 0) = fix.R_position_e;
    R.block<3, 3>(3, 3) = fix.R_velocity_e;
    return filter.update_position_velocity(fix.r_ea_e, fix.v_ea_e, R);
  }
  return filter.update_position(fix.r_ea_e, fix.R_position_e);
}

}  // namespace navmc::engine
