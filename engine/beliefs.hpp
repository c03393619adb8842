// The filter's beliefs: one pure function from the scenario's filter model
// (filter.model.imu, .gnss, .initial_errors, filter.bias_model, filter.gate)
// to what nav/ needs: the filter configuration (noise model, lever arm, gate
// threshold), the prior variances of P0, and the GNSS measurement noise R.
// No truth and no random draws: tests compute the same numbers by hand
// (tests/engine/test_beliefs.cpp).
#pragma once

#include <Eigen/Core>

#include "engine/scenario.hpp"
#include "nav/filter/ins_gnss_filter.hpp"

namespace navmc::engine {

/// Minimum prior variances, so that P0 stays invertible when a scenario has an
/// exact initial state or an ideal IMU (NEES needs P^-1). Far below any real error.
namespace prior_floor {
constexpr double attitude = 1e-18;  // [rad^2]     (1 nrad)
constexpr double velocity = 1e-12;  // [m^2/s^2]   (1 um/s)
constexpr double position = 1e-6;   // [m^2]       (1 mm)
constexpr double accel = 1e-16;     // [m^2/s^4]   (1e-8 m/s^2 ~ 1 ng)
constexpr double gyro = 1e-22;      // [rad^2/s^2] (1e-11 rad/s)
constexpr double scale = 1e-16;     // [-]         (1e-8)
constexpr double g_sensitivity = 1e-22;  // [(rad/s)^2/(m/s^2)^2] (1e-11 rad/s per m/s^2)
constexpr double clock_offset = 1e-6;    // [m^2]     (1 mm)
constexpr double clock_drift = 1e-8;     // [m^2/s^2] (0.1 mm/s)
constexpr double odometer_scale = 1e-16; // [-]         (1e-8)
constexpr double mounting = 1e-18;       // [rad^2]     (1 nrad)
constexpr double aid_variance = 1e-12;   // R floor of the land-vehicle aids [(m/s)^2 or (rad/s)^2]
}  // namespace prior_floor

/// Diagonal of P0 by state block. Navigation errors in local NED at the
/// initial position (rotated to ECEF by initial_covariance), sensor errors in
/// body axes. A term the trials draw as value + sigma n is, to a filter that
/// does not know the value, zero-mean with variance sigma^2 + value^2.
struct PriorVariances {
  Eigen::Vector3d attitude_ned = Eigen::Vector3d::Zero();  // [rad^2]
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  // [m^2/s^2]
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  // [m^2]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();    // turn-on (+ in-run without Gauss-Markov states) [m^2/s^4]
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();     // [rad^2/s^2]
  Eigen::Vector3d accel_gm = Eigen::Vector3d::Zero();      // Gauss-Markov states: steady sigma^2 [m^2/s^4]
  Eigen::Vector3d gyro_gm = Eigen::Vector3d::Zero();       // [rad^2/s^2]
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();   // [-]
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();    // [-]
  Eigen::Matrix<double, 6, 1> accel_cross = Eigen::Matrix<double, 6, 1>::Zero();  // offdiag order of nav::ix [-]
  Eigen::Matrix<double, 6, 1> gyro_cross = Eigen::Matrix<double, 6, 1>::Zero();   // [-]
  Eigen::Matrix<double, 9, 1> gyro_g_sensitivity = Eigen::Matrix<double, 9, 1>::Zero();  // G_g row-major [(rad/s)^2/(m/s^2)^2]
  double clock_offset = 0.0;  // receiver clock offset (tight coupling) [m^2]
  double clock_drift = 0.0;   // receiver clock drift [m^2/s^2]
  double odometer_scale = 0.0;  // odometer scale factor (vehicle states) [-]
  Eigen::Vector2d mounting = Eigen::Vector2d::Zero();  // mounting pitch, yaw [rad^2]
};

/// The noise the filter believes for the land-vehicle aids (filter.model.vehicle).
struct AidingVariances {
  double odometer = 0.0;                                  // speed [m^2/s^2]
  Eigen::Vector2d nonholonomic = Eigen::Vector2d::Zero();  // lateral, vertical [m^2/s^2]
  double zero_velocity = 0.0;                             // per axis [m^2/s^2]
  double zero_angular_rate = 0.0;                         // per axis [rad^2/s^2] (+ the gyro noise, filter)
};

struct FilterBeliefs {
  nav::FilterConfig config;  // options, ImuNoiseModel, lever arm, gate threshold
  PriorVariances prior;
  Eigen::Vector3d gnss_position_var_ned = Eigen::Vector3d::Zero();  // R of a position fix, NED [m^2]
  Eigen::Vector3d gnss_velocity_var_ned = Eigen::Vector3d::Zero();  // R of a velocity fix, NED [m^2/s^2]
  bool fuse_velocity = false;  // the filter fuses velocity and the receiver reports it
  int measurement_dim = 3;     // 3 (position), 6 (position and velocity), 1 (tight coupling: one range or rate)
  AidingVariances aiding;      // R of the land-vehicle aids
};

/// True when the filter fuses GNSS velocity: it asks for it (filter.use_velocity)
/// and the receiver reports it (gnss.velocity). The innovation then has 6 dof, else 3.
bool fuses_velocity(const Scenario& s);

/// The beliefs of the scenario's filter. Pure: the same scenario gives the same bits.
FilterBeliefs make_beliefs(const Scenario& s);

/// The IMU noise and sensor-error dynamics the filter believes (part of make_beliefs).
nav::ImuNoiseModel imu_noise_model(const FilterSpec& f);

/// Covariance of an error with NED variances var_ned, resolved in ECEF:
/// C_e_n^T diag(var_ned) C_e_n.
Eigen::Matrix3d ned_to_ecef_covariance(const Eigen::Matrix3d& C_e_n, const Eigen::Vector3d& var_ned);

/// P0 of a filter of capacity N and layout L whose navigation errors are NED
/// at C_e_n (diagonal in the sensor states, estimated and considered alike;
/// identity on the padding states [L.size, N)). Throws std::invalid_argument
/// when L does not fit N.
template <int N>
Eigen::Matrix<double, N, N> initial_covariance(const PriorVariances& prior, const Eigen::Matrix3d& C_e_n,
                                               const nav::StateLayout& L);

#define NAVMC_BELIEFS_EXTERN(N)                                                                          \
  extern template Eigen::Matrix<double, N, N> initial_covariance<N>(const PriorVariances&, const Eigen::Matrix3d&, \
                                                                    const nav::StateLayout&);
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_BELIEFS_EXTERN)
#undef NAVMC_BELIEFS_EXTERN

}  // namespace navmc::engine
