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
  require(std::isfinite(m.accel_bias_tau) && m.accel_bias_tau > 0.0, "accel_bias_tau", "must be > 0 [s]");
  require(std::isfinite(m.gyro_bias_tau) && m.gyro_bias_tau > 0.0, "gyro_bias_tau", "must be > 0 [s]");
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
  m.G_g = p.G_g;
  return m;
}

LinearizationPoint linearization_point(const NavState& ins, const ImuIncrement& corrected, double dt,
                                       const Matrix3d& A_a, const Matrix3d& A_g, const Matrix3d& G_g) {
  LinearizationPoint p;
  p.C_b_e = ins.C_b_e;
  p.r_eb_e = ins.r_eb_e;
  p.f_ib_b = corrected.dv_ib_b / dt;
  p.w_ib_b = corrected.dtheta_ib_b / dt;
  p.A_a = A_a;
  p.A_g = A_g;
  p.G_g = G_g;
  return p;
}

Matrix3d gravity_gradient_model(const Vector3d& r_eb_e, GravityGradient model) {
  if (model == GravityGradient::full) return gravity_gradient_ecef(r_eb_e);
  // Groves 14.2.3 / docs/EQUATIONS.md "Error-state model": radial term only, F23 = (2 g0 / r_eS) u u^T.
  const Geodetic g = ecef_to_geodetic(r_eb_e);
  const double g0 = somigliana_gravity(g.latitude);
  const double r_eS = geocentric_surface_radius(g.latitude);
  const Vector3d u = r_eb_e.normalized();
  return (2.0 * g0 / r_eS) * (u * u.transpose());
}

template <int N>
ErrorDynamicsBlocks<N> error_dynamics_blocks(const DynamicsAverages& m, const ImuNoiseModel& imu,
                                             GravityGradient gravity, const StateLayout& L) {
  require_fits(L, N, "error_dynamics_blocks");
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
  const Matrix3d CA_g = m.C_b_e * m.A_g, CA_a = m.C_b_e * m.A_a;
  F.Fns.template block<3, 3>(ix::att, ix::bg - s0) = CA_g;  // F15 (bias part)
  F.Fns.template block<3, 3>(ix::vel, ix::ba - s0) = CA_a;  // F24 (bias part)
  if (L.gma >= 0) {  // the Gauss-Markov part of the bias enters as the bias does
    F.Fns.template block<3, 3>(ix::att, L.gmg - s0) = CA_g;
    F.Fns.template block<3, 3>(ix::vel, L.gma - s0) = CA_a;
  }
  // Column of the element (i, j) of a triad's matrix term: C^ A e_i u_j.
  auto product_column = [](const Matrix3d& A, const Eigen::Matrix<double, 3, 9>& Cu, int i, int j) {
    Vector3d c = Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += A(k, i) * Cu.col(3 * k + j);
    return c;
  };
  if (L.sa >= 0) {
    for (int j = 0; j < 3; ++j) {
      F.Fns.template block<3, 1>(ix::vel, L.sa - s0 + j) = product_column(m.A_a, m.Cf, j, j);  // scale factor
      F.Fns.template block<3, 1>(ix::att, L.sg - s0 + j) = product_column(m.A_g, m.Cw, j, j);
    }
  }
  if (L.ma >= 0) {
    for (int p = 0; p < 6; ++p) {
      const int i = offdiag_row[p], j = offdiag_col[p];
      F.Fns.template block<3, 1>(ix::vel, L.ma - s0 + p) = product_column(m.A_a, m.Cf, i, j);  // M_ij: e_i f_j
      F.Fns.template block<3, 1>(ix::att, L.mg - s0 + p) = product_column(m.A_g, m.Cw, i, j);
    }
  }
  if (L.gg >= 0)  // G_g (Groves (4.19)): the gyro error G_ij f_j, column e_i f_j
    for (int p = 0; p < 9; ++p)
      F.Fns.template block<3, 1>(ix::att, L.gg - s0 + p) = product_column(m.A_g, m.Cf, p / 3, p % 3);
  if ((m.G_g.array() != 0.0).any()) {
    // The applied G^_g corrects the gyro with f^, so an accelerometer error
    // df = A_a F_xa x_a makes the gyro error -A_g G^_g df: the attitude rows
    // of every accelerometer column gain -C^ B F_xa, B = A_g G^_g A_a.
    const Matrix3d B = m.A_g * m.G_g * m.A_a;
    const Matrix3d CB = -(m.C_b_e * B);
    F.Fns.template block<3, 3>(ix::att, ix::ba - s0) += CB;
    if (L.gma >= 0) F.Fns.template block<3, 3>(ix::att, L.gma - s0) += CB;
    if (L.sa >= 0)
      for (int j = 0; j < 3; ++j) F.Fns.template block<3, 1>(ix::att, L.sa - s0 + j) -= product_column(B, m.Cf, j, j);
    if (L.ma >= 0)
      for (int p = 0; p < 6; ++p)
        F.Fns.template block<3, 1>(ix::att, L.ma - s0 + p) -=
            product_column(B, m.Cf, offdiag_row[p], offdiag_col[p]);
  }
  // Sensor-state dynamics, seed (14), (15): 0 (random walk / constant) or -1/tau.
  if (L.gma >= 0) {
    F.fs.template segment<3>(L.gma - s0).setConstant(-1.0 / imu.accel_bias_tau);
    F.fs.template segment<3>(L.gmg - s0).setConstant(-1.0 / imu.gyro_bias_tau);
  }
  return F;
}

template <int N>
SquareMatrix<N> error_dynamics(const DynamicsAverages& m, const ImuNoiseModel& imu, GravityGradient gravity,
                               const StateLayout& L) {
  const ErrorDynamicsBlocks<N> b = error_dynamics_blocks<N>(m, imu, gravity, L);
  SquareMatrix<N> F = SquareMatrix<N>::Zero();
  F.template topLeftCorner<9, 9>() = b.Fnn;
  F.template topRightCorner<9, N - 9>() = b.Fns;
  F.template bottomRightCorner<N - 9, N - 9>().diagonal() = b.fs;
  return F;
}

template <int N>
NoiseDensityBlocks<N> noise_density_blocks(const Matrix3d& C_b_e, const Matrix3d& A_a, const Matrix3d& A_g,
                                           const ImuNoiseModel& imu, const StateLayout& L) {
  require_fits(L, N, "noise_density_blocks");
  constexpr int s0 = 9;
  NoiseDensityBlocks<N> Qc;
  // G w: attitude <- C^ A_g w_g, velocity <- C^ A_a w_a (seed (16) noise input)
  const Matrix3d G_g = C_b_e * A_g;
  const Matrix3d G_a = C_b_e * A_a;
  Qc.att.noalias() = G_g * imu.gyro_noise.cwiseAbs2().asDiagonal() * G_g.transpose();
  Qc.vel.noalias() = G_a * imu.accel_noise.cwiseAbs2().asDiagonal() * G_a.transpose();
  Qc.att = Qc.att.template selfadjointView<Eigen::Upper>();
  Qc.vel = Qc.vel.template selfadjointView<Eigen::Upper>();
  Qc.sensor.template segment<3>(ix::ba - s0) = imu.accel_bias_psd;
  Qc.sensor.template segment<3>(ix::bg - s0) = imu.gyro_bias_psd;
  if (L.gma >= 0) {
    Qc.sensor.template segment<3>(L.gma - s0) = gauss_markov_psd(imu.accel_bias_gm_sigma, imu.accel_bias_tau);
    Qc.sensor.template segment<3>(L.gmg - s0) = gauss_markov_psd(imu.gyro_bias_gm_sigma, imu.gyro_bias_tau);
  }
  if (L.sa >= 0) {
    Qc.sensor.template segment<3>(L.sa - s0) = imu.accel_scale_psd;
    Qc.sensor.template segment<3>(L.sg - s0) = imu.gyro_scale_psd;
  }
  if (L.ma >= 0) {
    Qc.sensor.template segment<6>(L.ma - s0) = imu.accel_cross_psd;
    Qc.sensor.template segment<6>(L.mg - s0) = imu.gyro_cross_psd;
  }
  return Qc;  // G_g states: random constants
}

template <int N>
SquareMatrix<N> noise_density(const Matrix3d& C_b_e, const Matrix3d& A_a, const Matrix3d& A_g,
                              const ImuNoiseModel& imu, const StateLayout& L) {
  const NoiseDensityBlocks<N> b = noise_density_blocks<N>(C_b_e, A_a, A_g, imu, L);
  SquareMatrix<N> Qc = SquareMatrix<N>::Zero();
  Qc.template block<3, 3>(ix::att, ix::att) = b.att;
  Qc.template block<3, 3>(ix::vel, ix::vel) = b.vel;
  Qc.template bottomRightCorner<N - 9, N - 9>().diagonal() = b.sensor;
  return Qc;
}

ImuErrorEstimate propagate_applied_estimate(const ImuErrorEstimate& applied, const ImuNoiseModel& imu, double dt) {
  ImuErrorEstimate e = applied;
  e.b_a_gm *= std::exp(-dt / imu.accel_bias_tau);
  e.b_g_gm *= std::exp(-dt / imu.gyro_bias_tau);
  return e;
}

#define NAVMC_ERROR_MODEL_INSTANTIATE(N)                                                                       \
  template SquareMatrix<N> error_dynamics<N>(const DynamicsAverages&, const ImuNoiseModel&, GravityGradient,  \
                                             const StateLayout&);                                             \
  template ErrorDynamicsBlocks<N> error_dynamics_blocks<N>(const DynamicsAverages&, const ImuNoiseModel&,      \
                                                           GravityGradient, const StateLayout&);              \
  template NoiseDensityBlocks<N> noise_density_blocks<N>(const Matrix3d&, const Matrix3d&, const Matrix3d&,    \
                                                         const ImuNoiseModel&, const StateLayout&);           \
  template SquareMatrix<N> noise_density<N>(const Matrix3d&, const Matrix3d&, const Matrix3d&,                 \
                                            const ImuNoiseModel&, const StateLayout&);
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_ERROR_MODEL_INSTANTIATE)
#undef NAVMC_ERROR_MODEL_INSTANTIATE

// ---------------------------------------------------------------------------
// Dense discretization (the reference forms; error_model.hpp)

namespace {

// Bounded storage: run-time size, fixed maximum, no heap.
using DenseN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStateCapacity, kMaxStateCapacity>;
using Dense2N = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kMaxStateCapacity, 2 * kMaxStateCapacity>;

void require_square(Eigen::Index rows, Eigen::Index cols, Eigen::Index max, const char* what) {
  if (rows != cols || rows < 1 || rows > max)
    throw std::invalid_argument(std::string(what) + ": a square matrix of 1 to " + std::to_string(max) +
                                " rows is required, got " + std::to_string(rows) + " x " + std::to_string(cols));
}

double norm_1(const Dense2N& A) { return A.cwiseAbs().colwise().sum().maxCoeff(); }

// exp(A) in place, A square of at most 2 kMaxStateCapacity rows.
void expm_in_place(Dense2N& E) {
  const Eigen::Index m = E.rows();
  const double norm = norm_1(E);  // ||A||_1
  int s = 0;
  if (norm > 0.5) {
    int e = 0;
    std::frexp(norm / 0.5, &e);  // norm / 0.5 = m 2^e, m in [0.5, 1)
    s = e;
  }
  const Dense2N X = E * std::ldexp(1.0, -s);
  E = Dense2N::Identity(m, m) + X;
  Dense2N term = X;
  Dense2N next(m, m);
  for (int k = 2; k <= 30; ++k) {
    next.noalias() = term * X;
    term = next / static_cast<double>(k);
    E += term;
    if (norm_1(term) <= 1e-17 * norm_1(E)) break;
  }
  for (int i = 0; i < s; ++i) {
    next.noalias() = E * E;
    E = next;
  }
}

}  // namespace

namespace detail {

void expm(Eigen::Ref<const Eigen::MatrixXd> A, Eigen::Ref<Eigen::MatrixXd> E) {
  require_square(A.rows(), A.cols(), 2 * kMaxStateCapacity, "expm");
  Dense2N B = A;
  expm_in_place(B);
  E = B;
}

void van_loan(Eigen::Ref<const Eigen::MatrixXd> F, Eigen::Ref<const Eigen::MatrixXd> Qc, double dt,
              Eigen::Ref<Eigen::MatrixXd> Phi, Eigen::Ref<Eigen::MatrixXd> Q) {
  require_square(F.rows(), F.cols(), kMaxStateCapacity, "van_loan");
  const Eigen::Index n = F.rows();
  Dense2N B = Dense2N::Zero(2 * n, 2 * n);
  B.topLeftCorner(n, n) = -F * dt;
  B.topRightCorner(n, n) = Qc * dt;
  B.bottomRightCorner(n, n) = F.transpose() * dt;
  expm_in_place(B);
  const DenseN P = B.bottomRightCorner(n, n).transpose();
  const DenseN B12 = B.topRightCorner(n, n);
  DenseN PB(n, n);
  PB.noalias() = P * B12;
  Phi = P;
  Q = PB.selfadjointView<Eigen::Upper>();
}

void trapezoidal_noise(Eigen::Ref<const Eigen::MatrixXd> Phi, Eigen::Ref<const Eigen::MatrixXd> Qc, double dt,
                       Eigen::Ref<Eigen::MatrixXd> Q) {
  require_square(Phi.rows(), Phi.cols(), kMaxStateCapacity, "trapezoidal_noise");
  const DenseN P = Phi, C = Qc;
  DenseN PC(P.rows(), P.rows()), R(P.rows(), P.rows());
  PC.noalias() = P * C;
  R.noalias() = PC * P.transpose();
  R += C;
  R *= 0.5 * dt;
  Q = R;
}

void discretize(Eigen::Ref<const Eigen::MatrixXd> F, Eigen::Ref<const Eigen::MatrixXd> Qc, double dt,
                Discretization method, Eigen::Ref<Eigen::MatrixXd> Phi, Eigen::Ref<Eigen::MatrixXd> Q) {
  if (method == Discretization::van_loan) return van_loan(F, Qc, dt, Phi, Q);
  require_square(F.rows(), F.cols(), kMaxStateCapacity, "discretize");
  const Eigen::Index n = F.rows();
  if (method == Discretization::first_order) {
    Phi = DenseN::Identity(n, n) + F * dt;  // seed (27)
    Q = Qc * dt;                            // seed (28)
    return;
  }
  // trapezoidal
  const DenseN Fdt = F * dt;
  DenseN F2(n, n);
  F2.noalias() = Fdt * Fdt;
  DenseN P = DenseN::Identity(n, n) + Fdt;
  P += 0.5 * F2;  // second-order Taylor of exp(F dt)
  Phi = P;
  trapezoidal_noise(P, Qc, dt, Q);  // seed (29)
}

}  // namespace detail

}  // namespace navmc::nav
