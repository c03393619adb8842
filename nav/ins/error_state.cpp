#include "nav/ins/error_state.hpp"

#include <Eigen/LU>

#include "nav/core/rotation.hpp"

namespace navmc::nav {

NavError nav_error(const NavState& estimate, const NavState& reference) {
  NavError dx;
  // C_est = exp(dpsi) C_ref  =>  dpsi = log(C_est C_ref^T)
  dx.segment<3>(ix::att) = log_so3(estimate.C_b_e * reference.C_b_e.transpose());
  dx.segment<3>(ix::vel) = estimate.v_eb_e - reference.v_eb_e;
  dx.segment<3>(ix::pos) = estimate.r_eb_e - reference.r_eb_e;
  return dx;
}

NavState remove_nav_error(const NavState& estimate, const NavError& dx) {
  NavState s;
  s.C_b_e = exp_so3(-dx.segment<3>(ix::att)) * estimate.C_b_e;
  s.v_eb_e = estimate.v_eb_e - dx.segment<3>(ix::vel);
  s.r_eb_e = estimate.r_eb_e - dx.segment<3>(ix::pos);
  return s;
}

Matrix3d sensor_correction_matrix(const Matrix3d& M) {
  return (Matrix3d::Identity() + M).inverse();
}

ImuIncrement correct_increment(const ImuIncrement& measured, const Vector3d& b_a, const Vector3d& b_g,
                               const Matrix3d& A_a, const Matrix3d& A_g, double dt, const Matrix3d* G_g) {
  ImuIncrement c;
  c.dv_ib_b.noalias() = A_a * (measured.dv_ib_b - b_a * dt);  // inverse of seed (4)
  if (G_g) {
    const Vector3d gyro = measured.dtheta_ib_b - b_g * dt - *G_g * c.dv_ib_b;  // Groves (4.19)
    c.dtheta_ib_b.noalias() = A_g * gyro;
  } else {
    c.dtheta_ib_b.noalias() = A_g * (measured.dtheta_ib_b - b_g * dt);
  }
  return c;
}

ImuIncrement correct_increment(const ImuIncrement& measured, const ImuErrorEstimate& e, double dt) {
  return correct_increment(measured, e.accel_bias(), e.gyro_bias(), sensor_correction_matrix(e.M_a),
                           sensor_correction_matrix(e.M_g), dt, &e.G_g);
}

}  // namespace navmc::nav
