// INS/GNSS error-state Kalman filter, loosely or tightly coupled, closed or
// open loop, templated on a state capacity (error_state.hpp), with 15, 21, 33 or 42 estimated states, optional Gauss-Markov
// bias states, receiver clock states (tight coupling), land-vehicle states
// and aids (odometer, NHC, ZUPT, ZARU: nav/aiding/land_vehicle.hpp), and
// optional Schmidt consider states (docs/EQUATIONS.md "Integration
// architectures", seed (16)-(29)).
//
// * State and sign conventions: nav/ins/error_state.hpp (errors "estimated
//   minus true", residual sensor states). Dynamics and discretization:
//   nav/ins/error_model.hpp. Measurement models: nav/gnss/loosely_coupled.hpp.
// * propagate(): the measured increment is corrected with the APPLIED sensor
//   estimate, mechanized (nav::mechanize), and the quantities F is linear in
//   are integrated (trapezoidal in the attitude). Every covariance_interval
//   steps (or on flush_covariance()) the block is discretized with the average
//   F over the block (the first Magnus term of the product of the per-step
//   transition matrices; exact for k = 1 up to the discretization method, and
//   correct to O((k dt)^2 [F_i, F_j]) otherwise), P <- Phi P Phi^T + Q, and in
//   open loop x <- Phi x. Gravity gradient and Qc are evaluated at the end of
//   the block.
// * Closed loop (seed (22)-(26)): after each accepted update the navigation
//   errors are removed from the INS (remove_nav_error), the residual sensor
//   states are added to the applied estimate, and x is reset to 0. P is not
//   transformed by the reset (its Jacobian is I to first order).
// * Open loop (seed (17)-(21)): the INS runs with the initial sensor estimate
//   only; x holds the estimated total error of that INS; solution() is the
//   INS with the estimated error removed. x is propagated only at block
//   boundaries: call flush_covariance() before solution() for exactness.
// * Gauss-Markov bias states: the applied Gauss-Markov part of the bias
//   estimate decays with the model's deterministic dynamics
//   (propagate_applied_estimate) at each block; Phi and Q of every sensor
//   state are exact (exp(-T / tau), sigma^2 (1 - exp(-2 T / tau))).
// * Consider states (FilterOptions::consider, Schmidt 1966): eq. (4) terms the
//   filter does not estimate but whose uncertainty it carries. They are
//   propagated like the others; the update zeroes their rows of the gain
//   (joseph_update), so their estimate stays zero and is never fed back.
// * No heap allocation and no virtual calls in propagate / update
//   (fixed-size Eigen storage owned by the filter).
#pragma once

#include <Eigen/Core>
#include <array>

#include "nav/filter/kalman.hpp"
#include "nav/gnss/least_squares.hpp"
#include "nav/gnss/satellite.hpp"
#include "nav/ins/error_model.hpp"
#include "nav/ins/error_state.hpp"
#include "nav/ins/mechanization.hpp"

namespace navmc::nav {

template <int M, int N>
struct LinearMeasurement;  // nav/gnss/loosely_coupled.hpp

/// How GNSS enters the filter (filter.integration).
enum class Integration {
  loosely_coupled,  // position/velocity fixes (update_position, update_position_velocity)
  tightly_coupled,  // pseudorange and range rate per satellite, + 2 clock states (Groves 14.3.3)
};

enum class Architecture {
  closed_loop,  // feedback to the INS and reset (seed 22-26)
  open_loop,    // INS uncorrected, output = INS - estimated error (seed 17-21)
};

/// The filter's structure and numerical choices (no beliefs): what a scenario's
/// `filter:` block sets besides its models. The defaults here are the exact
/// path (first-order Phi/Q per IMU step); a scenario's defaults are its own
/// (engine/scenario.hpp, kScenarioFilterOptions).
struct FilterOptions {
  Architecture architecture = Architecture::closed_loop;
  StateSet states = StateSet::biases;                           // estimated sensor errors
  BiasModel bias_model = BiasModel::random_walk;                // gauss_markov: + 6 Gauss-Markov bias states
  unsigned consider = kNoTerms;                                 // SensorTerms carried as consider states
  Discretization discretization = Discretization::first_order;  // Phi and Q of each covariance block
  GravityGradient gravity_gradient = GravityGradient::full;     // F23 model
  int covariance_interval = 1;  // propagate P every k IMU steps, F averaged over the block [-] (>= 1)
  Integration integration = Integration::loosely_coupled;       // tightly_coupled: + 2 clock states
  bool vehicle_states = false;  // + 3 land-vehicle states (odometer scale factor, mounting pitch and yaw)
};

/// The error-state layout of these options; its size must be the N of InsGnssFilter<N>.
inline StateLayout state_layout(const FilterOptions& o) {
  return state_layout(o.states, o.bias_model == BiasModel::gauss_markov, o.consider,
                      o.integration == Integration::tightly_coupled, o.vehicle_states);
}

/// The filter's configuration: its numerical choices and its beliefs. SI.
struct FilterConfig : FilterOptions {
  ImuNoiseModel imu;            // noise and sensor-error dynamics the filter believes
  Vector3d lever_arm_b = Vector3d::Zero();  // l_ba_b, IMU to GNSS antenna in body axes [m]
  double gate_threshold = 0.0;  // NIS threshold, 0 = off; the caller computes it from a chi-square quantile [-]
  // NIS threshold of one row of a land-vehicle aid (0 = off) [-]: the aids
  // update row by row (R diagonal), so each row is gated alone, chi-square with 1 dof.
  double aiding_gate_threshold = 0.0;
  // Tight coupling: the receiver clock model (Groves 14.2.7) and its initial estimate.
  double clock_phase_psd = 0.0;      // S_cphi, white noise on the offset [m^2/s]
  double clock_frequency_psd = 0.0;  // S_cf, white noise on the drift [m^2/s^3]
  double clock_offset = 0.0;         // initial estimate of the offset [m]
  double clock_drift = 0.0;          // initial estimate of the drift [m/s]
  // Land vehicle (vehicle_states, nav/aiding/land_vehicle.hpp): the wheel
  // point and the initial estimates of the vehicle states.
  Vector3d odometer_lever_arm_b = Vector3d::Zero();  // l_bw_b, IMU to the wheel's contact point, body axes [m]
  Matrix3d C_b_v = Matrix3d::Identity();             // initial mounting estimate, body to vehicle
  double odometer_scale_factor = 0.0;                // initial odometer scale-factor estimate [-]
};

/// Result of a GNSS update; the first `dim` entries of innovation and the
/// top-left dim x dim block of S are valid.
struct UpdateResult {
  bool accepted = false;  // false: gated out (nis > gate_threshold) or S not positive definite
  double nis = 0.0;       // v^T S^-1 v [-]
  int dim = 0;            // measurement dimension (3 or 6)
  Eigen::Matrix<double, 6, 1> innovation = Eigen::Matrix<double, 6, 1>::Zero();  // z - H x^- [m, m/s]
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();           // H P^- H^T + R
};

/// The INS DCM is orthonormalized (Groves 5.79) every this many IMU steps: the
/// attitude update is exact up to rounding (~1.7e-16 per step), so |C C^T - I|
/// stays below 3e-15 in between (tests/nav/test_mechanization.cpp), and 15 of
/// 16 steps save the correction's two 3 x 3 products.
inline constexpr int kOrthonormalizeInterval = 16;

template <int N>
class InsGnssFilter {
 public:
  using StateVector = Eigen::Matrix<double, N, 1>;
  using Covariance = Eigen::Matrix<double, N, N>;

  /// N is the filter's CAPACITY (nav::kStateCapacities): the layout of
  /// config (state_layout) has n <= N states, and states [n, N) are padding
  /// (P0's padding rows and columns are ignored: P = I there, x = 0, exactly
  /// decoupled from the rest; P() and x() are N-sized, their first n entries
  /// are the filter's). Throws std::invalid_argument if the layout has more
  /// than N states, a consider term is also estimated, covariance_interval
  /// < 1, van_loan is asked for more than 33 states, the noise model is
  /// invalid, or P0 is not finite, symmetric and positive definite.
  InsGnssFilter(const FilterConfig& config, const NavState& initial_ins, const Covariance& P0,
                const ImuErrorEstimate& initial_sensor_estimate = ImuErrorEstimate{});

  /// One IMU interval: raw measured increments over dt [s] (dt > 0).
  void propagate(const ImuIncrement& measured, double dt);
  /// Propagates P (and x in open loop) over the partial block now.
  void flush_covariance();

  /// GNSS antenna position r_ea_e [m] with covariance R_e [m^2] (ECEF).
  UpdateResult update_position(const Vector3d& r_ea_e, const Matrix3d& R_e);
  /// GNSS antenna position [m] and velocity [m/s] with 6 x 6 covariance (ECEF).
  UpdateResult update_position_velocity(const Vector3d& r_ea_e, const Vector3d& v_ea_e,
                                        const Eigen::Matrix<double, 6, 6>& R_e);

  /// Tight coupling (layout().clk >= 0), one GNSS epoch: the pseudorange and
  /// then the pseudo-range rate of each satellite of `sats`
  /// (nav/gnss/tightly_coupled.hpp) with the variances `var`, as sequential
  /// scalar updates, each with its own gate (dim 1), all linearized at the
  /// state of the epoch (the innovation of each is z - H x with the x of the
  /// updates before it); closed loop feeds back and resets once, after the
  /// last. Returns the count of scalar updates, of accepted ones, and the sum
  /// of their NIS (independent innovations: chi-square with `measurements`
  /// dof for a consistent filter).
  struct RangingUpdate {
    int measurements = 0;
    int accepted = 0;
    double nis = 0.0;
  };
  RangingUpdate update_ranging(const SatelliteSet& sats, const RangingMeasurements& z, const RangingVariances& var);
  /// The receiver clock estimate (tight coupling): offset [m] and drift [m/s]
  /// of the applied estimate, minus the estimated error in open loop.
  double clock_offset() const { return layout_.clk >= 0 ? clock_offset_ - x_(layout_.clk) : 0.0; }
  double clock_drift() const { return layout_.clk >= 0 ? clock_drift_ - x_(layout_.clk + 1) : 0.0; }

  /// Land vehicle (layout().veh >= 0 for the odometer and the NHC;
  /// nav/aiding/land_vehicle.hpp). Odometer speed [m/s] at the wheel point,
  /// with variance var [m^2/s^2].
  UpdateResult update_odometer(double speed, double var);
  /// Non-holonomic constraint: the wheel point's lateral and vertical
  /// velocity in vehicle axes is z [m/s] (zero for a real vehicle), with covariance R.
  UpdateResult update_nonholonomic(const Eigen::Vector2d& z, const Eigen::Matrix2d& R);
  /// ZUPT: the IMU's velocity is z_v [m/s, ECEF] (zero at rest), variance var per axis.
  /// Needs no vehicle states.
  UpdateResult update_zero_velocity(const Vector3d& z_v, double var);
  /// ZARU: the Earth-referenced rate of the last IMU interval is z_w [rad/s]
  /// (zero at rest), variance var per axis; the filter adds the gyro white
  /// noise it believes over that interval (S_g / dt). Needs no vehicle states.
  UpdateResult update_zero_angular_rate(const Vector3d& z_w, double var);
  /// The vehicle-state estimates (applied plus, in open loop, the residual of x).
  double odometer_scale_factor() const {
    return layout_.veh >= 0 ? odometer_scale_factor_ + x_(layout_.veh) : odometer_scale_factor_;
  }
  Matrix3d mounting_estimate() const;  // C^_b_v

  /// The mechanized INS state (corrected after each update in closed loop).
  const NavState& ins() const { return ins_; }
  /// Best estimate: the INS in closed loop; the INS minus the estimated error in open loop.
  NavState solution() const;
  const StateVector& x() const { return x_; }
  const Covariance& P() const { return P_; }
  /// Applied estimate plus the residual sensor states of x.
  ImuErrorEstimate sensor_estimate() const { return add_sensor_states<N>(applied_, x_, layout_); }
  const StateLayout& layout() const { return layout_; }
  /// The estimate that corrects the increments before mechanization.
  const ImuErrorEstimate& applied_sensor_estimate() const { return applied_; }
  /// Corrected angular rate w^_ib_b of the last IMU interval [rad/s].
  const Vector3d& corrected_angular_rate() const { return w_ib_b_; }
  int rejected_updates() const { return rejected_updates_; }
  /// The gain K and measurement matrix H of the last update (accepted or
  /// not): the first last_update_dim() columns of K and rows of H are valid
  /// (consider rows of K are zero). For covariance analysis (engine/covariance.hpp).
  const Eigen::Matrix<double, N, 6>& last_gain() const { return K_; }
  const Eigen::Matrix<double, 6, N>& last_measurement_matrix() const { return H_; }
  int last_update_dim() const { return last_dim_; }
  /// Observer of the scalar rows (the land-vehicle aids, the pseudoranges and
  /// range rates of tight coupling): called once per row, in order, after
  /// that row's update, with the gain it applied (zero when gated out or
  /// when S was not positive), the row of H and its variance r. Row i's gain
  /// is computed with the covariance the rows before it left, so applying
  /// the rows one by one to a linear error model reproduces the filter's
  /// sequential update. A plain function and a context (no virtual call);
  /// off (row == nullptr) by default. For covariance analysis (engine/covariance.cpp).
  struct RowObserver {
    void (*row)(void* context, const StateVector& K, const Eigen::Matrix<double, 1, N>& h, double r,
                bool accepted) = nullptr;
    void* context = nullptr;
  };
  void set_row_observer(RowObserver observer) { row_observer_ = observer; }
  /// P symmetric (to 1e-9 of its largest element), positive definite (LLT),
  /// and P, x and the INS state all finite.
  bool healthy() const;
  const FilterConfig& config() const { return config_; }

 private:
  template <int M>
  UpdateResult apply_update(const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, N>& H,
                            const Eigen::Matrix<double, M, M>& R, bool feedback = true, double gate = -1.0);
  // The M rows of a land-vehicle aid (R diagonal) as sequential scalar
  // updates, one feedback after the last (ins_gnss_filter_impl.hpp).
  template <int M>
  UpdateResult update_rows(const LinearMeasurement<M, N>& m);
  void feed_back();
  void refresh_sensor_correction();
  void propagate_clock(double T, StateVector* x);

  FilterConfig config_;
  StateLayout layout_;
  NavState ins_;
  StateVector x_ = StateVector::Zero();
  Covariance P_;
  ImuErrorEstimate applied_;
  Matrix3d A_a_ = Matrix3d::Identity();  // (I + M^_a)^-1 of applied_
  Matrix3d A_g_ = Matrix3d::Identity();  // (I + M^_g)^-1 of applied_
  Vector3d w_ib_b_ = Vector3d::Zero();   // last corrected angular rate [rad/s]
  Vector3d f_ib_b_ = Vector3d::Zero();   // last corrected specific force [m/s^2]
  DynamicsAccumulator<N> block_;
  Eigen::Matrix<double, N, 6> K_ = Eigen::Matrix<double, N, 6>::Zero();  // last gain (first last_dim_ columns)
  Eigen::Matrix<double, 6, N> H_ = Eigen::Matrix<double, 6, N>::Zero();  // last H (first last_dim_ rows)
  int last_dim_ = 0;
  RowObserver row_observer_;
  int rejected_updates_ = 0;
  double clock_offset_ = 0.0;  // applied receiver clock estimate: offset [m]
  double clock_drift_ = 0.0;   // and drift [m/s] (tight coupling)
  int steps_since_orthonormal_ = 0;  // mechanization steps since the last DCM orthonormalization
  double last_dt_ = 0.0;             // the last IMU interval [s] (ZARU noise)
  Matrix3d C_b_v_ = Matrix3d::Identity();  // applied mounting estimate (land vehicle)
  double odometer_scale_factor_ = 0.0;     // applied odometer scale-factor estimate
};

#define NAVMC_FILTER_EXTERN(N) extern template class InsGnssFilter<N>;
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_FILTER_EXTERN)
#undef NAVMC_FILTER_EXTERN

}  // namespace navmc::nav
