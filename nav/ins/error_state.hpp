// The error state of the INS/GNSS filter: layout, sign conventions, and the
// one pair of functions that define the navigation-error sign for everyone
// (the filter's feedback AND the Monte-Carlo analysis).
//
// Conventions (docs/EQUATIONS.md "Error-state model", seed (16), Groves 14.2.3):
//
// * Layout of dx (ECEF, SI):
//     att  0..2   dpsi_eb_e   attitude error [rad]
//     vel  3..5   dv_eb_e     velocity error [m/s]
//     pos  6..8   dr_eb_e     position error [m]
//     ba   9..11  residual accelerometer bias [m/s^2]
//     bg  12..14  residual gyro bias [rad/s]
//   21 states add
//     sa  15..17  residual accelerometer scale factors, diag(M_a) [-]
//     sg  18..20  residual gyro scale factors, diag(M_g) [-]
//   33 states add
//     ma  21..26  residual accelerometer cross-couplings, off-diag(M_a) [-]
//     mg  27..32  residual gyro cross-couplings, off-diag(M_g) [-]
//   42 states add
//     gg  33..41  residual gyro g-sensitivity, G_g row-major [rad/s per m/s^2]
//   Cross-coupling order = off-diagonal elements of M row-major:
//   (0,1), (0,2), (1,0), (1,2), (2,0), (2,1)  (see offdiag_row / offdiag_col).
//   Gauss-Markov bias states (filter.bias_model: gauss_markov) come after the
//   estimated blocks: the bias is then b = b_c + b_gm, b_c a random constant
//   (+ the bias random walk) and b_gm a first-order Gauss-Markov process, one
//   state each per axis. The receiver clock states of tight coupling follow
//   (StateLayout::clk: offset [m], drift [m/s], Groves 14.2.7), then the
//   considered (Schmidt) blocks (StateLayout).
//   Clock errors are "estimated minus true" like the navigation errors:
//   dc = c^ - c, dd = d^ - d (offset c and drift d as range and range rate).
//
// * Navigation errors are "estimated minus true" (lecture slide "Pos, Vel,
//   Force and Angular Rate Errors"):
//     C_b_e_est = exp_so3(dpsi) * C_b_e_true   (= (I + [dpsi x]) C_true to first order)
//     v_est = v_true + dv,  r_est = r_true + dr.
//   nav_error() computes dx from (estimate, reference); remove_nav_error()
//   takes an error out of an estimate. remove_nav_error(est, nav_error(est, ref))
//   reproduces ref up to rounding.
//
// * Sensor-error states are RESIDUAL sensor errors: "true sensor error minus
//   the estimate already applied" (seed (12), (13)):
//     x_ba = b_a - b^_a,  x_sa = diag(M_a - M^_a),  x_ma = offdiag(M_a - M^_a)
//   (same for the gyro; x_gg = G_g - G^_g), where the sensors follow seed (4),
//   Groves (4.18), (4.19):
//     f~ = b_a + (I + M_a) f + w_a,   w~ = b_g + (I + M_g) w + G_g f + w_g.
//   The applied estimate is removed by inverting that model exactly
//   (correct_increment):  f^ = (I + M^_a)^-1 (f~ - b^_a)
//   (= f~ - b^_a - M^_a f~ to first order), and so the error of the corrected
//   specific force is, to first order in the residual,
//     df = f^ - f = (I + M^_a)^-1 (x_ba + dM_a f^) = A_a F_xa(f^) x_a,
//   "estimated minus true" like the navigation errors. That makes the velocity
//   error grow with +C^_b_e A_a F_xa dx_a (seed (16), F24) and the attitude
//   error with +C^_b_e A_g F_xg dx_g (F15). A = (I + M^)^-1 = I when no scale
//   factor / cross-coupling estimate has been applied.
//   Closed-loop feedback adds the residual to the applied estimate:
//   b^_a += x_ba, M^_a += (x_sa on the diagonal, x_ma off it).
#pragma once

#include <Eigen/Core>
#include <iterator>
#include <stdexcept>
#include <string>

#include "nav/ins/mechanization.hpp"

namespace navmc::nav {

/// Index of each block of the error state (see the header comment).
namespace ix {
constexpr int att = 0, vel = 3, pos = 6, ba = 9, bg = 12, sa = 15, sg = 18, ma = 21, mg = 27;
}  // namespace ix

/// Which sensor errors are estimated; each set includes the ones above it.
enum class StateSet {
  biases,           // 15 states
  scale_factors,    // 21 states: + scale factors
  cross_couplings,  // 33 states: + scale factors + cross-couplings
  g_sensitivity,    // 42 states: + scale factors + cross-couplings + gyro g-sensitivity G_g
};

/// The eq. (4) terms beyond the biases, as flags: what a state set estimates,
/// or what a Schmidt filter considers (FilterOptions::consider).
enum SensorTerms : unsigned {
  kNoTerms = 0,
  kScaleFactorTerms = 1,     // diag(M_a), diag(M_g): 3 + 3 states
  kCrossCouplingTerms = 2,   // offdiag(M_a), offdiag(M_g): 6 + 6 states
  kGSensitivityTerms = 4,    // G_g, row-major: 9 states
};

/// The terms a state set estimates.
constexpr unsigned estimated_terms(StateSet s) {
  switch (s) {
    case StateSet::biases:
      return kNoTerms;
    case StateSet::scale_factors:
      return kScaleFactorTerms;
    case StateSet::cross_couplings:
      return kScaleFactorTerms | kCrossCouplingTerms;
    case StateSet::g_sensitivity:
      break;
  }
  return kScaleFactorTerms | kCrossCouplingTerms | kGSensitivityTerms;
}

/// Where each block of the error state sits (-1: not in the state). The
/// navigation errors and the bias states come first (nav::ix), then the other
/// ESTIMATED blocks in the order scale factors, cross-couplings, G_g,
/// Gauss-Markov biases, then the CONSIDERED blocks (Schmidt 1966) in the order
/// scale factors, cross-couplings, G_g. So states [0, estimated) are updated
/// and fed back, states [estimated, size) only carry their covariance. The
/// plain state sets keep the offsets of nav::ix.
struct StateLayout {
  int size = 15;       // N [-]
  int estimated = 15;  // states below this index are estimated [-]
  int sa = -1, sg = -1;    // scale factors, accelerometer / gyro (3 each)
  int ma = -1, mg = -1;    // cross-couplings (6 each, offdiag order)
  int gg = -1;             // gyro g-sensitivity G_g (9, row-major)
  int gma = -1, gmg = -1;  // first-order Gauss-Markov biases beside the bias states (3 each)
  int clk = -1;            // receiver clock offset [m] at clk, drift [m/s] at clk + 1 (tight coupling)
  int veh = -1;            // land vehicle (nav/aiding/land_vehicle.hpp): odometer scale factor [-] at veh,
                           // mounting pitch, yaw [rad] (vehicle frame) at veh + 1, veh + 2
  constexpr int considered() const { return size - estimated; }
  constexpr bool operator==(const StateLayout&) const = default;
};

/// The layout of a filter that estimates `states` (+ 6 Gauss-Markov bias
/// states when gauss_markov, + 2 receiver clock states when clock, + 3
/// land-vehicle states when vehicle) and considers the terms `consider`
/// (terms the state set estimates are estimated, not considered).
constexpr StateLayout state_layout(StateSet states, bool gauss_markov = false, unsigned consider = kNoTerms,
                                   bool clock = false, bool vehicle = false) {
  StateLayout L;
  const unsigned est = estimated_terms(states);
  consider &= ~est;
  int n = 15;
  auto take = [&n](int count) {
    const int at = n;
    n += count;
    return at;
  };
  auto place = [&](unsigned terms) {
    if (terms & kScaleFactorTerms) {
      L.sa = take(3);
      L.sg = take(3);
    }
    if (terms & kCrossCouplingTerms) {
      L.ma = take(6);
      L.mg = take(6);
    }
    if (terms & kGSensitivityTerms) L.gg = take(9);
  };
  place(est);
  if (gauss_markov) {
    L.gma = take(3);
    L.gmg = take(3);
  }
  if (clock) L.clk = take(2);
  if (vehicle) L.veh = take(3);
  L.estimated = n;
  place(consider);
  L.size = n;
  return L;
}

/// Number of error states of a plain state set (no Gauss-Markov, no consider states).
constexpr int state_count(StateSet s) { return state_layout(s).size; }

/// The plain state set with N states (15, 21, 33 or 42: biases, + scale
/// factors, + cross-couplings, + G_g). Any other N is an error
/// (std::invalid_argument), never a layout of another size.
constexpr StateLayout standard_layout(int N) {
  if (N == 15) return state_layout(StateSet::biases);
  if (N == 21) return state_layout(StateSet::scale_factors);
  if (N == 33) return state_layout(StateSet::cross_couplings);
  if (N == 42) return state_layout(StateSet::g_sensitivity);
  throw std::invalid_argument("standard_layout: no plain state set has " + std::to_string(N) + " states");
}

/// State capacities. The filter and the model functions are templates on a
/// CAPACITY N (fixed-size Eigen storage, no heap), not on the layout's size:
/// a layout of n <= N states uses states [0, n) and leaves [n, N) as
/// padding, which the models keep exactly decoupled (zero rows and columns
/// of F, Q and H; P = I and x = 0 on the padding, so the gain's padding rows
/// are exactly zero). A layout of exactly N states computes what it always
/// did, bit for bit; a smaller one costs what its capacity costs. A new state
/// block therefore adds no compile unit until the largest capacity is
/// exceeded. THE list (cmake/StateSizes.cmake reads this line): each
/// capacity is one instantiation of the filter and one of the trial. 15, 48
/// and 51 are the plain 15-state filter, the shipped default (39 estimated +
/// 9 considered) and the default with the 3 land-vehicle states; 21 and 33
/// the scale-factor and cross-coupling filters (and the tight and vehicle
/// filters of 17, 18 and 23 states). The 36- to 45-state layouts run in 48:
/// a capacity of 42 cost 30 CPU-s of every build for no shipped scenario
/// (docs/PERFORMANCE.md, "Build time").
#define NAVMC_FOR_EACH_STATE_CAPACITY(X) X(15) X(21) X(33) X(48) X(51)
#define NAVMC_STATE_CAPACITY_ITEM(N) N,
inline constexpr int kStateCapacities[] = {NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_STATE_CAPACITY_ITEM)};
#undef NAVMC_STATE_CAPACITY_ITEM
inline constexpr int kMaxStateCapacity = kStateCapacities[std::size(kStateCapacities) - 1];

/// The smallest capacity that holds n states; 0 when none does (n above
/// kMaxStateCapacity, or n < 15).
constexpr int state_capacity(int n) {
  if (n < 15) return 0;
  for (const int c : kStateCapacities)
    if (n <= c) return c;
  return 0;
}

/// Throws std::invalid_argument unless the layout L fits a capacity of N
/// states (L.size <= N, every block inside): `what` names the caller. Every
/// nav function that takes a layout and a capacity checks it, so a wrong
/// layout is an error, never a write past fixed-size storage.
inline void require_fits(const StateLayout& L, int N, const char* what) {
  const int blocks[] = {L.sa + 3, L.sg + 3, L.ma + 6, L.mg + 6, L.gg + 9, L.gma + 3, L.gmg + 3, L.clk + 2, L.veh + 3};
  bool ok = L.size >= 15 && L.size <= N && L.estimated >= 15 && L.estimated <= L.size;
  for (const int end : blocks) ok = ok && end <= L.size;
  if (!ok)
    throw std::invalid_argument(std::string(what) + ": a layout of " + std::to_string(L.size) +
                                " states does not fit a capacity of " + std::to_string(N));
}

/// Row and column of the k-th cross-coupling element of M (row-major off-diagonal).
inline constexpr int offdiag_row[6] = {0, 0, 1, 1, 2, 2};
inline constexpr int offdiag_col[6] = {1, 2, 0, 2, 0, 1};

/// Navigation error: [dpsi_eb_e, dv_eb_e, dr_eb_e] (9 x 1).
using NavError = Eigen::Matrix<double, 9, 1>;

/// dx = estimate - reference: dpsi = log_so3(C_est C_ref^T), dv = v_est - v_ref,
/// dr = r_est - r_ref. The ONE definition of the navigation-error sign.
NavError nav_error(const NavState& estimate, const NavState& reference);

/// The reference state relative to which `estimate` has the error dx:
/// C = exp_so3(-dpsi) C_est, v = v_est - dv, r = r_est - dr. Closed-loop
/// feedback and open-loop output use it; inverse of nav_error.
NavState remove_nav_error(const NavState& estimate, const NavError& dx);

/// Estimate of the IMU errors of seed (4), Groves (4.18): bias [m/s^2, rad/s]
/// and M (diagonal = scale factor, off-diagonal = cross-coupling) [-].
struct ImuErrorEstimate {
  Vector3d b_a = Vector3d::Zero();     // accelerometer bias: turn-on (+ random walk) part [m/s^2]
  Vector3d b_g = Vector3d::Zero();     // gyro bias: turn-on (+ random walk) part [rad/s]
  Vector3d b_a_gm = Vector3d::Zero();  // accelerometer bias: Gauss-Markov part [m/s^2]
  Vector3d b_g_gm = Vector3d::Zero();  // gyro bias: Gauss-Markov part [rad/s]
  Matrix3d M_a = Matrix3d::Zero();     // accelerometer scale factor / cross-coupling [-]
  Matrix3d M_g = Matrix3d::Zero();     // gyro scale factor / cross-coupling [-]
  Matrix3d G_g = Matrix3d::Zero();     // gyro g-sensitivity [rad/s per m/s^2], rows = gyros
  Vector3d accel_bias() const { return b_a + b_a_gm; }  // total [m/s^2]
  Vector3d gyro_bias() const { return b_g + b_g_gm; }   // total [rad/s]
};

/// (I + M)^-1: the matrix that removes a scale-factor / cross-coupling
/// estimate. I + M is within a few percent of the identity (condition number
/// ~1), so the 3x3 cofactor inverse is exact to rounding; the matrix itself is
/// needed (it multiplies F_xa in F), which is why it is formed explicitly.
Matrix3d sensor_correction_matrix(const Matrix3d& M);

/// Corrected increments: dv^ = (I + M^_a)^-1 (dv~ - b^_a dt),
/// dtheta^ = (I + M^_g)^-1 (dtheta~ - b^_g dt - G^_g dv^): exact inverse of
/// seed (4) without the noise, for rates constant over the interval (b^ the
/// total bias estimate).
ImuIncrement correct_increment(const ImuIncrement& measured, const ImuErrorEstimate& estimate, double dt);

/// Same with precomputed total biases and A_a = (I + M^_a)^-1, A_g = (I + M^_g)^-1
/// (the filter's hot path); G_g: nullptr when no g-sensitivity is estimated.
ImuIncrement correct_increment(const ImuIncrement& measured, const Vector3d& b_a, const Vector3d& b_g,
                               const Matrix3d& A_a, const Matrix3d& A_g, double dt,
                               const Matrix3d* G_g = nullptr);

/// The applied estimate plus the ESTIMATED residual sensor states of x
/// (layout L): b += x_b, b_gm += x_gm, diag(M) += x_s, offdiag(M) += x_m,
/// G_g += x_gg. This is the closed-loop feedback of the sensor states and the
/// filter's total sensor estimate. Considered states are never added.
template <int N>
ImuErrorEstimate add_sensor_states(const ImuErrorEstimate& applied, const Eigen::Matrix<double, N, 1>& x,
                                   const StateLayout& L) {
  require_fits(L, N, "add_sensor_states");
  ImuErrorEstimate e = applied;
  auto estimated = [&L](int at) { return at >= 0 && at < L.estimated; };
  e.b_a += x.template segment<3>(ix::ba);
  e.b_g += x.template segment<3>(ix::bg);
  if (estimated(L.gma)) {
    e.b_a_gm += x.template segment<3>(L.gma);
    e.b_g_gm += x.template segment<3>(L.gmg);
  }
  if (estimated(L.sa)) {
    e.M_a.diagonal() += x.template segment<3>(L.sa);
    e.M_g.diagonal() += x.template segment<3>(L.sg);
  }
  if (estimated(L.ma)) {
    for (int k = 0; k < 6; ++k) {
      e.M_a(offdiag_row[k], offdiag_col[k]) += x(L.ma + k);
      e.M_g(offdiag_row[k], offdiag_col[k]) += x(L.mg + k);
    }
  }
  if (estimated(L.gg))
    for (int k = 0; k < 9; ++k) e.G_g(k / 3, k % 3) += x(L.gg + k);
  return e;
}

}  // namespace navmc::nav
