// The truth every Monte-Carlo trial shares: the navigation state of the body at
// the IMU rate and the exact, error-free inertial increments between epochs.
// Generated once per scenario (generate_truth in trajectory.hpp), then read
// only: every accessor is const and thread-safe.
//
// What the increments mean. The truth is a state sequence (r, v, C)(k) that
// nav::mechanize can follow: position is integrated from velocity with the
// mechanization's own trapezoidal rule, and the increments of interval k are
// obtained by inverting the mechanization over that interval:
//   dtheta_ib_b(k) = log( C_b_e(k)^T C_{e-}^{e+}(dt)^T C_b_e(k+1) )       (attitude update inverted)
//   dv_ib_b(k)     = C_bbar_e^-1 [ v(k+1) - v(k) - (g(r(k)) - 2 Omega_ie v(k)) dt ]  (velocity update inverted)
// (docs/EQUATIONS.md "ECEF strapdown mechanization"; C_bbar_e = nav::average_attitude
// of C_b_e(k) and dtheta). Feeding them to nav::mechanize from state(0)
// reproduces state(k) to rounding: measured over 1 h at 100 Hz, 0 m / 1e-15 rad
// at rest and 2.8e-5 m / 4.9e-12 rad for a car driving figure eights; over a
// 10 min aircraft profile 1.8e-7 m / 3.7e-13 rad (requirement: 1 mm, 1e-9 rad).
// Physically, dtheta_ib_b is the rotation vector of the body's rotation
// relative to inertial space over the interval, expressed in body axes: it
// equals the integral of w_ib_b when the body rate keeps a fixed direction
// over the interval and differs from it by the (second-order) coning term
// otherwise. dv_ib_b is the specific-force increment in the mechanization's
// model of the interval (rates constant, gravity at the start position,
// Coriolis with the start velocity); it differs from the integral of f_ib_b by
// O(dt^2) terms of that model (e.g. 1/2 dt^2 (grad g) v, about 1e-8 m/s per
// step at 100 m/s and 100 Hz). These are therefore the increments of an ideal
// IMU *as the navigation software interprets them*, which is what makes an
// error-free trial navigate exactly: every error a trial shows comes from the
// sensor errors it injected.
// f_ib_b(k), w_ib_b(k) are the instantaneous specific force and angular rate
// at t_k from the kinematic description (Groves 5.54 and 5.44 solved for f and
// w), C1 in time; their integral over an interval agrees with dv_ib_b(k),
// dtheta_ib_b(k) up to the coning/sculling-type terms above (tested).
//
// Memory: per epoch r, v, f, w, dtheta, dv (6 x 24 bytes) and a quaternion
// (32 bytes) = 176 bytes/epoch; 1 h at 100 Hz (360,001 epochs) = 63.4 MB.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "nav/core/earth.hpp"
#include "nav/ins/mechanization.hpp"

namespace navmc::sim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Truth {
  double dt = 0.0;  // IMU interval [s]; epoch k is at t = k * dt

  // Per epoch k = 0 .. epochs()-1 (structure of arrays).
  std::vector<Vector3d> r_eb_e;            // position, ECEF [m]
  std::vector<Vector3d> v_eb_e;            // velocity relative to the Earth, ECEF [m/s]
  std::vector<Eigen::Quaterniond> q_b_e;   // attitude, Hamilton unit quaternion of C_b_e
  std::vector<Vector3d> f_ib_b;            // instantaneous specific force, body [m/s^2]
  std::vector<Vector3d> w_ib_b;            // instantaneous angular rate w.r.t. inertial, body [rad/s]
  // Per interval k = 0 .. epochs()-2, from epoch k to k+1.
  std::vector<Vector3d> dtheta_ib_b;       // attitude increment [rad]
  std::vector<Vector3d> dv_ib_b;           // specific-force increment [m/s]

  static constexpr std::size_t bytes_per_epoch = 6 * sizeof(Vector3d) + sizeof(Eigen::Quaterniond);  // 176

  std::int64_t epochs() const { return static_cast<std::int64_t>(r_eb_e.size()); }
  std::int64_t intervals() const { return static_cast<std::int64_t>(dtheta_ib_b.size()); }
  double rate_hz() const { return 1.0 / dt; }
  /// t_k = k dt [s] (integer step index, never accumulated).
  double time(std::int64_t k) const { return static_cast<double>(k) * dt; }
  double duration() const { return time(epochs() - 1); }

  Matrix3d C_b_e(std::int64_t k) const;
  nav::NavState state(std::int64_t k) const;
  /// Increments of interval k (epoch k to k+1), 0 <= k < intervals().
  nav::ImuIncrement increment(std::int64_t k) const;

  // User views (computed on demand).
  nav::Geodetic geodetic(std::int64_t k) const;
  Vector3d v_eb_n(std::int64_t k) const;     // NED velocity [m/s]
  Matrix3d C_b_n(std::int64_t k) const;
  Vector3d euler(std::int64_t k) const;      // roll, pitch, yaw [rad] of C_b_n

  /// Heap bytes actually held by the arrays.
  std::size_t memory_bytes() const;
};

}  // namespace navmc::sim
