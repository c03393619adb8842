// The kinematic layer under every trajectory source: a source describes the
// motion in the local NED frame as smooth functions of time (velocity, its
// derivative, attitude, body rate relative to NED); integrate_truth turns
// that into the ECEF truth sequence and inverts the mechanization for the
// increments (truth.hpp explains what they mean).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "nav/core/earth.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::sim {

/// The motion at one instant, relative to the local NED frame at the body.
struct KinematicSample {
  Vector3d v_eb_n = Vector3d::Zero();      // velocity, NED [m/s]
  Vector3d a_eb_n = Vector3d::Zero();      // d(v_eb_n)/dt [m/s^2]
  Matrix3d C_b_n = Matrix3d::Identity();   // attitude
  Vector3d w_nb_b = Vector3d::Zero();      // body rate relative to NED, body axes [rad/s]
};

/// A motion description evaluated at absolute times t >= 0 [s]. Evaluation
/// must be a pure function of t (no state), continuous, and C1 in velocity.
class KinematicSource {
 public:
  virtual ~KinematicSource() = default;
  virtual KinematicSample sample(double t) const = 0;
};

/// Integrates the truth at interval dt for `epochs` epochs from `start`
/// (position only: velocity and attitude come from the source):
///  - C_b_e(k) = C_e_n(r(k))^T C_b_n(t_k), v_eb_e(k) = C_e_n(r(k))^T v_eb_n(t_k);
///  - r(k+1) = r(k) + (v(k) + v(k+1)) dt/2, the mechanization's rule, solved by
///    fixed-point iteration because v(k+1) depends on r(k+1) through C_e_n;
///  - f_ib_b, w_ib_b from Groves (5.54) and (5.44) at r(k);
///  - dtheta, dv by inverting nav::mechanize over each interval.
Truth integrate_truth(const KinematicSource& source, const nav::Geodetic& start, double dt, std::int64_t epochs);

/// Instantaneous specific force and angular rate of a kinematic sample at a position:
/// f_ib_n = a_eb_n - g_n + (w_en_n + 2 w_ie_n) x v_eb_n     (Groves 5.54 solved for f)
/// w_ib_b = C_n_b (w_ie_n + w_en_n) + w_nb_b                 (Groves 5.44 transport rate)
void specific_force_and_rate(const KinematicSample& s, const Vector3d& r_eb_e, const nav::Geodetic& p,
                             Vector3d& f_ib_b, Vector3d& w_ib_b);

/// The smooth pulse that shapes every segment: 0 -> 1 over tau with a
/// smootherstep S(x) = 10x^3 - 15x^4 + 6x^5 (x = u/tau), 1 while held, 1 -> 0
/// over the last tau. S, S' and S'' are continuous; max S' = 1.875/tau,
/// max |S''| = 5.774/tau^2. A segment either shapes a rate with it (speed,
/// flat heading, roll, pitch: the rate is r S, so it changes by at most
/// 1.875 r dt/tau per IMU sample) or a velocity/angle (vertical speed V S, so
/// the vertical acceleration is V S' and changes by at most 5.774 V dt/tau^2
/// per sample; a coordinated turn's bank follows its yaw rate r S). Angular
/// rate and specific force are therefore C1 functions of time: they never
/// jump, and their change per sample shrinks with dt (SEGMENTS.md).
struct Pulse {
  double value;     // S(u) [-]
  double integral;  // integral of S from 0 to u [s]
  double slope;     // dS/du [1/s]
};
/// u in [0, D]; requires 0 < tau <= D/2. integral(D) = D - tau (the ramps are symmetric).
Pulse smooth_pulse(double u, double tau, double D);

/// Attitude from NED Euler angles, C_b_n = R_z(yaw) R_y(pitch) R_x(roll)
/// (as nav::euler_to_dcm), and the body rate relative to NED from the Euler
/// rates, w_nb_b = R_x^T R_y^T (0, 0, yaw') + R_x^T (0, pitch', 0) + (roll', 0, 0)
/// (C = A B  =>  w = B^T w_A + w_B; Groves 2.56 in matrix form).
void attitude_and_rate(double yaw, double yaw_dot, double pitch, double pitch_dot, double roll, double roll_dot,
                       Matrix3d& C_b_n, Vector3d& w_nb_b);

/// Right Jacobian of SO(3): exp(rho + d) = exp(rho) exp(J_r(rho) d + O(d^2)),
/// J_r = I - (1 - cos x)/x^2 [rho x] + (x - sin x)/x^3 [rho x]^2.
Matrix3d right_jacobian(const Vector3d& rho);

/// Active rotations about NED/body axes (x_n = R x_b).
Matrix3d rot_x(double a);
Matrix3d rot_y(double a);
Matrix3d rot_z(double a);

}  // namespace navmc::sim
