#include "nav/ins/mechanization.hpp"

#include <cmath>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"

namespace navmc::nav {

Matrix3d earth_rotation(double dt) {
  const double a = wgs84::omega_ie * dt;
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d C;
  C << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return C;
}

Matrix3d average_attitude(const Matrix3d& C_b_e_old, const Vector3d& alpha, double dt) {
  const RodriguesCoefficients k = rodrigues_coefficients(alpha.norm());
  const Matrix3d A = skew(alpha);
  // (1-cos|a|)/|a|^2 = b, (1 - sin|a|/|a|)/|a|^2 = c
  const Matrix3d C_bbar_b = Matrix3d::Identity() + k.b * A + k.c * (A * A);
  // Groves (5.84) in ECEF: C_bbar_e = C_b_e(-) C_bbar_b - 1/2 Omega_ie C_b_e(-) dt, here
  // with the second-order Earth-rotation terms of the exact interval average
  //   (1/dt) int_0^dt exp(-Omega_ie t) C_b_e(-) exp([w_ib_b x] t) dt
  //   = C_b_e(-) C_bbar_b - 1/2 Omega C dt - 1/3 Omega C [alpha x] dt + 1/6 Omega^2 C dt^2 + O(dt^3),
  // so that a body at rest (alpha = C_e_b w_ie_e dt) sees C_bbar_e = C_b_e exactly to
  // third order; Groves' first-order form leaves a 1/6 (w_ie dt)^2 g bias (4e-13 m/s^2 at 100 Hz).
  const Matrix3d Omega = Omega_ie_e();
  const Matrix3d OmegaC = Omega * C_b_e_old;
  Matrix3d C = C_b_e_old * C_bbar_b;
  C.noalias() -= (0.5 * dt) * OmegaC;
  C.noalias() -= (dt / 3.0) * (OmegaC * A);
  C.noalias() += (dt * dt / 6.0) * (Omega * OmegaC);
  return C;
}

NavState mechanize(const NavState& old, const ImuIncrement& inc, double dt) {
  NavState s;
  // Attitude: C_b_e(+) = C_{e-}^{e+} C_b_e(-) C_{b+}^{b-}
  // (one first-order orthonormality correction, Groves (5.79): rounding in the
  // product otherwise biases the determinant by ~1e-16 per step, which over an
  // hour at 100 Hz mis-scales the specific force by 4e-11 of g)
  const Matrix3d C_new = earth_rotation(dt) * old.C_b_e * exp_so3(inc.dtheta_ib_b);
  s.C_b_e.noalias() = 1.5 * C_new;
  s.C_b_e.noalias() -= 0.5 * (C_new * C_new.transpose()) * C_new;
  // Specific force resolved in ECEF over the interval: f_ib_e * dt
  const Vector3d dv_ib_e = average_attitude(old.C_b_e, inc.dtheta_ib_b, dt) * inc.dv_ib_b;
  // Velocity: v(+) = v(-) + (f + g - 2 Omega_ie v(-)) dt
  const Vector3d w_ie_e = omega_ie_e();
  s.v_eb_e = old.v_eb_e + dv_ib_e + (gravity_ecef(old.r_eb_e) - 2.0 * w_ie_e.cross(old.v_eb_e)) * dt;
  // Position: trapezoidal
  s.r_eb_e = old.r_eb_e + 0.5 * dt * (old.v_eb_e + s.v_eb_e);
  return s;
}

}  // namespace navmc::nav
