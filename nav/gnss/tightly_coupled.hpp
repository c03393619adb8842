// Tightly coupled GNSS measurement models: the pseudorange and the
// pseudo-range rate of one satellite (Groves 14.3.3; docs/EQUATIONS.md "Kalman
// filter"), predicted from the INS at the antenna (lever arm, Groves 14.3.1)
// and the filter's receiver clock estimate (nav/gnss/ranging.hpp: Sagnac-
// corrected range, range rate (8.44)).
//
// Innovations (measured minus predicted):
//   z_rho = rho~ - (rho(r^_ea) + c^),   z_rate = rate~ - (rate(r^_ea, v^_ea) + d^).
// Measurement rows, to first order in the error state of error_state.hpp
// (errors "estimated minus true", clock errors dc = c^ - c, dd = d^ - d):
// with H_r, H_v the rows of the loosely coupled antenna position and velocity
// (nav/gnss/loosely_coupled.hpp: z_r = r_ea - r^_ea = H_r dx, the same for v),
//   H_rho  = (d rho / d r_ea) H_r,                          column clk:   -1
//   H_rate = (d rate / d v_ea) H_v + (d rate / d r_ea) H_r,  column clk+1: -1
// since rho~ - rho^ = (d rho / d r_ea)(r_ea - r^_ea) + (c - c^).
// R is the variance of the one measurement. Header-only (instantiated where
// the filter is, per state capacity).
#pragma once

#include <Eigen/Core>

#include "nav/gnss/loosely_coupled.hpp"
#include "nav/gnss/ranging.hpp"
#include "nav/gnss/satellite.hpp"

namespace navmc::nav {

/// The rows of one epoch: the antenna position and velocity of the INS and
/// the loosely coupled rows H_r, H_v (which do not depend on the satellite),
/// computed once; pseudorange() and range_rate() then give each satellite's
/// measurement. w_ib_b, f_ib_b, A_g as for position_velocity_measurement; the
/// clock is the filter's estimate (offset [m], drift [m/s]); L.clk >= 0.
template <int N>
struct TightlyCoupledRows {
  TightlyCoupledRows(const NavState& ins, const Vector3d& w_ib_b, const Vector3d& f_ib_b, const Matrix3d& A_g,
                     const Vector3d& l_ba_b, const StateLayout& L)
      : r_ea(antenna_position(ins, l_ba_b)), v_ea(antenna_velocity(ins, w_ib_b, l_ba_b)), clk(L.clk) {
    if (L.clk < 0) throw std::invalid_argument("TightlyCoupledRows: the layout has no clock states");
    // z of the loose measurement is not used: the rows are.
    const LinearMeasurement<6, N> m = position_velocity_measurement<N>(ins, w_ib_b, f_ib_b, A_g, l_ba_b, r_ea, v_ea,
                                                                       Eigen::Matrix<double, 6, 6>::Zero(), L);
    H_pv = m.H;
  }
  /// Pseudorange rho~ [m] of `sat` with variance var [m^2].
  LinearMeasurement<1, N> pseudorange(const SatelliteState& sat, double clock_offset, double clock_drift, double rho,
                                      double var) const {
    const RangingPrediction p = predict_ranging(sat, r_ea, v_ea, clock_offset, clock_drift);
    LinearMeasurement<1, N> m;
    m.z(0) = rho - p.pseudorange;
    m.H.noalias() = p.d_rho_d_r * H_pv.template topRows<3>();
    m.H(0, clk) = -1.0;
    m.R(0, 0) = var;
    return m;
  }
  /// Pseudo-range rate [m/s] of `sat` with variance var [m^2/s^2].
  LinearMeasurement<1, N> range_rate(const SatelliteState& sat, double clock_offset, double clock_drift, double rate,
                                     double var) const {
    const RangingPrediction p = predict_ranging(sat, r_ea, v_ea, clock_offset, clock_drift);
    LinearMeasurement<1, N> m;
    m.z(0) = rate - p.pseudo_range_rate;
    m.H.noalias() = p.d_rate_d_v * H_pv.template bottomRows<3>();
    m.H.noalias() += p.d_rate_d_r * H_pv.template topRows<3>();
    m.H(0, clk + 1) = -1.0;
    m.R(0, 0) = var;
    return m;
  }

  Vector3d r_ea, v_ea;                // antenna position [m] and velocity [m/s] of the INS, ECEF
  Eigen::Matrix<double, 6, N> H_pv;  // H_r (rows 0..2) and H_v (rows 3..5)
  int clk;
};

/// One satellite's pseudorange measurement (TightlyCoupledRows for many).
template <int N>
LinearMeasurement<1, N> pseudorange_measurement(const NavState& ins, const Vector3d& w_ib_b, const Vector3d& f_ib_b,
                                                const Matrix3d& A_g, const Vector3d& l_ba_b, double clock_offset,
                                                double clock_drift, const SatelliteState& sat, double rho,
                                                double var, const StateLayout& L) {
  return TightlyCoupledRows<N>(ins, w_ib_b, f_ib_b, A_g, l_ba_b, L).pseudorange(sat, clock_offset, clock_drift, rho, var);
}

/// One satellite's pseudo-range-rate measurement.
template <int N>
LinearMeasurement<1, N> range_rate_measurement(const NavState& ins, const Vector3d& w_ib_b, const Vector3d& f_ib_b,
                                               const Matrix3d& A_g, const Vector3d& l_ba_b, double clock_offset,
                                               double clock_drift, const SatelliteState& sat, double rate,
                                               double var, const StateLayout& L) {
  return TightlyCoupledRows<N>(ins, w_ib_b, f_ib_b, A_g, l_ba_b, L).range_rate(sat, clock_offset, clock_drift, rate, var);
}

}  // namespace navmc::nav
