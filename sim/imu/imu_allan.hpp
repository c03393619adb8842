// Allan deviation of a scenario's IMU: simulate it over a long interval and
// compare the overlapping ADEV of every gyro and accelerometer axis with the
// theoretical curve of its configured terms (analysis/allan).
//
// What is simulated: one trial's ImuSensor (seed, trial: the same streams as
// that Monte-Carlo trial) fed with the same true increments every interval,
// by default zero motion, which isolates the sensor errors; an IMU at rest on
// the Earth is level_at_rest_increment(). Before the ADEV, each output has the
// trial's constant deterministic part (apply_error_model of the truth with
// the turn-on biases, M_a, M_g, G_g) subtracted: a constant does not change
// the Allan variance, and removing it keeps the cumulative sums small.
// Turn-on biases, scale factors, cross-couplings and G_g therefore do not
// appear in the ADEV; the theory curve is the root-sum-square of white noise
// N^2/tau, random walk K^2 tau/3, the exact Gauss-Markov form and
// quantization q^2/(4 tau^2) (analysis/allan/allan.hpp). The quantization
// curve assumes residuals that are independent from sample to sample, which
// holds when the in-run noise of one increment is at least about q; below that
// the residual walks slowly and the q / (2 tau) curve is only indicative.
// Saturation is not in the theory.
//
// Cost: one ImuSensor step plus O(log n) per sample; 3 h at 100 Hz is about
// 1e6 steps, well under a second. Memory: 48 bytes per sample up to 2^21
// samples, bounded beyond (see AllanAccumulator).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "analysis/allan/allan.hpp"
#include "sim/imu/imu_model.hpp"

namespace navmc::sim {

struct AllanOptions {
  double duration_s = 3.0 * 3600.0;  // simulated time [s]
  std::uint64_t seed = 0;            // scenario seed
  std::uint64_t trial = 0;           // trial whose streams are used
  nav::ImuIncrement truth;           // true increments of every interval (default: no motion)
  std::vector<double> taus;          // averaging times [s]; empty = octave taus. Rounded to m dt.
};

struct AllanResult {
  double dt = 0.0;                        // IMU interval [s]
  std::int64_t samples = 0;               // simulated intervals
  std::vector<double> tau;                // averaging times [s]
  std::vector<std::int64_t> cluster_size; // m = tau / dt
  std::vector<std::int64_t> terms;        // second differences averaged at each tau
  Eigen::MatrixX3d gyro_adev;             // overlapping ADEV per gyro axis [rad/s]
  Eigen::MatrixX3d accel_adev;            // per accelerometer axis [m/s^2]
  Eigen::MatrixX3d gyro_theory;           // theoretical ADEV of the configured terms [rad/s]
  Eigen::MatrixX3d accel_theory;          // [m/s^2]
  std::int64_t saturated_samples = 0;     // samples clamped by the range
};

/// The Allan terms of one axis of a triad (white noise, random walk,
/// Gauss-Markov, quantization).
analysis::AllanTerms allan_terms(const SensorSpec& s, int axis);
/// Theoretical ADEV of the configured terms, rows = tau, cols = axes.
Eigen::MatrixX3d theoretical_adev(const SensorSpec& s, const std::vector<double>& tau);

AllanResult simulate_allan(const ImuSpec& spec, const AllanOptions& options);
AllanResult simulate_allan(const ImuSpec& spec, double duration_s, std::uint64_t seed, std::uint64_t trial = 0);

}  // namespace navmc::sim
