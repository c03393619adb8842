// Error-state dynamics of the ECEF INS (seed (16), Groves 14.2.3), the noise
// model the filter believes, and the discretization to Phi and Q
// (seed (27)-(29), Van Loan).
//
// Continuous model  dx' = F dx + G w,  E[w w^T] = Qw delta(t),  Qc = G Qw G^T.
// With the conventions of error_state.hpp (errors "estimated minus true",
// residual sensor states, A = (I + M^)^-1):
//   F11 = -Omega_ie                             (attitude <- attitude)
//   F15 = C^_b_e A_g F_xg(w^)                   (attitude <- gyro states)
//   F21 = -[(C^_b_e f^_ib_b) x]                 (velocity <- attitude)
//   F22 = -2 Omega_ie                           (Coriolis)
//   F23 = d g / d r (gravity gradient, full J2 + centrifugal Jacobian by
//         default, or Groves' radial (2 g0 / r_eS) u u^T)
//   F24 = C^_b_e A_a F_xa(f^)                   (velocity <- accelerometer states)
//   F32 = I
//   F15 also has C^ A_g for the gyro Gauss-Markov states and C^ A_g F_G(f^)
//   for G_g (column for G_ij: e_i f_j); F24 C^ A_a for the accelerometer
//   Gauss-Markov states. With an applied G^_g (estimated G_g), the gyro
//   correction uses the corrected specific force, so the attitude error also
//   follows the accelerometer states: -C^ A_g G^_g A_a F_xa(f^).
//   sensor blocks: 0 (random walk / random constant) or -I / tau
//   (first-order Gauss-Markov bias states, seed (14), (15)).
//   F_xa(f) = [I, diag(f), offdiag(f)] restricted to the state set: column for
//   M_ij (i != j) is e_i f_j. A = I when no scale-factor / cross-coupling
//   estimate is applied, which is F_xa of docs/EQUATIONS.md exactly; with a non-zero
//   M^ the factor A keeps F the exact Jacobian of the corrected mechanization.
//   G: attitude <- C^ A_g w_g, velocity <- C^ A_a w_a, sensor states <- their
//   driving noise (Gauss-Markov driving PSD 2 sigma^2 / tau).
// Which sensor blocks exist, and where, is the StateLayout (error_state.hpp);
// the functions below take it, defaulting to the plain state set of N states.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "nav/core/cpu.hpp"
#include "nav/ins/error_state.hpp"

namespace navmc::nav {

/// How a filter models the in-run bias (a scenario's filter.bias_model).
enum class BiasModel {
  random_walk,   // one state per axis, b' = w, driving PSD q (q = 0: random constant)
  gauss_markov,  // two states per axis: b = b_c + b_gm, b_c' = w_c (PSD q), b_gm' = -b_gm / tau + w_gm
                 // (driving PSD 2 sigma^2 / tau): 6 more states (StateLayout::gma, gmg)
};

enum class Discretization {
  first_order,  // Phi = I + F dt (seed 27), Q = Qc dt (seed 28)
  trapezoidal,  // Phi = I + F dt + (F dt)^2 / 2, Q = (Phi Qc Phi^T + Qc) dt / 2 (seed 29)
  van_loan,     // exact Phi = exp(F dt) and Q = int Phi Qc Phi^T (Van Loan 1978)
};

enum class GravityGradient {
  full,    // exact Jacobian of the J2 + centrifugal gravity (nav::gravity_gradient_ecef)
  radial,  // Groves: (2 g0 / r_eS) u u^T, g0 = somigliana_gravity(L), r_eS = geocentric_surface_radius(L)
};

/// What the filter believes about the IMU noise and the evolution of its
/// errors. All SI. Each triad's vectors are per body axis x, y, z.
struct ImuNoiseModel {
  Vector3d accel_noise = Vector3d::Zero();  // VRW root-PSD [m/s/sqrt(s)] (= m/s^1.5)
  Vector3d gyro_noise = Vector3d::Zero();   // ARW root-PSD [rad/sqrt(s)]
  // Driving PSD of the bias states [(m/s^2)^2/s], [(rad/s)^2/s]: the bias
  // random walk (0: random constant), plus whatever stands in for unmodelled
  // in-run terms (engine/beliefs.cpp).
  Vector3d accel_bias_psd = Vector3d::Zero();
  Vector3d gyro_bias_psd = Vector3d::Zero();
  // The Gauss-Markov bias states, when the layout has them (StateLayout::gma, gmg).
  double accel_bias_tau = 3600.0;              // Gauss-Markov correlation time [s] (> 0)
  double gyro_bias_tau = 3600.0;               // Gauss-Markov correlation time [s] (> 0)
  Vector3d accel_bias_gm_sigma = Vector3d::Zero();  // Gauss-Markov steady sigma [m/s^2]
  Vector3d gyro_bias_gm_sigma = Vector3d::Zero();   // Gauss-Markov steady sigma [rad/s]
  Vector3d accel_scale_psd = Vector3d::Zero();      // scale-factor random-walk PSD [1/s] (0: random constant)
  Vector3d gyro_scale_psd = Vector3d::Zero();       // [1/s]
  Eigen::Matrix<double, 6, 1> accel_cross_psd = Eigen::Matrix<double, 6, 1>::Zero();  // cross-coupling RW PSD [1/s]
  Eigen::Matrix<double, 6, 1> gyro_cross_psd = Eigen::Matrix<double, 6, 1>::Zero();   // [1/s]
};

/// Throws std::invalid_argument naming the member if a value is not usable
/// (negative PSD or sigma, non-positive tau, NaN).
void validate(const ImuNoiseModel& imu);

/// Driving PSD of a first-order Gauss-Markov state of steady sigma and
/// correlation time tau: 2 sigma^2 / tau (seed (15)).
inline Vector3d gauss_markov_psd(const Vector3d& sigma, double tau) { return (2.0 / tau) * sigma.cwiseAbs2(); }

template <int N>
using SquareMatrix = Eigen::Matrix<double, N, N>;

/// The estimated quantities F and G are evaluated at (instantaneous values).
struct LinearizationPoint {
  Matrix3d C_b_e = Matrix3d::Identity();  // C^_b_e
  Vector3d r_eb_e = Vector3d::Zero();     // r^_eb_e [m]
  Vector3d f_ib_b = Vector3d::Zero();     // corrected specific force f^_ib_b [m/s^2]
  Vector3d w_ib_b = Vector3d::Zero();     // corrected angular rate w^_ib_b [rad/s]
  Matrix3d A_a = Matrix3d::Identity();    // (I + M^_a)^-1 of the applied estimate
  Matrix3d A_g = Matrix3d::Identity();    // (I + M^_g)^-1
  Matrix3d G_g = Matrix3d::Zero();        // applied g-sensitivity estimate G^_g [rad/s per m/s^2]
};

/// Time averages over an interval of everything F is linear in, so that the
/// average F over the interval (the first Magnus term of Phi) is F built from
/// them. Instantaneous values give the instantaneous F.
struct DynamicsAverages {
  Matrix3d C_b_e = Matrix3d::Identity();                          // mean C^_b_e
  Vector3d f_ib_e = Vector3d::Zero();                             // mean C^_b_e f^_ib_b [m/s^2]
  Eigen::Matrix<double, 3, 9> Cf = Eigen::Matrix<double, 3, 9>::Zero();  // col 3k+j: mean C^.col(k) f^_j [m/s^2]
  Eigen::Matrix<double, 3, 9> Cw = Eigen::Matrix<double, 3, 9>::Zero();  // col 3k+j: mean C^.col(k) w^_j [rad/s]
  Vector3d r_eb_e = Vector3d::Zero();                             // position of the gravity gradient [m]
  Matrix3d A_a = Matrix3d::Identity();                            // (I + M^_a)^-1
  Matrix3d A_g = Matrix3d::Identity();                            // (I + M^_g)^-1
  Matrix3d G_g = Matrix3d::Zero();                                // applied G^_g [rad/s per m/s^2]
};

/// The averages of a single point (instantaneous F).
DynamicsAverages averages_at(const LinearizationPoint& p);

/// Point of an INS state and the corrected increment over dt.
LinearizationPoint linearization_point(const NavState& ins, const ImuIncrement& corrected, double dt,
                                       const Matrix3d& A_a, const Matrix3d& A_g,
                                       const Matrix3d& G_g = Matrix3d::Zero());

/// F23: gravity gradient d g_b_e / d r_eb_e [1/s^2] of the chosen model.
Matrix3d gravity_gradient_model(const Vector3d& r_eb_e, GravityGradient model);

/// Continuous-time F (N x N) from averages (see the header comment).
/// Every function of this header that takes a layout L and a capacity N
/// throws std::invalid_argument when L does not fit N (require_fits): the
/// layout is always given, never defaulted.
template <int N>
SquareMatrix<N> error_dynamics(const DynamicsAverages& m, const ImuNoiseModel& imu, GravityGradient gravity,
                               const StateLayout& L);

/// Continuous-time F at a point.
template <int N>
SquareMatrix<N> error_dynamics(const LinearizationPoint& p, const ImuNoiseModel& imu, GravityGradient gravity,
                               const StateLayout& L) {
  return error_dynamics<N>(averages_at(p), imu, gravity, L);
}

/// Qc = G Qw G^T (N x N), the state-space noise PSD matrix at attitude C_b_e.
template <int N>
SquareMatrix<N> noise_density(const Matrix3d& C_b_e, const Matrix3d& A_a, const Matrix3d& A_g,
                              const ImuNoiseModel& imu, const StateLayout& L);

/// The block structure every F of this model has (see the header comment):
///   F = [ Fnn  Fns ]   Fnn: 9 x 9 navigation block, Fns: 9 x S sensor columns,
///       [  0   Fss ]   Fss = diag(fs): 0 (random walk / constant) or -1 / tau,
/// S = N - 9. The covariance propagation is written for it (structured_predict).
template <int N>
struct ErrorDynamicsBlocks {
  static constexpr int S = N - 9;
  Eigen::Matrix<double, 9, 9> Fnn = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, S> Fns = Eigen::Matrix<double, 9, S>::Zero();
  Eigen::Matrix<double, S, 1> fs = Eigen::Matrix<double, S, 1>::Zero();  // diagonal of Fss [1/s]
};

/// The blocks of error_dynamics<N> (the same numbers; error_dynamics assembles them).
template <int N>
ErrorDynamicsBlocks<N> error_dynamics_blocks(const DynamicsAverages& m, const ImuNoiseModel& imu,
                                             GravityGradient gravity, const StateLayout& L);

/// The non-zero blocks of noise_density<N>: Qc = blockdiag(att, vel, 0_3, diag(sensor)).
template <int N>
struct NoiseDensityBlocks {
  static constexpr int S = N - 9;
  Matrix3d att = Matrix3d::Zero();  // C^ A_g diag(N_g^2) (C^ A_g)^T [rad^2/s]
  Matrix3d vel = Matrix3d::Zero();  // C^ A_a diag(N_a^2) (C^ A_a)^T [m^2/s^3]
  Eigen::Matrix<double, S, 1> sensor = Eigen::Matrix<double, S, 1>::Zero();  // sensor-state driving PSDs
};

template <int N>
NoiseDensityBlocks<N> noise_density_blocks(const Matrix3d& C_b_e, const Matrix3d& A_a, const Matrix3d& A_g,
                                           const ImuNoiseModel& imu, const StateLayout& L);

/// A [I, diag(u), offdiag(u)] truncated to K = 3, 6 or 12 columns: the
/// Jacobian of the corrected measurement error of one triad with respect to
/// its K residual states (columns in the order b, s, m of error_state.hpp).
template <int K>
Eigen::Matrix<double, 3, K> sensor_error_matrix(const Matrix3d& A, const Vector3d& u) {
  static_assert(K == 3 || K == 6 || K == 12, "3, 6 or 12 states per triad");
  Eigen::Matrix<double, 3, K> J;
  J.template leftCols<3>() = A;
  if constexpr (K >= 6) {
    for (int j = 0; j < 3; ++j) J.col(3 + j) = A.col(j) * u(j);
  }
  if constexpr (K >= 12) {
    for (int k = 0; k < 6; ++k) J.col(6 + k) = A.col(offdiag_row[k]) * u(offdiag_col[k]);
  }
  return J;
}

/// Columns of the sensor states of one triad in F (and in H): for each state
/// of the layout that drives the accelerometer (gyro) error, its index and
/// its column of d(corrected measurement error) / d(state) [3 x 1]:
/// A e_i for a bias or Gauss-Markov bias, A e_j u_j for a scale factor,
/// A e_i u_j for M_ij, A e_i f_j for G_ij (gyro, u = w^, f = f^).
/// visit(index, column) is called once per state.
template <class Visit>
void for_each_accel_column(const StateLayout& L, const Matrix3d& A_a, const Vector3d& f, Visit&& visit) {
  for (int i = 0; i < 3; ++i) visit(ix::ba + i, Vector3d(A_a.col(i)));
  if (L.gma >= 0)
    for (int i = 0; i < 3; ++i) visit(L.gma + i, Vector3d(A_a.col(i)));
  if (L.sa >= 0)
    for (int j = 0; j < 3; ++j) visit(L.sa + j, Vector3d(A_a.col(j) * f(j)));
  if (L.ma >= 0)
    for (int k = 0; k < 6; ++k) visit(L.ma + k, Vector3d(A_a.col(offdiag_row[k]) * f(offdiag_col[k])));
}
template <class Visit>
void for_each_gyro_column(const StateLayout& L, const Matrix3d& A_g, const Vector3d& w, const Vector3d& f,
                          Visit&& visit) {
  for (int i = 0; i < 3; ++i) visit(ix::bg + i, Vector3d(A_g.col(i)));
  if (L.gmg >= 0)
    for (int i = 0; i < 3; ++i) visit(L.gmg + i, Vector3d(A_g.col(i)));
  if (L.sg >= 0)
    for (int j = 0; j < 3; ++j) visit(L.sg + j, Vector3d(A_g.col(j) * w(j)));
  if (L.mg >= 0)
    for (int k = 0; k < 6; ++k) visit(L.mg + k, Vector3d(A_g.col(offdiag_row[k]) * w(offdiag_col[k])));
  if (L.gg >= 0)
    for (int k = 0; k < 9; ++k) visit(L.gg + k, Vector3d(A_g.col(k / 3) * f(k % 3)));
}

/// Propagates the APPLIED bias estimate with the model's deterministic
/// dynamics over dt: the Gauss-Markov parts b^_gm <- exp(-dt / tau) b^_gm,
/// the rest unchanged. This keeps the residual state consistent with
/// x' = -x / tau when the truth decays the same way (closed loop: otherwise the
/// held estimate would become a residual the model does not describe).
ImuErrorEstimate propagate_applied_estimate(const ImuErrorEstimate& applied, const ImuNoiseModel& imu, double dt);

/// Integrates, over the IMU intervals of a covariance block, the quantities F
/// is linear in (trapezoidal in the attitude, constant f^ and w^ per interval).
/// N = 15 accumulates only what the bias states need.
template <int N>
class DynamicsAccumulator {
 public:
  void reset() {
    int_C_.setZero();
    int_f_.setZero();
    if constexpr (N > 15) {
      int_Cf_.setZero();
      int_Cw_.setZero();
    }
    time_ = 0.0;
    steps_ = 0;
  }
  /// One IMU interval of length dt: attitude at its start and end, corrected f^ and w^.
  void add(const Matrix3d& C_b_e_old, const Matrix3d& C_b_e_new, const Vector3d& f_ib_b, const Vector3d& w_ib_b,
           double dt) {
    const Matrix3d C_dt = (0.5 * dt) * (C_b_e_old + C_b_e_new);
    int_C_ += C_dt;
    int_f_.noalias() += C_dt * f_ib_b;
    if constexpr (N > 15) {
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) {
          int_Cf_.col(3 * k + j) += C_dt.col(k) * f_ib_b(j);
          int_Cw_.col(3 * k + j) += C_dt.col(k) * w_ib_b(j);
        }
    } else {
      (void)w_ib_b;
    }
    time_ += dt;
    ++steps_;
  }
  double time() const { return time_; }  // [s]
  int steps() const { return steps_; }
  /// Averages over the block (requires time() > 0).
  DynamicsAverages mean(const Vector3d& r_eb_e, const Matrix3d& A_a, const Matrix3d& A_g,
                        const Matrix3d& G_g = Matrix3d::Zero()) const {
    DynamicsAverages m;
    const double inv_T = 1.0 / time_;
    m.C_b_e = int_C_ * inv_T;
    m.f_ib_e = int_f_ * inv_T;
    if constexpr (N > 15) {
      m.Cf = int_Cf_ * inv_T;
      m.Cw = int_Cw_ * inv_T;
    }
    m.r_eb_e = r_eb_e;
    m.A_a = A_a;
    m.A_g = A_g;
    m.G_g = G_g;
    return m;
  }

 private:
  Matrix3d int_C_ = Matrix3d::Zero();
  Vector3d int_f_ = Vector3d::Zero();
  Eigen::Matrix<double, 3, 9> int_Cf_ = Eigen::Matrix<double, 3, 9>::Zero();
  Eigen::Matrix<double, 3, 9> int_Cw_ = Eigen::Matrix<double, 3, 9>::Zero();
  double time_ = 0.0;
  int steps_ = 0;
};

// ---------------------------------------------------------------------------
// Discretization (generic fixed sizes: also used by the scalar and 2-state tests)

template <int N>
struct DiscreteModel {
  SquareMatrix<N> Phi;  // state transition over dt
  SquareMatrix<N> Q;    // discrete process-noise covariance over dt
};

// The dense forms below are the reference the structured propagation is
// tested against (and the exact Van Loan option of the filter). Each is one
// function for every size, in error_model.cpp, on bounded storage (no heap,
// sizes up to kMaxStateCapacity states, 2 kMaxStateCapacity for exp): their
// fixed-size instances cost GCC 12 about 5 s of compile time per size in
// every unit that used them (tests/nav/test_fast_paths.cpp, four sizes: 40 s
// -> 15 s, 2026-12-22). The templates only check the size at compile time
// and map their fixed-size arguments.
namespace detail {
void expm(Eigen::Ref<const Eigen::MatrixXd> A, Eigen::Ref<Eigen::MatrixXd> E);
void van_loan(Eigen::Ref<const Eigen::MatrixXd> F, Eigen::Ref<const Eigen::MatrixXd> Qc, double dt,
              Eigen::Ref<Eigen::MatrixXd> Phi, Eigen::Ref<Eigen::MatrixXd> Q);
void trapezoidal_noise(Eigen::Ref<const Eigen::MatrixXd> Phi, Eigen::Ref<const Eigen::MatrixXd> Qc, double dt,
                       Eigen::Ref<Eigen::MatrixXd> Q);
void discretize(Eigen::Ref<const Eigen::MatrixXd> F, Eigen::Ref<const Eigen::MatrixXd> Qc, double dt,
                Discretization method, Eigen::Ref<Eigen::MatrixXd> Phi, Eigen::Ref<Eigen::MatrixXd> Q);
}  // namespace detail

/// exp(A): scaling and squaring with a Taylor series (||A / 2^s||_1 <= 1/2,
/// terms until they fall below 1e-17 of the sum, at most 30: truncation
/// below double rounding). No heap allocation.
template <int M>
SquareMatrix<M> expm(const SquareMatrix<M>& A) {
  static_assert(M >= 1 && M <= 2 * kMaxStateCapacity, "expm: at most 2 kMaxStateCapacity rows");
  SquareMatrix<M> E;
  detail::expm(A, E);
  return E;
}

/// Seed (29): Q = 1/2 [Phi Qc Phi^T + Qc] dt, Qc = G Q(t) G^T (trapezoidal in
/// the noise input, white noise, G constant over dt).
template <int N>
SquareMatrix<N> trapezoidal_noise(const SquareMatrix<N>& Phi, const SquareMatrix<N>& Qc, double dt) {
  static_assert(N >= 1 && N <= kMaxStateCapacity, "trapezoidal_noise: at most kMaxStateCapacity states");
  SquareMatrix<N> Q;
  detail::trapezoidal_noise(Phi, Qc, dt, Q);
  return Q;
}

/// Van Loan (1978): exp([[-F, Qc], [0, F^T]] dt) = [[., B12], [0, B22]],
/// Phi = B22^T, Q = Phi B12. Exact for constant F and Qc over dt.
template <int N>
DiscreteModel<N> van_loan(const SquareMatrix<N>& F, const SquareMatrix<N>& Qc, double dt) {
  static_assert(N >= 1 && N <= kMaxStateCapacity, "van_loan: at most kMaxStateCapacity states");
  DiscreteModel<N> d;
  detail::van_loan(F, Qc, dt, d.Phi, d.Q);
  return d;
}

/// Phi and Q over dt for constant F and Qc by the chosen method: first order
/// Phi = I + F dt (seed (27)), Q = Qc dt (seed (28)); trapezoidal Phi = I +
/// F dt + (F dt)^2 / 2 with Q of seed (29); or Van Loan.
template <int N>
DiscreteModel<N> discretize(const SquareMatrix<N>& F, const SquareMatrix<N>& Qc, double dt, Discretization method) {
  static_assert(N >= 1 && N <= kMaxStateCapacity, "discretize: at most kMaxStateCapacity states");
  DiscreteModel<N> d;
  detail::discretize(F, Qc, dt, method, d.Phi, d.Q);
  return d;
}

// ---------------------------------------------------------------------------
// Structured propagation: the same Phi, Q and P <- Phi P Phi^T + Q as
// discretize() + predict_covariance(), written for the block structure of F
// (ErrorDynamicsBlocks) instead of dense N x N products. A transition of a
// block-upper-triangular F with a diagonal sensor block keeps that structure
// for every method (powers and the exponential of such a matrix do):
//   Phi = [ Pnn  Pns ]      Pss = diag(ps).
//         [  0   Pss ]
// Cost per call: 9 (9 + S)^2 + 9 S (9 + S) multiply-adds instead of 2 N^3
// (15 states: 3.2k instead of 6.8k; 33 states: 12.5k instead of 72k), in
// fixed-size loops (detail::gemm) that the compiler unrolls and vectorizes;
// Eigen's general product has a large fixed overhead at these sizes and its
// coefficient-based product vectorizes poorly for 9-row operands.

namespace detail {
/// C (R x C) = A (R x K) B (K x C), or C += A B when Acc; column-major with
/// leading dimensions LDA, LDB, LDC. Each element is accumulated in the order
/// k = 0, 1, ..., K-1 (vectorized across rows only), so the result does not
/// depend on the instruction set.
template <int R, int K, int C, int LDA, int LDB, int LDC, bool Acc>
[[gnu::always_inline]] inline void gemm(const double* __restrict a, const double* __restrict b, double* __restrict c) {
  for (int j = 0; j < C; ++j) {
    double acc[R];
    for (int i = 0; i < R; ++i) acc[i] = Acc ? c[i + j * LDC] : 0.0;
    for (int k = 0; k < K; ++k) {
      const double bkj = b[k + j * LDB];
      for (int i = 0; i < R; ++i) acc[i] += a[i + k * LDA] * bkj;
    }
    for (int i = 0; i < R; ++i) c[i + j * LDC] = acc[i];
  }
}
/// C (R x C) (+)= A (R x K) B^T, B stored as C x K.
template <int R, int K, int C, int LDA, int LDB, int LDC, bool Acc>
[[gnu::always_inline]] inline void gemm_nt(const double* __restrict a, const double* __restrict b, double* __restrict c) {
  for (int j = 0; j < C; ++j) {
    double acc[R];
    for (int i = 0; i < R; ++i) acc[i] = Acc ? c[i + j * LDC] : 0.0;
    for (int k = 0; k < K; ++k) {
      const double bjk = b[j + k * LDB];
      for (int i = 0; i < R; ++i) acc[i] += a[i + k * LDA] * bjk;
    }
    for (int i = 0; i < R; ++i) c[i + j * LDC] = acc[i];
  }
}
}  // namespace detail

/// Phi = [nn ns; 0 diag(ss)] (navigation states first). The attitude rows of
/// nn are [A00 0 0]: F has no attitude-from-velocity or -position term
/// (seed (16), Groves 14.2.3), so no power of F has one; structured_congruence relies on it.
template <int N>
struct StructuredTransition {
  static constexpr int S = N - 9;
  Eigen::Matrix<double, 9, 9> nn;
  Eigen::Matrix<double, 9, S> ns;
  Eigen::Matrix<double, S, 1> ss;  // diagonal of the sensor block
};

/// Phi of F over T by first_order (seed (27): I + F T) or trapezoidal
/// (I + F T + (F T)^2 / 2) discretization, from the blocks of F.
/// (F T)^2 uses the 3 x 3 block structure of error_dynamics_blocks:
///   Fnn = [F11 0 0; F21 F22 F23; 0 I 0],  Fns = [0 Fg; Fa 0; 0 0]
/// (attitude rows: gyro columns only; velocity rows: accelerometer columns only), so
///   Fnn^2 = [F11^2 0 0; F21 F11 + F22 F21, F22^2 + F23, F22 F23; F21 F22 F23],
///   Fnn Fns = [0, F11 Fg; F22 Fa, F21 Fg; Fa 0],  Fns Fss = Fns diag(fs).
/// The tests compare the result with the dense square of the dense F.
template <int N>
StructuredTransition<N> structured_transition(const ErrorDynamicsBlocks<N>& F, double T, Discretization method) {
  constexpr int S = N - 9;
  StructuredTransition<N> Phi;
  Phi.nn = F.Fnn * T;
  Phi.ns = F.Fns * T;
  if (method == Discretization::trapezoidal) {
    const double h = 0.5 * T * T;
    const auto& Fnn = F.Fnn;
    const Matrix3d F11 = Fnn.template block<3, 3>(0, 0), F21 = Fnn.template block<3, 3>(3, 0);
    const Matrix3d F22 = Fnn.template block<3, 3>(3, 3), F23 = Fnn.template block<3, 3>(3, 6);
    Eigen::Matrix<double, 9, 9> F2 = Eigen::Matrix<double, 9, 9>::Zero();
    F2.template block<3, 3>(0, 0).noalias() = F11 * F11;
    F2.template block<3, 3>(3, 0).noalias() = F21 * F11;
    F2.template block<3, 3>(3, 0).noalias() += F22 * F21;
    F2.template block<3, 3>(3, 3).noalias() = F22 * F22;
    F2.template block<3, 3>(3, 3) += F23;
    F2.template block<3, 3>(3, 6).noalias() = F22 * F23;
    F2.template block<3, 3>(6, 0) = F21;
    F2.template block<3, 3>(6, 3) = F22;
    F2.template block<3, 3>(6, 6) = F23;
    Phi.nn += h * F2;
    // Fnn Fns + Fns Fss, the sensor columns block by block
    Eigen::Matrix<double, 9, S> G = F.Fns * F.fs.asDiagonal();
    const Eigen::Matrix<double, 3, S> Fatt = F.Fns.template topRows<3>();
    const Eigen::Matrix<double, 3, S> Fvel = F.Fns.template middleRows<3>(3);
    G.template topRows<3>().noalias() += F11 * Fatt;
    G.template middleRows<3>(3).noalias() += F21 * Fatt;
    G.template middleRows<3>(3).noalias() += F22 * Fvel;
    G.template bottomRows<3>() += Fvel;
    Phi.ns += h * G;
  }
  Phi.nn.diagonal().array() += 1.0;
  // The diagonal sensor block exactly, for every method: exp(fs T) (1 for a
  // random walk or constant, exp(-T / tau) for a Gauss-Markov state).
  for (int i = 0; i < S; ++i) Phi.ss(i) = F.fs(i) == 0.0 ? 1.0 : std::exp(F.fs(i) * T);
  return Phi;
}

/// The blocks of a dense Phi that has the structure (e.g. from van_loan).
template <int N>
StructuredTransition<N> structured_transition(const SquareMatrix<N>& Phi) {
  constexpr int S = N - 9;
  StructuredTransition<N> t;
  t.nn = Phi.template topLeftCorner<9, 9>();
  t.nn.template block<3, 6>(0, 3).setZero();  // zero in exact arithmetic (StructuredTransition)
  t.ns = Phi.template topRightCorner<9, S>();
  t.ss = Phi.template bottomRightCorner<S, S>().diagonal();
  return t;
}

/// The dense N x N matrix of a structured transition.
template <int N>
SquareMatrix<N> dense(const StructuredTransition<N>& t) {
  constexpr int S = N - 9;
  SquareMatrix<N> Phi = SquareMatrix<N>::Zero();
  Phi.template topLeftCorner<9, 9>() = t.nn;
  Phi.template topRightCorner<9, S>() = t.ns;
  Phi.template bottomRightCorner<S, S>().diagonal() = t.ss;
  return Phi;
}

/// P <- Phi P Phi^T for a structured Phi; P symmetric on entry and exactly
/// symmetric on exit. With P = [Pnn Pns; Psn Pss] and Phi = [A B; 0 D]:
///   Y = A Pns + B Pss,  X = A Pnn + B Psn,
///   P'nn = X A^T + Y B^T,  P'ns = Y D,  P'ss = D Pss D.
/// (The kernels are always inlined so that their AVX2 builds below compile
/// the whole body, gemm loops included, for the wider vectors.)
namespace detail {
template <int N>
[[gnu::always_inline]] inline void structured_congruence_kernel(SquareMatrix<N>& P, const StructuredTransition<N>& Phi) {
  constexpr int S = N - 9;
  using detail::gemm;
  using detail::gemm_nt;
  const double* p = P.data();
  const double* A = Phi.nn.data();
  const double* B = Phi.ns.data();
  // A's attitude rows are [A00 0 0] (StructuredTransition), so those rows of
  // the products need only A00; zeros skipped are exact, the sums the same bits.
  Eigen::Matrix<double, 9, S> Y;
  gemm<3, 3, S, 9, N, 9, false>(A, p + 9 * N, Y.data());              // A Pns: attitude rows
  gemm<6, 9, S, 9, N, 9, false>(A + 3, p + 9 * N, Y.data() + 3);      //        velocity, position rows
  gemm<9, S, S, 9, N, 9, true>(B, p + 9 * N + 9, Y.data());           // + B Pss
  Eigen::Matrix<double, 9, 9> X;
  gemm<3, 3, 9, 9, N, 9, false>(A, p, X.data());                      // A Pnn: attitude rows
  gemm<6, 9, 9, 9, N, 9, false>(A + 3, p, X.data() + 3);              //        velocity, position rows
  gemm<9, S, 9, 9, N, 9, true>(B, p + 9, X.data());                   // + B Psn
  // P'nn = X A^T + Y B^T, its upper triangle by 3-column blocks (rows 0..2,
  // 0..5, 0..8); attitude columns: A00 only.
  Eigen::Matrix<double, 9, 9> Pnn;
  gemm_nt<3, 3, 3, 9, 9, 9, false>(X.data(), A, Pnn.data());
  gemm_nt<3, S, 3, 9, 9, 9, true>(Y.data(), B, Pnn.data());
  gemm_nt<6, 9, 3, 9, 9, 9, false>(X.data(), A + 3, Pnn.data() + 27);
  gemm_nt<6, S, 3, 9, 9, 9, true>(Y.data(), B + 3, Pnn.data() + 27);
  gemm_nt<9, 9, 3, 9, 9, 9, false>(X.data(), A + 6, Pnn.data() + 54);
  gemm_nt<9, S, 3, 9, 9, 9, true>(Y.data(), B + 6, Pnn.data() + 54);
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i <= j; ++i) P(i, j) = P(j, i) = Pnn(i, j);  // from the upper triangle
  for (int j = 0; j < S; ++j) {
    const double d = Phi.ss(j);
    for (int i = 0; i < 9; ++i) P(i, 9 + j) = P(9 + j, i) = Y(i, j) * d;
  }
  if (!(Phi.ss.array() == 1.0).all())  // P_ij ps_i ps_j, the product formed once so P stays exactly symmetric
    P.template bottomRightCorner<S, S>().array() *= (Phi.ss * Phi.ss.transpose()).array();
}
#if defined(NAVMC_DISPATCH_AVX2)
template <int N>
__attribute__((target("avx2"))) void structured_congruence_avx2(SquareMatrix<N>& P,
                                                               const StructuredTransition<N>& Phi) {
  structured_congruence_kernel<N>(P, Phi);
}
#endif
}  // namespace detail

/// P <- Phi P Phi^T (see detail::structured_congruence_kernel); the AVX2 build
/// when the CPU has it (nav/core/cpu.hpp: the same bits).
template <int N>
void structured_congruence(SquareMatrix<N>& P, const StructuredTransition<N>& Phi) {
#if defined(NAVMC_DISPATCH_AVX2)
  if (cpu::simd() == cpu::Simd::avx2) return detail::structured_congruence_avx2<N>(P, Phi);
#endif
  detail::structured_congruence_kernel<N>(P, Phi);
}

/// x <- Phi x for a structured Phi.
template <int N>
void structured_transition_apply(Eigen::Matrix<double, N, 1>& x, const StructuredTransition<N>& Phi) {
  constexpr int S = N - 9;
  Eigen::Matrix<double, 9, 1> xn;
  detail::gemm<9, 9, 1, 9, N, 9, false>(Phi.nn.data(), x.data(), xn.data());
  detail::gemm<9, S, 1, 9, N, 9, true>(Phi.ns.data(), x.data() + 9, xn.data());
  x.template head<9>() = xn;
  x.template tail<S>() = x.template tail<S>().cwiseProduct(Phi.ss);
}

/// Discrete variance of each sensor state over T from its driving PSD q and
/// dynamics fs: q T for a random walk (fs = 0), exact for a Gauss-Markov
/// state, q (1 - exp(2 fs T)) / (-2 fs) = sigma^2 (1 - exp(-2 T / tau)).
/// S may be Eigen::Dynamic (engine/covariance.cpp).
template <int S>
Eigen::Matrix<double, S, 1> sensor_noise(const Eigen::Matrix<double, S, 1>& q, const Eigen::Matrix<double, S, 1>& fs,
                                         double T) {
  Eigen::Matrix<double, S, 1> d;
  d.resizeLike(q);
  for (Eigen::Index i = 0; i < q.size(); ++i)
    d(i) = fs(i) == 0.0 ? q(i) * T : q(i) * std::expm1(2.0 * fs(i) * T) / (2.0 * fs(i));
  return d;
}

/// P += c Qc for the navigation blocks of noise_density_blocks, and
/// diag(P_ss) += sensor (a discrete sensor variance, sensor_noise).
template <int N>
void add_noise_density(SquareMatrix<N>& P, const NoiseDensityBlocks<N>& Qc, double c,
                       const Eigen::Matrix<double, N - 9, 1>& sensor) {
  constexpr int S = N - 9;
  P.template block<3, 3>(ix::att, ix::att) += c * Qc.att;
  P.template block<3, 3>(ix::vel, ix::vel) += c * Qc.vel;
  P.template bottomRightCorner<S, S>().diagonal() += sensor;
}

/// One covariance block, P <- Phi P Phi^T + Q over T, by first_order (seed
/// (27), (28): Q = Qc T) or trapezoidal (seed (29)) discretization, without
/// forming Phi or Q densely. The trapezoidal Q = (Phi Qc Phi^T + Qc) T / 2
/// enters as P <- Phi (P + Qc T/2) Phi^T + Qc T/2 (the same sum, one
/// congruence instead of two). x (open loop; nullptr in closed loop) <- Phi x.
/// The same result as discretize() + predict() up to rounding.
namespace detail {
template <int N>
[[gnu::always_inline]] inline void structured_predict_kernel(SquareMatrix<N>& P, Eigen::Matrix<double, N, 1>* x,
                                                             const ErrorDynamicsBlocks<N>& F,
                                                             const NoiseDensityBlocks<N>& Qc, double T,
                                                             Discretization method) {
  constexpr int S = N - 9;
  const StructuredTransition<N> Phi = structured_transition<N>(F, T, method);
  if (x) structured_transition_apply<N>(*x, Phi);
  const Eigen::Matrix<double, S, 1> qd = sensor_noise<S>(Qc.sensor, F.fs, T);
  if (method == Discretization::trapezoidal) {
    // Half of each discrete sensor variance before the congruence, scaled so
    // that the two halves sum to the exact value on the diagonal:
    // h ps^2 + h = qd (h = qd / 2 for a random walk).
    const Eigen::Matrix<double, S, 1> half = qd.cwiseQuotient((Phi.ss.cwiseAbs2().array() + 1.0).matrix());
    add_noise_density<N>(P, Qc, 0.5 * T, half);
    structured_congruence_kernel<N>(P, Phi);
    add_noise_density<N>(P, Qc, 0.5 * T, half);
  } else {
    structured_congruence_kernel<N>(P, Phi);
    add_noise_density<N>(P, Qc, T, qd);
  }
}
#if defined(NAVMC_DISPATCH_AVX2)
template <int N>
__attribute__((target("avx2"))) void structured_predict_avx2(SquareMatrix<N>& P, Eigen::Matrix<double, N, 1>* x,
                                                            const ErrorDynamicsBlocks<N>& F,
                                                            const NoiseDensityBlocks<N>& Qc, double T,
                                                            Discretization method) {
  structured_predict_kernel<N>(P, x, F, Qc, T, method);
}
#endif
}  // namespace detail

template <int N>
void structured_predict(SquareMatrix<N>& P, Eigen::Matrix<double, N, 1>* x, const ErrorDynamicsBlocks<N>& F,
                        const NoiseDensityBlocks<N>& Qc, double T, Discretization method) {
#if defined(NAVMC_DISPATCH_AVX2)
  if (cpu::simd() == cpu::Simd::avx2) return detail::structured_predict_avx2<N>(P, x, F, Qc, T, method);
#endif
  detail::structured_predict_kernel<N>(P, x, F, Qc, T, method);
}

#define NAVMC_ERROR_MODEL_EXTERN(N)                                                                            \
  extern template SquareMatrix<N> error_dynamics<N>(const DynamicsAverages&, const ImuNoiseModel&, GravityGradient, \
                                                    const StateLayout&);                                            \
  extern template ErrorDynamicsBlocks<N> error_dynamics_blocks<N>(const DynamicsAverages&, const ImuNoiseModel&,     \
                                                                  GravityGradient, const StateLayout&);             \
  extern template NoiseDensityBlocks<N> noise_density_blocks<N>(const Matrix3d&, const Matrix3d&, const Matrix3d&,   \
                                                                const ImuNoiseModel&, const StateLayout&);          \
  extern template SquareMatrix<N> noise_density<N>(const Matrix3d&, const Matrix3d&, const Matrix3d&,                \
                                                   const ImuNoiseModel&, const StateLayout&);
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_ERROR_MODEL_EXTERN)
#undef NAVMC_ERROR_MODEL_EXTERN

// The covariance kernel the filter runs, at each capacity compiled once, in
// the filter's own unit (NAVMC_FILTER_KERNELS in ins_gnss_filter_impl.hpp):
// every other unit (the tests, the engine) calls that instance instead of
// compiling the kernel (baseline and AVX2) again.
// PREFIX: `extern` here, empty in the filter's unit (the definition).
#define NAVMC_STRUCTURED_PREDICT_INSTANCE(PREFIX, N)                                                          \
  PREFIX template void structured_predict<N>(SquareMatrix<N>&, Eigen::Matrix<double, N, 1>*,                 \
                                             const ErrorDynamicsBlocks<N>&, const NoiseDensityBlocks<N>&, double, \
                                             Discretization);
#define NAVMC_STRUCTURED_PREDICT_EXTERN(N) NAVMC_STRUCTURED_PREDICT_INSTANCE(extern, N)
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_STRUCTURED_PREDICT_EXTERN)
#undef NAVMC_STRUCTURED_PREDICT_EXTERN

}  // namespace navmc::nav
