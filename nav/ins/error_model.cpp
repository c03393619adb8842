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
ErrorDynamicsBlocks<N> error_dynamics_blocks(const DynamicsAverages& m, const ImuNoiseModel& imu,
                                             GravityGradient gravity) {
  static_assert(N == 15 || N == 21 || N == 33, "the error state has 15, 21 or 33 elements");
  constexpr int s0 = 9;  // first sensor state: column j of Fns is state s0 + j
  ErrorDynamicsBlocks<N> F;
  // Omega_ie = w_ie [e_z x]: only two non-zero elements.
  const double w = wgs84::omega_ie;
  // seed (16), Groves 14.2.3 in ECEF, signs of error_state.hpp
  F.Fnn(ix::att + 0, ix::att + 1) = w;  // F11 = -Omega_ie
  F.Fnn(ix::att + 1, ix::att + 0) = -w;
  F.Fnn.template block<3, 3>(ix::vel, ix::att) = -skew(m.f_ib_e);  // F21
  F.Fnn(ix::vel + 0, ix::vel + 1) = 2.0 * w;                        // F22 = -2 Omega_ie
  F.Fnn(ix::vel + 1, ix::vel + 0) = -2.0 * w;
  F.Fnn.template block<3, 3>(ix::vel, ix::pos) = gravity_gradient_model(m.r_eb_e, gravity);  // F23
  F.Fnn.template block<3, 3>(ix::pos, ix::vel) = Matrix3d::Identity();                        // F32
  // Sensor columns: C^ A F_x (seed (12), (13)), written via the averages of
  // C^.col(k) u_j so that block averages stay exact:
  // C^ A e_i u_j = sum_k A(k, i) C^.col(k) u_j.
  F.Fns.template block<3, 3>(ix::att, ix::bg - s0).noalias() = m.C_b_e * m.A_g;  // F15 (bias part)
  F.Fns.template block<3, 3>(ix::vel, ix::ba - s0).noalias() = m.C_b_e * m.A_a;  // F24 (bias part)
  if constexpr (N >= 21) {
    for (int j = 0; j < 3; ++j) {
      Vector3d ca = Vector3d::Zero(), cg = Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        ca += m.A_a(k, j) * m.Cf.col(3 * k + j);
        cg += m.A_g(k, j) * m.Cw.col(3 * k + j);
      }
      F.Fns.template block<3, 1>(ix::vel, ix::sa - s0 + j) = ca;  // scale factor: e_j f_j
      F.Fns.template block<3, 1>(ix::att, ix::sg - s0 + j) = cg;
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
      F.Fns.template block<3, 1>(ix::vel, ix::ma - s0 + p) = ca;  // cross-coupling M_ij: e_i f_j
      F.Fns.template block<3, 1>(ix::att, ix::mg - s0 + p) = cg;
    }
  }
  // Sensor-state dynamics, seed (14), (15): 0 (random walk / constant) or -1/tau.
  if (imu.accel_bias_model == BiasModel::gauss_markov)
    F.fs.template segment<3>(ix::ba - s0).setConstant(-1.0 / imu.accel_bias_tau);
  if (imu.gyro_bias_model == BiasModel::gauss_markov)
    F.fs.template segment<3>(ix::bg - s0).setConstant(-1.0 / imu.gyro_bias_tau);
  return F;
}

template <int N>
SquareMatrix<N> error_dynamics(const DynamicsAverages& m, const ImuNoiseModel& imu, GravityGradient gravity) {
  const ErrorDynamicsBlocks<N> b = error_dynamics_blocks<N>(m, imu, gravity);
  SquareMatrix<N> F = SquareMatrix<N>::Zero();
  F.template topLeftCorner<9, 9>() = b.Fnn;
  F.template topRightCorner<9, N - 9>() = b.Fns;
  F.template bottomRightCorner<N - 9, N - 9>().diagonal() = b.fs;
  return F;
}

template <int N>
NoiseDensityBlocks<N> noise_density_blocks(const Matrix3d& C_b_e, const Matrix3d& A_a, const Matrix3d& A_g,
                                           const ImuNoiseModel& imu) {
  static_assert(N == 15 || N == 21 || N == 33, "the error state has 15, 21 or 33 elements");
  constexpr int s0 = 9;
  NoiseDensityBlocks<N> Qc;
  // G w: attitude <- C^ A_g w_g, velocity <- C^ A_a w_a (seed (16) noise input)
  const Matrix3d G_g = C_b_e * A_g;
  const Matrix3d G_a = C_b_e * A_a;
  Qc.att.noalias() = G_g * imu.gyro_noise.cwiseAbs2().asDiagonal() * G_g.transpose();
  Qc.vel.noalias() = G_a * imu.accel_noise.cwiseAbs2().asDiagonal() * G_a.transpose();
  Qc.att = Qc.att.template selfadjointView<Eigen::Upper>();
  Qc.vel = Qc.vel.template selfadjointView<Eigen::Upper>();
  Qc.sensor.template segment<3>(ix::ba - s0) = accel_bias_driving_psd(imu);
  Qc.sensor.template segment<3>(ix::bg - s0) = gyro_bias_driving_psd(imu);
  if constexpr (N >= 21) {
    Qc.sensor.template segment<3>(ix::sa - s0) = imu.accel_scale_psd;
    Qc.sensor.template segment<3>(ix::sg - s0) = imu.gyro_scale_psd;
  }
  if constexpr (N >= 33) {
    Qc.sensor.template segment<6>(ix::ma - s0) = imu.accel_cross_psd;
    Qc.sensor.template segment<6>(ix::mg - s0) = imu.gyro_cross_psd;
  }
  return Qc;
}

template <int N>
SquareMatrix<N> noise_density(const Matrix3d& C_b_e, const Matrix3d& A_a, const Matrix3d& A_g,
                              const ImuNoiseModel& imu) {
  const NoiseDensityBlocks<N> b = noise_density_blocks<N>(C_b_e, A_a, A_g, imu);
  SquareMatrix<N> Qc = SquareMatrix<N>::Zero();
  Qc.template block<3, 3>(ix::att, ix::att) = b.att;
  Qc.template block<3, 3>(ix::vel, ix::vel) = b.vel;
  Qc.template bottomRightCorner<N - 9, N - 9>().diagonal() = b.sensor;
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
template ErrorDynamicsBlocks<15> error_dynamics_blocks<15>(const DynamicsAverages&, const ImuNoiseModel&,
                                                           GravityGradient);
template ErrorDynamicsBlocks<21> error_dynamics_blocks<21>(const DynamicsAverages&, const ImuNoiseModel&,
                                                           GravityGradient);
template ErrorDynamicsBlocks<33> error_dynamics_blocks<33>(const DynamicsAverages&, const ImuNoiseModel&,
                                                           GravityGradient);
template NoiseDensityBlocks<15> noise_density_blocks<15>(const Matrix3d&, const Matrix3d&, const Matrix3d&,
                                                         const ImuNoiseModel&);
template NoiseDensityBlocks<21> noise_density_blocks<21>(const Matrix3d&, const Matrix3d&, const Matrix3d&,
                                                         const ImuNoiseModel&);
template NoiseDensityBlocks<33> noise_density_blocks<33>(const Matrix3d&, const Matrix3d&, const Matrix3d&,
                                                         const ImuNoiseModel&);
template SquareMatrix<15> noise_density<15>(const Matrix3d&, const Matrix3d&, const Matrix3d&, const ImuNoiseModel&);
template SquareMatrix<21> noise_density<21>(const Matrix3d&, const Matrix3d&, const Matrix3d&, const ImuNoiseModel&);
template SquareMatrix<33> noise_density<33>(const Matrix3d&, const Matrix3d&, const Matrix3d&, const ImuNoiseModel&);

}  // namespace navmc::nav
