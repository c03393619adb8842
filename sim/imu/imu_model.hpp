// IMU sensor-error model: seed (4), Groves (4.18)-(4.19), applied to the
// increments of each IMU interval:
//   dv~     = b_a dt + (I + M_a) dv + w_a                     [m/s]
//   dtheta~ = b_g dt + (I + M_g) dtheta + G_g dv + w_g        [rad]
// per instrument axis, with
//   b   = turn-on bias (random constant per trial) + in-run bias instability
//         (first-order Gauss-Markov) + bias random walk;
//   M   = scale factors (diagonal) + cross-coupling (off-diagonal);
//   G_g = g-dependent gyro bias (rows = gyros);
//   w   = white noise integrated over the interval: N(0, (root_PSD)^2 dt)
//         (ARW for gyros, VRW for accelerometers);
// then an optional measurement range (saturation) and quantization of the
// output increments with the residual carried to the next sample (Groves 4.4.5).
//
// Conventions (stated once; the Allan theory in sim/imu/imu_allan.hpp follows them):
//  * The bias over interval k is its value at the START of the interval,
//    b(t_k); the in-run states then step to b(t_{k+1}). So the bias part of
//    the rate series is the sampled process b(t_k). The Allan variance of a
//    sampled random walk differs from the continuous K^2 tau / 3 by
//    K^2 dt^2 / (6 tau) (0.1 ppm of it at tau = 3 s, dt = 0.01 s), that of a
//    sampled Gauss-Markov from the continuous form by O(dt / tau).
//  * Gauss-Markov: exact discrete recursion b(k+1) = e^(-dt/T) b(k) +
//    sigma sqrt(1 - e^(-2 dt/T)) n (docs/EQUATIONS.md "Discretization"); the
//    initial state is drawn from the stationary N(0, sigma^2) once per trial.
//  * Random walk: b(k+1) = b(k) + K sqrt(dt) n, starting at zero (the
//    turn-on part carries the initial bias).
//  * Order within a step: eq. (4) with b(t_k), + white noise, saturation
//    (|x| / dt above the range is clamped to +-range dt, counted),
//    quantization (x + residual rounded to the nearest multiple of the step q,
//    ties to even; residual = x + residual - output; the residual starts at zero).
//  * Every term is `value + sigma .* n` per trial (n ~ N(0, 1) per element),
//    so a term can be a fixed error (sigma = 0), a random one (value = 0), or both.
//
// Random draws: draw_imu_errors() reads one stream (stream::imu_turn_on) in a
// fixed layout, ALWAYS 39 normals whatever the sigmas, in this order:
//   b_a (x, y, z), b_g (x, y, z), scale factor a (x, y, z), scale factor g,
//   cross-coupling a (xy, xz, yx, yz, zx, zy), cross-coupling g (same order),
//   G_g (row-major, 9), initial GM state a (x, y, z), initial GM state g.
// ImuSensor draws from three sub-streams of the in-run stream it is given
// (imu_sub::noise, bias_instability, random_walk), each read only when its
// term is on, 6 normals per step in the order accel x, y, z, gyro x, y, z.
// Switching one term on or off never shifts another term's draws.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "nav/ins/mechanization.hpp"
#include "sim/random/rng.hpp"

namespace navmc::sim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// A per-axis term drawn once per trial: value + sigma .* n.
struct VectorTerm {
  Vector3d sigma = Vector3d::Zero();  // 1-sigma per axis [unit of the term]
  Vector3d value = Vector3d::Zero();  // fixed part [unit of the term]
};

/// A 3x3 term drawn once per trial, element by element: value + sigma .* n.
/// Rows are the sensors (row i = the error of sensor i).
struct MatrixTerm {
  Matrix3d sigma = Matrix3d::Zero();  // 1-sigma per element [unit of the term]
  Matrix3d value = Matrix3d::Zero();  // fixed part [unit of the term]
};

/// First-order Gauss-Markov in-run bias ("bias instability").
struct GaussMarkovTerm {
  Vector3d sigma = Vector3d::Zero();  // stationary 1-sigma: accel [m/s^2], gyro [rad/s]
  double correlation_time = 0.0;      // T [s]; must be > 0 when any sigma > 0
};

/// The error terms of one triad (accelerometers or gyros). Units: accel / gyro.
struct SensorSpec {
  VectorTerm bias;                     // turn-on bias [m/s^2] / [rad/s]
  GaussMarkovTerm bias_instability;    // in-run Gauss-Markov bias
  Vector3d random_walk = Vector3d::Zero();  // bias random-walk root-PSD K [m/s^2/sqrt(s)] / [rad/s/sqrt(s)]
  Vector3d noise = Vector3d::Zero();   // white-noise root-PSD N: VRW [m/s/sqrt(s)] / ARW [rad/sqrt(s)]
  VectorTerm scale_factor;             // diagonal of M [-]
  MatrixTerm cross_coupling;           // off-diagonal of M [-]; the diagonals are zero
  Vector3d quantization = Vector3d::Zero();  // step of the output increment [m/s] / [rad]; 0 = none
  Vector3d range = Vector3d::Zero();   // measurement range, max |f| [m/s^2] / max |w| [rad/s]; 0 = unlimited
};

struct GyroSpec : SensorSpec {
  MatrixTerm g_sensitivity;  // G_g [rad/s per m/s^2], rows = gyros
};

/// The IMU of a scenario (plain struct, SI).
struct ImuSpec {
  double rate_hz = 100.0;  // IMU output rate [Hz]; the interval is dt = 1 / rate_hz
  SensorSpec accel;
  GyroSpec gyro;
};

/// The errors of one trial's IMU, drawn by draw_imu_errors().
struct ImuErrors {
  Vector3d b_a = Vector3d::Zero();      // turn-on accelerometer bias [m/s^2]
  Vector3d b_g = Vector3d::Zero();      // turn-on gyro bias [rad/s]
  Matrix3d M_a = Matrix3d::Zero();      // accelerometer scale factor + cross-coupling [-]
  Matrix3d M_g = Matrix3d::Zero();      // gyro scale factor + cross-coupling [-]
  Matrix3d G_g = Matrix3d::Zero();      // g-dependent gyro bias [rad/s per m/s^2]
  Vector3d b_a_gm0 = Vector3d::Zero();  // initial Gauss-Markov accel bias state [m/s^2]
  Vector3d b_g_gm0 = Vector3d::Zero();  // initial Gauss-Markov gyro bias state [rad/s]
  Vector3d b_a_rw0 = Vector3d::Zero();  // initial random-walk accel bias state (zero) [m/s^2]
  Vector3d b_g_rw0 = Vector3d::Zero();  // initial random-walk gyro bias state (zero) [rad/s]
};

/// Checks an ImuSpec (non-negative sigmas and root-PSDs, correlation times
/// where needed, zero cross-coupling diagonals, 0 < rate <= 2 kHz); throws
/// std::invalid_argument naming the term.
void check_imu_spec(const ImuSpec& spec);

/// The trial's turn-on errors and initial in-run states (fixed layout above).
ImuErrors draw_imu_errors(const ImuSpec& spec, Rng& turn_on);

/// Eq. (4) without the random parts, over one interval dt [s]: the pure,
/// deterministic error model (biases given as rates).
inline nav::ImuIncrement apply_error_model(const nav::ImuIncrement& truth, const Vector3d& b_a, const Vector3d& b_g,
                                           const Matrix3d& M_a, const Matrix3d& M_g, const Matrix3d& G_g, double dt) {
  nav::ImuIncrement m;
  // seed (4), Groves (4.18): f~ = b_a + (I + M_a) f, integrated over dt
  m.dv_ib_b = truth.dv_ib_b + M_a * truth.dv_ib_b + b_a * dt;
  // seed (4), Groves (4.19): w~ = b_g + (I + M_g) w + G_g f, integrated over dt
  m.dtheta_ib_b = truth.dtheta_ib_b + M_g * truth.dtheta_ib_b + G_g * truth.dv_ib_b + b_g * dt;
  return m;
}

/// One trial's IMU: stateful, allocation-free, no virtual calls.
/// Move-only (it owns random streams).
class ImuSensor {
 public:
  /// dt must equal 1 / spec.rate_hz (to 1e-9 relative). The sensor takes three
  /// sub-streams of `in_run` (it does not keep a reference to it).
  ImuSensor(const ImuSpec& spec, const ImuErrors& errors, double dt, const Rng& in_run);
  ImuSensor(ImuSensor&&) noexcept = default;
  ImuSensor& operator=(ImuSensor&&) noexcept = default;
  ImuSensor(const ImuSensor&) = delete;
  ImuSensor& operator=(const ImuSensor&) = delete;

  /// The measured increments of the next interval from its exact true increments.
  nav::ImuIncrement measure(const nav::ImuIncrement& truth);

  const ImuErrors& errors() const { return errors_; }
  /// Total bias (turn-on + Gauss-Markov + random walk) now, i.e. the bias the
  /// next measure() will apply [m/s^2] / [rad/s].
  Vector3d accel_bias() const { return errors_.b_a + gm_a_ + rw_a_; }
  Vector3d gyro_bias() const { return errors_.b_g + gm_g_ + rw_g_; }
  /// The Gauss-Markov (bias instability) part of it alone [m/s^2] / [rad/s].
  const Vector3d& accel_gm_bias() const { return gm_a_; }
  const Vector3d& gyro_gm_bias() const { return gm_g_; }
  /// Samples with at least one clamped axis (accelerometers or gyros).
  std::int64_t saturated_samples() const { return saturated_; }
  std::int64_t accel_saturated_samples() const { return saturated_a_; }
  std::int64_t gyro_saturated_samples() const { return saturated_g_; }
  std::int64_t samples() const { return samples_; }
  double dt() const { return dt_; }

 private:
  ImuErrors errors_;
  double dt_;
  Rng rng_noise_, rng_gm_, rng_rw_;
  bool noise_on_, gm_on_, rw_on_;
  Vector3d sd_vrw_, sd_arw_;              // white-noise increment 1-sigma [m/s], [rad]
  double phi_a_ = 0.0, phi_g_ = 0.0;      // Gauss-Markov transition e^(-dt/T)
  Vector3d gm_drive_a_, gm_drive_g_;      // sigma sqrt(1 - e^(-2dt/T))
  Vector3d rw_sd_a_, rw_sd_g_;            // K sqrt(dt)
  Vector3d gm_a_, gm_g_, rw_a_, rw_g_;    // in-run bias states
  Vector3d limit_a_, limit_g_;            // range * dt (0 = none)
  bool range_a_on_, range_g_on_;
  Vector3d q_a_, q_g_, inv_q_a_, inv_q_g_;  // quantization steps and their inverses (0 = none)
  Vector3d res_a_ = Vector3d::Zero(), res_g_ = Vector3d::Zero();  // quantization residuals
  bool quant_a_on_, quant_g_on_;
  std::int64_t saturated_ = 0, saturated_a_ = 0, saturated_g_ = 0, samples_ = 0;
};

/// Convenience for a trial: draws the errors from (seed, trial,
/// stream::imu_turn_on) and builds the sensor on (seed, trial, stream::imu_in_run).
ImuSensor make_imu_sensor(const ImuSpec& spec, std::uint64_t seed, std::uint64_t trial);

/// True increments of an IMU at rest, level, x axis north, at geodetic
/// latitude L and height h [m]: f_ib_b = (0, 0, -g) (g from the J2 model),
/// w_ib_b = (w_ie cos L, 0, -w_ie sin L), times dt.
nav::ImuIncrement level_at_rest_increment(double latitude, double height, double dt);

}  // namespace navmc::sim
