#include "nav/ins/mechanization.hpp"

#include <cmath>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"

namespace navmc::nav {

namespace {

// Below this angle the Rodrigues coefficients and the Earth-rotation cos/sin
// come from their Taylor series: through x^8 the first omitted term is below
// x^10 / 10! = 2.7e-20 at x = 0.05, i.e. the series is exact to double
// rounding, and no transcendental function is called. At 100 Hz |dtheta| stays
// below 0.05 rad up to 5 rad/s (286 deg/s); w_ie dt is 7e-7.
constexpr double kSeriesAngle = 0.05;

// a = sin x / x, b = (1 - cos x) / x^2, c = (x - sin x) / x^3 (rotation.hpp),
// from x^2; series below kSeriesAngle, else the closed forms.
RodriguesCoefficients rodrigues_from_square(double x2) {
  if (x2 < kSeriesAngle * kSeriesAngle) {
    // Horner forms of  sum (-x^2)^k / (2k+1)!,  / (2k+2)!,  / (2k+3)!,  k = 0..4
    // (multiplications by constant reciprocals: a chain of divisions would be
    // the critical path of the whole step)
    const double a = 1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0))));
    const double b = 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0) * (1.0 - x2 * (1.0 / 56.0) * (1.0 - x2 * (1.0 / 90.0)))));
    const double c = (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0) * (1.0 - x2 * (1.0 / 110.0)))));
    return {a, b, c};
  }
  return rodrigues_coefficients(std::sqrt(x2));
}

// cos and sin of the Earth-rotation angle a = w_ie dt (series as above).
void earth_angle(double dt, double& c, double& s) {
  const double a = wgs84::omega_ie * dt;
  const double a2 = a * a;
  if (a2 < kSeriesAngle * kSeriesAngle) {
    c = 1.0 - a2 * (1.0 / 2.0) * (1.0 - a2 * (1.0 / 12.0) * (1.0 - a2 * (1.0 / 30.0) * (1.0 - a2 * (1.0 / 56.0))));
    s = a * (1.0 - a2 * (1.0 / 6.0) * (1.0 - a2 * (1.0 / 20.0) * (1.0 - a2 * (1.0 / 42.0) * (1.0 - a2 * (1.0 / 72.0)))));
  } else {
    c = std::cos(a);
    s = std::sin(a);
  }
}

// C_{e-}^{e+} M for the rotation about z of earth_rotation(): rows
// (c M0 + s M1, -s M0 + c M1, M2).
Matrix3d rotate_about_z(double c, double s, const Matrix3d& M) {
  Matrix3d R;
  R.row(0) = c * M.row(0) + s * M.row(1);
  R.row(1) = c * M.row(1) - s * M.row(0);
  R.row(2) = M.row(2);
  return R;
}

// Omega_ie x for Omega_ie = w_ie [e_z x]: w_ie (-x_1, x_0, 0).
Vector3d omega_times(const Vector3d& x) { return Vector3d(-wgs84::omega_ie * x(1), wgs84::omega_ie * x(0), 0.0); }

}  // namespace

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

// The hot path of every trial: the same equations as earth_rotation(),
// exp_so3() and average_attitude() (which stay the reference forms), with the
// Rodrigues coefficients computed once, series instead of sin/cos for small
// angles, the z-axis structure of Omega_ie used, and the interval-average
// attitude applied to dv directly instead of being formed as a matrix.
NavState mechanize(const NavState& old, const ImuIncrement& inc, double dt, bool orthonormalize) {
  NavState s;
  const Vector3d& alpha = inc.dtheta_ib_b;
  const double x2 = alpha.squaredNorm();
  const RodriguesCoefficients k = rodrigues_from_square(x2);
  double ce = 1.0, se = 0.0;
  earth_angle(dt, ce, se);

  // Attitude: C_b_e(+) = C_{e-}^{e+} C_b_e(-) C_{b+}^{b-}, C_{b+}^{b-} = exp_so3(alpha)
  // = I + a [alpha x] + b [alpha x]^2 (Rodrigues, Groves 2.23). With
  // [alpha x]^2 = alpha alpha^T - |alpha|^2 I the product needs no 3 x 3 x 3 multiplication:
  //   C E = (1 - b |alpha|^2) C + a C [alpha x] + b (C alpha) alpha^T,
  // column j of C [alpha x] being C ([alpha x] e_j), e.g. alpha_z C_1 - alpha_y C_2 for j = 0.
  const Matrix3d& C = old.C_b_e;
  const Vector3d Calpha = C * alpha;
  const double s0 = 1.0 - k.b * x2;
  Matrix3d CE;
  CE.col(0) = s0 * C.col(0) + k.a * (alpha(2) * C.col(1) - alpha(1) * C.col(2)) + (k.b * alpha(0)) * Calpha;
  CE.col(1) = s0 * C.col(1) + k.a * (alpha(0) * C.col(2) - alpha(2) * C.col(0)) + (k.b * alpha(1)) * Calpha;
  CE.col(2) = s0 * C.col(2) + k.a * (alpha(1) * C.col(0) - alpha(0) * C.col(1)) + (k.b * alpha(2)) * Calpha;
  const Matrix3d C_new = rotate_about_z(ce, se, CE);
  if (orthonormalize) {
    // First-order orthonormality correction, Groves (5.79): C <- 1.5 C - 0.5 C C^T C.
    // Rounding in the product biases the determinant by ~1e-16 per step, which
    // over an hour at 100 Hz would mis-scale the specific force by 4e-11 of g;
    // the exact factors (Rodrigues, Earth rotation) add nothing to it, so
    // correcting every few steps (InsGnssFilter: kOrthonormalizeInterval) keeps
    // |C C^T - I| at the rounding level.
    Matrix3d CCt;
    CCt.noalias() = C_new * C_new.transpose();
    s.C_b_e.noalias() = 1.5 * C_new;
    s.C_b_e.noalias() -= 0.5 * (CCt * C_new);
  } else {
    s.C_b_e = C_new;
  }

  // Specific force resolved in ECEF over the interval, dv_ib_e = C_bbar_e dv_ib_b with
  // C_bbar_e of average_attitude() (Groves (5.84) + the second-order Earth-rotation terms):
  //   C_bbar_e dv = C (dv + b a x dv + c a x (a x dv)) + Omega C (-dt/2 dv - dt/3 a x dv)
  //                 + dt^2/6 Omega Omega C dv
  const Vector3d& dv = inc.dv_ib_b;
  const Vector3d axdv = alpha.cross(dv);
  const Vector3d u = dv + k.b * axdv + k.c * alpha.cross(axdv);
  const Vector3d w = (-0.5 * dt) * dv - (dt * (1.0 / 3.0)) * axdv;
  const Vector3d Cw = old.C_b_e * w;
  const Vector3d Cdv = old.C_b_e * dv;
  const Vector3d dv_ib_e = old.C_b_e * u + omega_times(Cw + (dt * dt * (1.0 / 6.0)) * omega_times(Cdv));

  // Velocity: v(+) = v(-) + (f + g - 2 Omega_ie v(-)) dt
  s.v_eb_e = old.v_eb_e + dv_ib_e + (gravity_ecef(old.r_eb_e) - 2.0 * omega_times(old.v_eb_e)) * dt;
  // Position: trapezoidal
  s.r_eb_e = old.r_eb_e + 0.5 * dt * (old.v_eb_e + s.v_eb_e);
  return s;
}

}  // namespace navmc::nav
