#include "sim/gnss/satellite_receiver.hpp"

#include "nav/gnss/geometry.hpp"

namespace navmc::sim {

SatelliteFixReceiver::SatelliteFixReceiver(const GnssSpec& truth, const RangingErrorSpec& believed, const Rng& noise)
    : lever_arm_b_(truth.lever_arm_b), pdop_mask_(truth.pdop_mask), believed_(believed), ranging_(truth.ranging, noise) {
  check_ranging_error_spec(believed);
}

const nav::RangingMeasurements& SatelliteFixReceiver::measure_ranges(
    double t, const nav::NavState& truth, const Vector3d& w_ib_b, const nav::SatelliteSet& sats,
    const std::array<double, nav::kMaxSatellites>& elevations) {
  ranging_.measure(t, antenna_position(truth, lever_arm_b_), antenna_velocity(truth, w_ib_b, lever_arm_b_), sats,
                   elevations, meas_);
  return meas_;
}

bool SatelliteFixReceiver::measure(double t, const nav::NavState& truth, const Vector3d& w_ib_b,
                                   const nav::SatelliteSet& sats,
                                   const std::array<double, nav::kMaxSatellites>& elevations, GnssFix& out) {
  (void)measure_ranges(t, truth, w_ib_b, sats, elevations);
  ranging_variances(believed_, sats.count, elevations, var_);
  if (sats.count < 4) return false;
  last_ = nav::least_squares_fix(sats, meas_, var_, guess_);
  if (!last_.converged) return false;
  if (!(nav::dop(last_.r_ea_e, sats).pdop <= pdop_mask_)) return false;
  guess_.r_ea_e = last_.r_ea_e;
  guess_.v_ea_e = last_.v_ea_e;
  guess_.clock_offset = last_.clock_offset;
  guess_.clock_drift = last_.clock_drift;
  out.time = t;
  out.r_ea_e = last_.r_ea_e;
  out.v_ea_e = last_.v_ea_e;
  out.R_position_e = last_.P_position_clock.topLeftCorner<3, 3>();
  out.R_velocity_e = last_.P_velocity_drift.topLeftCorner<3, 3>();
  out.has_velocity = true;
  return true;
}

}  // namespace navmc::sim
