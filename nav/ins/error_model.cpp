#include "nav/ins/error_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"

namespace navmc::nav {

namespace {

void require(bool ok, const char* member, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ImuNoiseModel.") + member + ": " + what);
}

template <class V>
bool non_negative(const V& v) {
  return v.allFinite() && (v.array() >= 0.0).all();
}

}  // namespace

void validate(const ImuNoiseModel& m) {
  require(non_negative(m.accel_noise), "accel_noise", "must be finite and >= 0");
  require(non_negative(m.gyro_noise), "gyro_noise", "must be finite and >= 0");
  require(non_negative(m.accel_bias_psd), "accel_bias_psd", "must be finite and >= 0");
  require(non_negative(m.gyro_bias_psd), "gyro_bias_psd", "must be finite and >= 0");
  require(non_negative(m.accel_bias_gm_sigma), "accel_bias_gm_sigma", "must be finite and >= 0");
  require(non_negative(m.gyro_bias_gm_sigma), "gyro_bias_gm_sigma", "must be finite and >= 0");
  require(non_negative(m.accel_scale_psd), "accel_scale_psd", "must be finite and >= 0");
  require(non_negative(m.gyro_scale_psd), "gyro_scale_psd", "must be finite and >= 0");
  require(non_negative(m.accel_cross_psd), "accel_cross_psd", "must be finite and >= 0");
  require(non_negative(m.gyro_cross_psd), "gyro_cross_psd", "must be finite and >= 0");
  if (m.accel_bias_model == BiasModel::gauss_markov)
    require(std::isfinite(m.accel_bias_tau) && m.accel_bias_tau > 0.0, "accel_bias_tau", "must be > 0 [s]");
  if (m.gyro_bias_model == BiasModel::gauss_markov)
    require(std::isfinite(m.gyro_bias_tau) && m.gyro_bias_tau > 0.0, "gyro_bias_tau", "must be > 0 [s]");
}

Vector3d accel_bias_driving_psd(const ImuNoiseModel& m) {
  if (m.accel_bias_model == BiasModel::gauss_markov)
    return (2.0 / m.accel_bias_tau) * m.accel_bias_gm_sigma.cwiseAbs2() + m.accel_bias_psd;  // 2 sigma^2 / tau (+ q)
  return m.accel_bias_psd;
}

Vector3d gyro_bias_driving_psd(const ImuNoiseModel& m) {
  if (m.gyro_bias_model == BiasModel::gauss_markov)
    return (2.0 / m.gyro_bias_tau) * m.gyro_bias_gm_sigma.cwiseAbs2() + m.gyro_bias_psd;
  return m.gyro_bias_psd;
}

DynamicsAverages averages_at(const LinearizationPoint& p) {
  DynamicsAverages m;
  m.C_b_e = p.C_b_e;
  m.f_ib_e = p.C_b_e * p.f_ib_b;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) {
      m.Cf.col(3 * k + j) = p.C_b_e.col(k) * p.f_ib_b(j);
      m.Cw.col(3 * k + j) = p.C_b_e.col(k) * p.w_ib_b(j);
    }
  m.r_eb_e = p.r_eb_e;
  m.A_a = p.A_a;
  m.A_g = p.A_g;
  return m;
}

LinearizationPoint linearization_point(const NavState& ins, const ImuIncrement& corrected, double dt,
                                       const Matrix3d& A_a, const Matrix3d& A_g) {
  LinearizationPoint p;
  p.C_b_e = ins.C_b_e;
  p.r_eb_e = ins.r_eb_e;
  p.f_ib_b = corrected.dv_ib_b / dt;
  p.w_ib_b = corrected.dtheta_ib_b / dt;
  p.A_a = A_a;
  p.A_g = A_g;
  return p;
}

Matrix3d gravity_gradient_model(const Vector3d& r_eb_e, GravityGradient model) {
  if (model == GravityGradient::full) return gravity_gradient_ecef(r_eb_e);
  // Groves 14.2.3 / EQUATIONS.md "Error-state model": radial term only, F23 = (2 g0 / r_eS) u u^T.
  const Geodetic g = ecef_to_geodetic(r_eb_e);
  const double g0 = somigliana_gravity(g.latitude);
  const double r_eS = geocentric_surface_radius(g.latitude);
  const Vector3d u = r_eb_e.normalized();
  return (2.0 * g0 / r_eS) * (u * u.transpose());
}

template <int N>
SquareMatrix<N> error_dynamics(const DynamicsAverages& m, const ImuNoiseModel& imu, GravityGradient gravity) {
  static_assert(N == 15 || N == 21 || N == 33, "the error state has 15, 21 or 33 elements");
  SquareMatrix<N> F = SquareMatrix<N>::Zero();
  const Matrix3d Omega_ie = Omega_ie_e();
  // seed (16), Groves 14.2.3 in ECEF, signs of error_state.hpp
  F.template block<3, 3>(ix::att, ix::att) = -Omega_ie;                                   // F11
  F.template block<3, 3>(ix::vel, ix::att) = -skew(m.f_ib_e);                             // F21
  F.template block<3, 3>(ix::vel, ix::vel) = -2.0 * Omega_ie;                             // F22
  F.template block<3, 3>(ix::vel, ix::pos) = gravity_gradient_model(m.r_eb_e, gravity);  // F23
  F.template block<3, 3>(ix::pos, ix::vel) = Matrix3d::Identity();                         // F32
  // Sensor columns: C^ A F_x (seed (12), (13)), written via the averages of
  // C^.col(k) u_j so that block averages stay exact:
  // C^ A e_i u_j = sum_k A(k, i) C^.col(k) u_j.
  F.template block<3, 3>(ix::att, ix::bg).noalias() = m.C_b_e * m.A_g;  // F15 (bias part)
  F.template block<3, 3>(ix::vel, ix::ba).noalias() = m.C_b_e * m.A_a;  // F24 (bias part)
  if constexpr (N >= 21) {
    for (int j = 0; j < 3; ++j) {
      Vector3d ca = Vector3d::Zero(), cg = Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        ca += m.A_a(k, j) * m.Cf.col(3 * k + j);
        cg += m.A_g(k, j) * m.Cw.col(3 * k + j);
      }
      F.template block<3, 1>(ix::vel, ix::sa + j) = ca;  // scale factor: e_j f_j
      F.template block<3, 1>(ix::att, ix::sg + j) = cg;
    }
  }
  if constexpr (N >= 33) {
    for (int p = 0; p < 6; ++p) {
      const int i = offdiag_row[p], j = offdiag_col[p];
      Vector3d ca = Vector3d::Zero(), cg = Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        ca += m.A_a(k, i) * m.Cf.col(3 * k + j);
        cg += m.A_g(k, i) * m.Cw.col(3 * k + j);
      }
      F.template block<3, 1>(ix::vel, ix::ma + p) = ca;  // cross-coupling M_ij: e_i f_j
      F.template block<3, 1>(ix::att, ix::mg + p) = cg;
    }
  }
  // Sensor-state dynamics, seed (14), (15): 0 (random walk / constant) or -1/tau.
  if (imu.accel_bias_model == BiasModel::gauss_markov)
    F.template block<3, 3>(ix::ba, ix::ba).diagonal().setConstant(-1.0 / imu.accel_bias_tau);
  if (imu.gyro_bias_model == BiasModel::gauss_markov)
    F.template block<3, 3>(ix::bg, ix::bg).diagonal().setConstant(-1.0 / imu.gyro_bias_tau);
  return F;
}

template <int N>
SquareMatrix<N> noise_density(const Matrix3d& C_b_e, const Matrix3d& A_a, const Matrix3d& A_g,
                              const ImuNoiseModel& imu) {
  static_assert(N == 15 || N == 21 || N == 33, "the error state has 15, 21 or 33 elements");
  SquareMatrix<N> Qc = SquareMatrix<N>::Zero();
  // G w: attitude <- C^ A_g w_g, velocity <- C^ A_a w_a (seed (16) noise input)
  const Matrix3d G_g = C_b_e * A_g;
  const Matrix3d G_a = C_b_e * A_a;
  Qc.template block<3, 3>(ix::att, ix::att).noalias() =
      G_g * imu.gyro_noise.cwiseAbs2().asDiagonal() * G_g.transpose();
  Qc.template block<3, 3>(ix::vel, ix::vel).noalias() =
      G_a * imu.accel_noise.cwiseAbs2().asDiagonal() * G_a.transpose();
  Qc.template block<3, 3>(ix::ba, ix::ba).diagonal() = accel_bias_driving_psd(imu);
  Qc.template block<3, 3>(ix::bg, ix::bg).diagonal() = gyro_bias_driving_psd(imu);
  if constexpr (N >= 21) {
    Qc.template block<3, 3>(ix::sa, ix::sa).diagonal() = imu.accel_scale_psd;
    Qc.template block<3, 3>(ix::sg, ix::sg).diagonal() = imu.gyro_scale_psd;
  }
  if constexpr (N >= 33) {
    Qc.template block<6, 6>(ix::ma, ix::ma).diagonal() = imu.accel_cross_psd;
    Qc.template block<6, 6>(ix::mg, ix::mg).diagonal() = imu.gyro_cross_psd;
  }
  Qc = Qc.template selfadjointView<Eigen::Upper>();
  return Qc;
}

ImuErrorEstimate propagate_applied_estimate(const ImuErrorEstimate& applied, const ImuNoiseModel& imu, double dt) {
  ImuErrorEstimate e = applied;
  if (imu.accel_bias_model == BiasModel::gauss_markov) e.b_a *= std::exp(-dt / imu.accel_bias_tau);
  if (imu.gyro_bias_model == BiasModel::gauss_markov) e.b_g *= std::exp(-dt / imu.gyro_bias_tau);
  return e;
}

template SquareMatrix<15> error_dynamics<15>(const DynamicsAverages&, const ImuNoiseModel&, GravityGradient);
template SquareMatrix<21> error_dynamics<21>(const DynamicsAverages&, const ImuNoiseModel&, GravityGradient);
template SquareMatrix<33> error_dynamics<33>(const DynamicsAverages&, const ImuNoiseModel&, GravityGradient);
template SquareMatrix<15> noise_density<15>(const Matrix3d&, const Matrix3d&, const Matrix3d&, const ImuNoiseModel&);
template SquareMatrix<21> noise_density<21>(const Matrix3d&, const Matrix3d&, const Matrix3d&, const ImuNoiseModel&);
template SquareMatrix<33> noise_density<33>(const Matrix3d&, const Matrix3d&, const Matrix3d&, const ImuNoiseModel&);

}  // namespace navmc::nav
