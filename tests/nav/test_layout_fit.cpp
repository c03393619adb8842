// A layout that does not fit the capacity it is used with is an error
// (std::invalid_argument), never a write past fixed-size storage: every
// public nav function that takes a layout and a state capacity N is called
// with a layout too large for N (and the aid rows with a layout that lacks
// their block). The suite runs under ASan + UBSan in CI, so a function that
// wrote out of bounds before throwing would fail there too. (The issue that
// asked for this: error_dynamics<18> with the old defaulted 42-state layout
// smashed its stack; there is no default layout now, and 18 is not a
// capacity, so that call does not link.)
#include <gtest/gtest.h>

#include <stdexcept>

#include "nav/aiding/land_vehicle.hpp"
#include "nav/core/earth.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "nav/gnss/loosely_coupled.hpp"
#include "nav/gnss/tightly_coupled.hpp"
#include "nav/ins/error_model.hpp"
#include "nav/ins/error_state.hpp"

namespace navmc::nav {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The largest layout: 42 estimated + 6 Gauss-Markov + 3 vehicle states = 51.
const StateLayout kBig = state_layout(StateSet::g_sensitivity, true, kNoTerms, false, true);
const StateLayout kTight = state_layout(StateSet::cross_couplings, true, kNoTerms, true);  // 41

NavState level_state() {
  NavState s;
  s.r_eb_e = geodetic_to_ecef({0.7, 0.1, 100.0});
  s.C_b_e = C_e_n(0.7, 0.1).transpose();
  return s;
}

TEST(LayoutFit, ModelFunctionsRejectALayoutLargerThanTheirCapacity) {
  ASSERT_EQ(kBig.size, 51);
  const ImuNoiseModel imu;
  const LinearizationPoint p;
  const DynamicsAverages avg = averages_at(p);
  const Matrix3d I = Matrix3d::Identity();
  EXPECT_THROW(error_dynamics<15>(avg, imu, GravityGradient::full, kBig), std::invalid_argument);
  EXPECT_THROW(error_dynamics<33>(p, imu, GravityGradient::full, kBig), std::invalid_argument);
  EXPECT_THROW(error_dynamics_blocks<21>(avg, imu, GravityGradient::full, kBig), std::invalid_argument);
  EXPECT_THROW(noise_density<33>(I, I, I, imu, kBig), std::invalid_argument);
  EXPECT_THROW(noise_density_blocks<48>(I, I, I, imu, kBig), std::invalid_argument);
  // ... and take it in a capacity that holds it.
  EXPECT_NO_THROW(error_dynamics<51>(avg, imu, GravityGradient::full, kBig));
  EXPECT_NO_THROW(noise_density_blocks<51>(I, I, I, imu, kBig));
  const Eigen::Matrix<double, 15, 1> x15 = Eigen::Matrix<double, 15, 1>::Zero();
  EXPECT_THROW(add_sensor_states<15>(ImuErrorEstimate{}, x15, kBig), std::invalid_argument);
}

TEST(LayoutFit, MeasurementRowsRejectALayoutLargerThanTheirCapacity) {
  const NavState s = level_state();
  const Vector3d w = Vector3d::Zero(), f(0.0, 0.0, -9.8), l(0.1, 0.2, -0.3);
  const Matrix3d I = Matrix3d::Identity();
  EXPECT_THROW(position_velocity_measurement<15>(s, w, f, I, l, s.r_eb_e, s.v_eb_e,
                                                 Eigen::Matrix<double, 6, 6>::Identity(), kBig),
               std::invalid_argument);
  EXPECT_THROW(zero_angular_rate_measurement<21>(s, w, f, I, kBig, Vector3d::Zero(), 1e-6), std::invalid_argument);
  EXPECT_THROW(VehicleRows<33>(s, w, f, I, l, I, kBig), std::invalid_argument);
  EXPECT_THROW(TightlyCoupledRows<33>(s, w, f, I, l, kTight), std::invalid_argument);
  SatelliteState sat;
  sat.r_es_e = s.r_eb_e * 4.0;
  EXPECT_THROW(pseudorange_measurement<33>(s, w, f, I, l, 0.0, 0.0, sat, 2e7, 25.0, kTight), std::invalid_argument);
  EXPECT_THROW(range_rate_measurement<33>(s, w, f, I, l, 0.0, 0.0, sat, 0.0, 0.01, kTight), std::invalid_argument);
  // A layout that fits but lacks the block the rows need.
  const StateLayout loose = state_layout(StateSet::biases);
  EXPECT_THROW(VehicleRows<21>(s, w, f, I, l, I, loose), std::invalid_argument);
  EXPECT_THROW(TightlyCoupledRows<21>(s, w, f, I, l, loose), std::invalid_argument);
  EXPECT_NO_THROW(TightlyCoupledRows<48>(s, w, f, I, l, kTight));
}

TEST(LayoutFit, FilterRejectsAConfigLargerThanItsCapacityAndPadsASmallerOne) {
  FilterConfig cfg;
  cfg.states = StateSet::scale_factors;  // 21 states
  const NavState s = level_state();
  EXPECT_THROW(InsGnssFilter<15>(cfg, s, Eigen::Matrix<double, 15, 15>::Identity()), std::invalid_argument);
  // 21 states in capacity 33: P0's padding rows are ignored (here garbage), P = I there.
  Eigen::Matrix<double, 33, 33> P0 = 1e-4 * Eigen::Matrix<double, 33, 33>::Identity();
  P0.bottomRightCorner<12, 12>().setConstant(-7.0);
  P0.block<12, 21>(21, 0).setConstant(3.0);
  P0.block<21, 12>(0, 21).setConstant(3.0);
  InsGnssFilter<33> f(cfg, s, P0);
  EXPECT_EQ(f.layout().size, 21);
  const Eigen::Matrix<double, 33, 33>& P = f.P();
  EXPECT_TRUE(P.bottomRightCorner(12, 12).isIdentity(0.0));
  EXPECT_EQ(P.block(21, 0, 12, 21).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(P.block(0, 21, 21, 12).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(P.topLeftCorner(21, 21) == P0.topLeftCorner(21, 21));
}

TEST(LayoutFit, StandardLayoutIsOnlyThePlainStateSets) {
  EXPECT_EQ(standard_layout(15), state_layout(StateSet::biases));
  EXPECT_EQ(standard_layout(42), state_layout(StateSet::g_sensitivity));
  for (const int n : {0, 17, 18, 48, 51}) EXPECT_THROW(standard_layout(n), std::invalid_argument) << n;
}

}  // namespace
}  // namespace navmc::nav
