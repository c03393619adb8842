#include "sim/trajectory/kinematics.hpp"

#include <Eigen/LU>
#include <cmath>

#include "nav/core/constants.hpp"
#include "nav/core/rotation.hpp"
#include "nav/ins/mechanization.hpp"

namespace navmc::sim {

using nav::Geodetic;

Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return R;
}
Matrix3d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}
Matrix3d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

void attitude_and_rate(double yaw, double yaw_dot, double pitch, double pitch_dot, double roll, double roll_dot,
                       Matrix3d& C_b_n, Vector3d& w_nb_b) {
  const Matrix3d Rz = rot_z(yaw), Ry = rot_y(pitch), Rx = rot_x(roll);
  C_b_n = Rz * (Ry * Rx);
  w_nb_b = Rx.transpose() * (Ry.transpose() * Vector3d(0.0, 0.0, yaw_dot) + Vector3d(0.0, pitch_dot, 0.0)) +
           Vector3d(roll_dot, 0.0, 0.0);
}

Matrix3d right_jacobian(const Vector3d& rho) {
  const nav::RodriguesCoefficients k = nav::rodrigues_coefficients(rho.norm());
  const Matrix3d S = nav::skew(rho);
  return Matrix3d::Identity() - k.b * S + k.c * (S * S);
}

Pulse smooth_pulse(double u, double tau, double D) {
  // Smootherstep S(x) = 10x^3 - 15x^4 + 6x^5, S' = 30 x^2 (1-x)^2, integral x^4 (5/2 - 3x + x^2).
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= D) return {0.0, D - tau, 0.0};
  if (u < tau) {
    const double x = u / tau, x2 = x * x;
    return {x2 * x * (10.0 + x * (-15.0 + 6.0 * x)), tau * x2 * x2 * (2.5 + x * (-3.0 + x)),
            30.0 * x2 * (1.0 - x) * (1.0 - x) / tau};
  }
  if (u <= D - tau) return {1.0, u - 0.5 * tau, 0.0};
  const double w = (D - u) / tau, w2 = w * w;
  return {w2 * w * (10.0 + w * (-15.0 + 6.0 * w)), (D - tau) - tau * w2 * w2 * (2.5 + w * (-3.0 + w)),
          -30.0 * w2 * (1.0 - w) * (1.0 - w) / tau};
}

void specific_force_and_rate(const KinematicSample& s, const Vector3d& r_eb_e, const Geodetic& p, Vector3d& f_ib_b,
                             Vector3d& w_ib_b) {
  const Matrix3d C_e_n = nav::C_e_n(p.latitude, p.longitude);
  const Vector3d w_ie_n = C_e_n * nav::omega_ie_e();
  const double R_N = nav::meridian_radius(p.latitude) + p.height;
  const double R_E = nav::transverse_radius(p.latitude) + p.height;
  const Vector3d& v = s.v_eb_n;
  // Groves (5.44): transport rate of the NED frame.
  const Vector3d w_en_n(v.y() / R_E, -v.x() / R_N, -v.y() * std::tan(p.latitude) / R_E);
  const Vector3d g_n = C_e_n * nav::gravity_ecef(r_eb_e);
  // Groves (5.54): dv_eb_n/dt = C_b_n f_ib_b + g_n - (Omega_en_n + 2 Omega_ie_n) v_eb_n.
  const Vector3d f_ib_n = s.a_eb_n - g_n + (w_en_n + 2.0 * w_ie_n).cross(v);
  f_ib_b = s.C_b_n.transpose() * f_ib_n;
  // w_ib_b = w_in_b + w_nb_b, w_in_n = w_ie_n + w_en_n.
  w_ib_b = s.C_b_n.transpose() * (w_ie_n + w_en_n) + s.w_nb_b;
}

namespace {

// C_{e-}^{e+}(dt)^T - I, computed without cancellation (entries ~ w_ie dt).
Matrix3d earth_rotation_transpose_minus_identity(double dt) {
  const double a = nav::wgs84::omega_ie * dt;
  const double s = std::sin(a);
  const double cm1 = -2.0 * std::sin(0.5 * a) * std::sin(0.5 * a);  // cos(a) - 1
  Matrix3d D;
  D << cm1, -s, 0.0, s, cm1, 0.0, 0.0, 0.0, 0.0;
  return D;
}

}  // namespace

Truth integrate_truth(const KinematicSource& source, const Geodetic& start, double dt, std::int64_t epochs) {
  Truth T;
  T.dt = dt;
  const std::size_t K = static_cast<std::size_t>(epochs);
  T.r_eb_e.reserve(K);
  T.v_eb_e.reserve(K);
  T.q_b_e.reserve(K);
  T.f_ib_b.reserve(K);
  T.w_ib_b.reserve(K);
  T.dtheta_ib_b.reserve(K > 0 ? K - 1 : 0);
  T.dv_ib_b.reserve(K > 0 ? K - 1 : 0);
  if (epochs <= 0) return T;

  const Matrix3d E_T_minus_I = earth_rotation_transpose_minus_identity(dt);
  const Vector3d w_ie_e = nav::omega_ie_e();

  auto push_epoch = [&T](const Vector3d& r, const Vector3d& v, const Eigen::Quaterniond& q, const KinematicSample& s,
                         const Geodetic& p) {
    Vector3d f, w;
    specific_force_and_rate(s, r, p, f, w);
    T.r_eb_e.push_back(r);
    T.v_eb_e.push_back(v);
    T.q_b_e.push_back(q);
    T.f_ib_b.push_back(f);
    T.w_ib_b.push_back(w);
  };

  // Epoch 0.
  KinematicSample s = source.sample(0.0);
  Vector3d r = nav::geodetic_to_ecef(start);
  Geodetic p = start;
  Matrix3d C_n_e = nav::C_e_n(p.latitude, p.longitude).transpose();
  Vector3d v = C_n_e * s.v_eb_n;
  Eigen::Quaterniond q = nav::dcm_to_quat(C_n_e * s.C_b_n);
  Matrix3d C = nav::quat_to_dcm(q);  // the stored attitude, exactly as state(k) returns it
  push_epoch(r, v, q, s, p);

  for (std::int64_t k = 0; k + 1 < epochs; ++k) {
    const KinematicSample s1 = source.sample(static_cast<double>(k + 1) * dt);
    // r(k+1) = r(k) + (v(k) + C_n_e(r(k+1)) v_n(k+1)) dt/2: fixed point; the map
    // contracts by |v| dt / (2 R) ~ 1e-7, so 2-3 passes reach rounding.
    Vector3d r1 = r + dt * v;
    Geodetic p1;
    Matrix3d C_n_e1;
    Vector3d v1;
    for (int it = 0; it < 8; ++it) {
      p1 = nav::ecef_to_geodetic(r1);
      C_n_e1 = nav::C_e_n(p1.latitude, p1.longitude).transpose();
      v1 = C_n_e1 * s1.v_eb_n;
      const Vector3d next = r + 0.5 * dt * (v + v1);  // trapezoidal, as nav::mechanize
      const double change = (next - r1).norm();
      r1 = next;
      if (change < 1e-8) break;
    }
    const Eigen::Quaterniond q1 = nav::dcm_to_quat(C_n_e1 * s1.C_b_n);
    const Matrix3d C1 = nav::quat_to_dcm(q1);

    // Attitude update inverted: exp(dtheta) = C(k)^T C_{e-}^{e+T} C(k+1), written as
    // C^T C1 + C^T (C_{e-}^{e+T} - I) C1 so that the Earth-rate part keeps full precision.
    const Matrix3d M = C.transpose() * C1 + C.transpose() * (E_T_minus_I * C1);
    const Vector3d dtheta = nav::log_so3(M);
    // Velocity update inverted: v1 = v + C_bbar_e dv + (g(r) - 2 w_ie x v) dt.
    const Matrix3d C_bbar = nav::average_attitude(C, dtheta, dt);
    const Vector3d rhs = (v1 - v) - (nav::gravity_ecef(r) - 2.0 * w_ie_e.cross(v)) * dt;
    const Eigen::PartialPivLU<Matrix3d> lu(C_bbar);
    Vector3d dv = lu.solve(rhs);
    dv += lu.solve(rhs - C_bbar * dv);  // one step of iterative refinement
    T.dtheta_ib_b.push_back(dtheta);
    T.dv_ib_b.push_back(dv);

    r = r1;
    v = v1;
    C = C1;
    push_epoch(r1, v1, q1, s1, p1);
  }
  return T;
}

}  // namespace navmc::sim
