// Generic fixed-size Kalman filter core: prediction and the Joseph-form
// measurement update with an optional chi-square gate
// (seed (17)-(21) open loop, (22)-(26) closed loop; docs/EQUATIONS.md "Kalman filter").
// Every function works in place on caller-owned storage, for any state size N
// and measurement size M, without heap allocation. The gain is obtained by
// triangular solves with the Cholesky factor of S (never an explicit inverse).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "nav/ins/error_model.hpp"  // detail::gemm, detail::gemm_nt

namespace navmc::nav {

/// Cholesky factor L (lower, L L^T = A) of a fixed-size symmetric matrix,
/// reading the lower triangle of A; false (L unspecified) if a pivot is not
/// positive, the same criterion as Eigen::LLT. Left-looking, column by
/// column, vectorized across rows; no heap allocation. Used where Eigen's
/// blocked LLT carries a large fixed overhead (N = 15..33).
template <int N>
[[gnu::always_inline]] inline bool cholesky(const Eigen::Matrix<double, N, N>& A, Eigen::Matrix<double, N, N>& L) {
  L.setZero();
  // Two columns per pass share the loads of L(i, k); each element still
  // subtracts its products in the order k = 0, 1, ... The updates run over
  // all N rows (a fixed trip count the compiler unrolls and vectorizes
  // without remainder loops); rows above the diagonal are discarded.
  int j = 0;
  for (; j + 1 < N; j += 2) {
    double c0[N], c1[N];
    for (int i = 0; i < N; ++i) {
      c0[i] = A(i, j);
      c1[i] = A(i, j + 1);
    }
    for (int k = 0; k < j; ++k) {
      const double a = L(j, k), b = L(j + 1, k);
      const double* l = L.data() + k * N;
      for (int i = 0; i < N; ++i) {
        c0[i] -= l[i] * a;
        c1[i] -= l[i] * b;
      }
    }
    if (!(c0[j] > 0.0)) return false;
    const double d0 = std::sqrt(c0[j]), inv0 = 1.0 / d0;
    L(j, j) = d0;
    for (int i = j + 1; i < N; ++i) L(i, j) = c0[i] * inv0;
    const double b = L(j + 1, j);
    for (int i = j + 1; i < N; ++i) c1[i] -= L(i, j) * b;
    if (!(c1[j + 1] > 0.0)) return false;
    const double d1 = std::sqrt(c1[j + 1]), inv1 = 1.0 / d1;
    L(j + 1, j + 1) = d1;
    for (int i = j + 2; i < N; ++i) L(i, j + 1) = c1[i] * inv1;
  }
  if (j < N) {  // last column of an odd N
    double c = A(j, j);
    for (int k = 0; k < j; ++k) c -= L(j, k) * L(j, k);
    if (!(c > 0.0)) return false;
    L(j, j) = std::sqrt(c);
  }
  return true;
}

namespace detail {
/// Upper triangle of C = A A^T (A: R x K, leading dimension LDA; C: R x R, LDC),
/// each element accumulated in the order k = 0, 1, ...
template <int R, int K, int LDA, int LDC>
[[gnu::always_inline]] inline void syrk_upper(const double* __restrict a, double* __restrict c) {
  for (int j = 0; j < R; ++j) {
    double acc[R];
    for (int i = 0; i <= j; ++i) acc[i] = 0.0;
    for (int k = 0; k < K; ++k) {
      const double ajk = a[j + k * LDA];
      for (int i = 0; i <= j; ++i) acc[i] += a[i + k * LDA] * ajk;
    }
    for (int i = 0; i <= j; ++i) c[i + j * LDC] = acc[i];
  }
}
/// K = G (L L^T)^-1 for G (R x M) and a lower Cholesky factor L (M x M):
/// Z L^T = G by forward, then K L = Z by backward substitution over the
/// columns, each column a vector over the R rows (R = N: the Kalman gain).
template <int R, int M>
[[gnu::always_inline]] inline void solve_right_llt(const Eigen::Matrix<double, R, M>& G, const Eigen::Matrix<double, M, M>& L,
                            Eigen::Matrix<double, R, M>& K) {
  Eigen::Matrix<double, R, M> Z;
  for (int j = 0; j < M; ++j) {
    double z[R];
    for (int i = 0; i < R; ++i) z[i] = G(i, j);
    for (int k = 0; k < j; ++k) {
      const double l = L(j, k);
      for (int i = 0; i < R; ++i) z[i] -= Z(i, k) * l;
    }
    const double inv = 1.0 / L(j, j);
    for (int i = 0; i < R; ++i) Z(i, j) = z[i] * inv;
  }
  for (int j = M - 1; j >= 0; --j) {
    double z[R];
    for (int i = 0; i < R; ++i) z[i] = Z(i, j);
    for (int k = j + 1; k < M; ++k) {
      const double l = L(k, j);
      for (int i = 0; i < R; ++i) z[i] -= K(i, k) * l;
    }
    const double inv = 1.0 / L(j, j);
    for (int i = 0; i < R; ++i) K(i, j) = z[i] * inv;
  }
}

/// |L^-1 v|^2 = v^T (L L^T)^-1 v for a lower Cholesky factor L (forward substitution).
template <int M>
[[gnu::always_inline]] inline double inverse_quadratic_form(const Eigen::Matrix<double, M, M>& L, const Eigen::Matrix<double, M, 1>& v) {
  double w[M];
  double q = 0.0;
  for (int i = 0; i < M; ++i) {
    double t = v(i);
    for (int k = 0; k < i; ++k) t -= L(i, k) * w[k];
    w[i] = t / L(i, i);
    q += w[i] * w[i];
  }
  return q;
}
}  // namespace detail

/// Outcome of one measurement update.
template <int N, int M>
struct KalmanUpdateResult {
  bool accepted = false;              // the state and covariance were updated
  bool gated = false;                 // rejected because nis > gate threshold
  bool innovation_cov_ok = true;      // S = H P H^T + R was positive definite (its Cholesky factor exists)
  double nis = 0.0;                   // v^T S^-1 v
  Eigen::Matrix<double, M, 1> innovation = Eigen::Matrix<double, M, 1>::Zero();  // v = z - H x^-
  Eigen::Matrix<double, M, M> S = Eigen::Matrix<double, M, M>::Zero();           // H P^- H^T + R
  Eigen::Matrix<double, N, M> K = Eigen::Matrix<double, N, M>::Zero();           // gain (zero if rejected)
};

/// P <- Phi P Phi^T + Q (seed (18)), symmetrized from the upper triangle.
template <int N>
void predict_covariance(Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, N, N>& Phi,
                        const Eigen::Matrix<double, N, N>& Q) {
  Eigen::Matrix<double, N, N> PhiP;
  PhiP.noalias() = Phi * P;
  P.noalias() = PhiP * Phi.transpose();
  P += Q;
  P = P.template selfadjointView<Eigen::Upper>();
}

/// x <- Phi x, P <- Phi P Phi^T + Q (seed (17), (18)).
template <int N>
void predict(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, N, N>& Phi,
             const Eigen::Matrix<double, N, N>& Q) {
  const Eigen::Matrix<double, N, 1> x_old = x;
  x.noalias() = Phi * x_old;
  predict_covariance<N>(P, Phi, Q);
}

/// Measurement update of z = H x + v, v ~ N(0, R):
///   v = z - H x^-, S = H P^- H^T + R, NIS = v^T S^-1 v,
///   K = P^- H^T S^-1 (seed (21), via the Cholesky factor of S), x^+ = x^- + K v (seed (19)),
///   P^+ = (I - K H) P^- (I - K H)^T + K R K^T (Joseph, seed (20), (25)).
/// gate_threshold > 0 rejects the update (state and covariance untouched)
/// when NIS > gate_threshold; the caller computes the threshold from a
/// chi-square quantile with M degrees of freedom. A non positive-definite S
/// also rejects the update.
/// Schmidt-Kalman consider states (Schmidt 1966; Brink, J. Guid. Control Dyn.
/// 2017): the rows of K from `estimated` on are set to zero, so states
/// [estimated, N) are never updated, and the Joseph form, valid for any gain,
/// gives their covariance and cross-covariances with that gain:
///   P_ee+ = P_ee - K_e S K_e^T,  P_ec+ = P_ec - K_e H P_.c,  P_cc+ = P_cc.
namespace detail {
template <int N, int M>
[[gnu::always_inline]] inline KalmanUpdateResult<N, M> joseph_update_kernel(
    Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, M, 1>& z,
    const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, M>& R, double gate_threshold,
    int estimated) {
  using detail::gemm;
  using detail::gemm_nt;
  KalmanUpdateResult<N, M> out;
  Eigen::Matrix<double, N, M> PHt;
  gemm_nt<N, N, M, N, M, N, false>(P.data(), H.data(), PHt.data());  // P H^T
  gemm<M, N, M, M, N, M, false>(H.data(), PHt.data(), out.S.data());  // H P H^T
  out.S += R;
  out.S = out.S.template selfadjointView<Eigen::Upper>();
  Eigen::Matrix<double, M, 1> Hx;
  gemm<M, N, 1, M, N, M, false>(H.data(), x.data(), Hx.data());
  out.innovation = z - Hx;
  Eigen::Matrix<double, M, M> L_S;  // S = L_S L_S^T
  if (!cholesky<M>(out.S, L_S)) {
    out.innovation_cov_ok = false;
    return out;
  }
  out.nis = detail::inverse_quadratic_form<M>(L_S, out.innovation);
  if (gate_threshold > 0.0 && !(out.nis <= gate_threshold)) {
    out.gated = true;
    return out;
  }
  detail::solve_right_llt<N, M>(PHt, L_S, out.K);  // K = P H^T S^-1
  if (estimated < N) out.K.bottomRows(N - estimated).setZero();  // Schmidt: consider states are not updated
  gemm<N, M, 1, N, M, N, true>(out.K.data(), out.innovation.data(), x.data());  // x += K v
  // Joseph form as a Gram matrix: with P^- = L L^T and R = L_R L_R^T,
  // P^+ = W1 W1^T + W2 W2^T, W1 = (I - K H) L = L - K (H L), W2 = K L_R.
  // Rounding then perturbs the factors, not the sum, so P^+ stays positive
  // semi-definite up to eps |P| even when |I - K H| is large (a very precise
  // measurement of a poorly known state); the product (I - KH) P (I - KH)^T
  // would carry an error eps |I - KH|^2 |P|. Falls back to that product if P^-
  // or R is not PD. W = [W1 W2] (N x (N + M)), P^+ = W W^T (upper triangle, mirrored).
  Eigen::Matrix<double, N, N> L;
  Eigen::Matrix<double, M, M> L_R;
  if (cholesky<N>(P, L) && cholesky<M>(R, L_R)) {
    Eigen::Matrix<double, M, N> HL;
    gemm<M, N, N, M, N, M, false>(H.data(), L.data(), HL.data());
    Eigen::Matrix<double, N, N + M> W;
    W.template leftCols<N>() = -L;
    gemm<N, M, N, N, M, N, true>(out.K.data(), HL.data(), W.data());  // -(L - K H L)
    W.template leftCols<N>() = -W.template leftCols<N>();
    gemm<N, M, M, N, M, N, false>(out.K.data(), L_R.data(), W.data() + N * N);  // K L_R
    detail::syrk_upper<N, N + M, N, N>(W.data(), P.data());
  } else {
    Eigen::Matrix<double, N, N> IKH = Eigen::Matrix<double, N, N>::Identity();
    IKH.noalias() -= out.K * H;
    Eigen::Matrix<double, N, N> tmp;
    tmp.noalias() = IKH * P;
    P.noalias() = tmp * IKH.transpose();
    Eigen::Matrix<double, N, M> KR;
    KR.noalias() = out.K * R;
    P.noalias() += KR * out.K.transpose();
  }
  P = P.template selfadjointView<Eigen::Upper>();
  out.accepted = true;
  return out;
}
#if defined(NAVMC_DISPATCH_AVX2)
template <int N, int M>
__attribute__((target("avx2"))) KalmanUpdateResult<N, M> joseph_update_avx2(
    Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, M, 1>& z,
    const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, M>& R, double gate_threshold,
    int estimated) {
  return joseph_update_kernel<N, M>(x, P, z, H, R, gate_threshold, estimated);
}
#endif
}  // namespace detail

/// The measurement update above, in its AVX2 build when the CPU has it.
template <int N, int M>
KalmanUpdateResult<N, M> joseph_update(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P,
                                       const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, N>& H,
                                       const Eigen::Matrix<double, M, M>& R, double gate_threshold = 0.0,
                                       int estimated = N) {
#if defined(NAVMC_DISPATCH_AVX2)  // the same bits (nav/core/cpu.hpp)
  if (cpu::simd() == cpu::Simd::avx2)
    return detail::joseph_update_avx2<N, M>(x, P, z, H, R, gate_threshold, estimated);
#endif
  return detail::joseph_update_kernel<N, M>(x, P, z, H, R, gate_threshold, estimated);
}

/// The same update for one scalar measurement z = h x + v, v ~ N(0, r), in
/// O(N^2) (tight coupling: one update per pseudorange and range rate). With
/// a = P^- h^T, S = h a + r, K = a / S (consider rows zeroed), the Joseph
/// form (seed (20)) expands exactly, for any gain, to the rank-one terms
///   P^+ = (I - K h) P^- (I - K h)^T + K r K^T = P^- - K a^T - a K^T + (h a + r) K K^T,
/// evaluated on the upper triangle and mirrored. Its rounding is eps |P| per
/// element like the simple form's; unlike joseph_update's Gram form it does
/// not keep P^+ positive semi-definite by construction: that takes an N^3
/// factorization per scalar (measured with joseph_update<N, 1> in its place:
/// tight coupling at 1.6x the loosely coupled cost per trial-epoch, against
/// 1.0x with this; docs/PERFORMANCE.md). Gate and rejection as
/// joseph_update (dof 1).
template <int N>
KalmanUpdateResult<N, 1> scalar_joseph_update(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, double z,
                                              const Eigen::Matrix<double, 1, N>& h, double r, double gate_threshold,
                                              int estimated) {
  KalmanUpdateResult<N, 1> out;
  Eigen::Matrix<double, N, 1> a;
  a.noalias() = P * h.transpose();  // P symmetric: P h^T
  const double S = h.dot(a) + r;
  out.S(0, 0) = S;
  out.innovation(0) = z - h.dot(x);
  if (!(S > 0.0)) {
    out.innovation_cov_ok = false;
    return out;
  }
  out.nis = out.innovation(0) * out.innovation(0) / S;
  if (gate_threshold > 0.0 && !(out.nis <= gate_threshold)) {
    out.gated = true;
    return out;
  }
  Eigen::Matrix<double, N, 1> K = a / S;
  if (estimated < N) K.tail(N - estimated).setZero();
  x += K * out.innovation(0);
  const double s_kk = h.dot(a) + r;  // (h a + r), = S
  for (int j = 0; j < N; ++j)
    for (int i = 0; i <= j; ++i) P(i, j) += -K(i) * a(j) - a(i) * K(j) + s_kk * K(i) * K(j);
  P = P.template selfadjointView<Eigen::Upper>();
  out.K.col(0) = K;
  out.accepted = true;
  return out;
}

// The updates the filter runs (scalar rows, the 3-dof position and 6-dof
// position-velocity fix), at each capacity compiled once, in the filter's own
// unit (NAVMC_FILTER_KERNELS in ins_gnss_filter_impl.hpp); other units call
// those instances.
// PREFIX: `extern` here, empty in the filter's unit (the definition).
#define NAVMC_KALMAN_INSTANCE_M(PREFIX, N, M)                                                                   \
  PREFIX template KalmanUpdateResult<N, M> joseph_update<N, M>(                                                 \
      Eigen::Matrix<double, N, 1>&, Eigen::Matrix<double, N, N>&, const Eigen::Matrix<double, M, 1>&,            \
      const Eigen::Matrix<double, M, N>&, const Eigen::Matrix<double, M, M>&, double, int);
#define NAVMC_KALMAN_INSTANCE(PREFIX, N)                                                                        \
  PREFIX template KalmanUpdateResult<N, 1> scalar_joseph_update<N>(                                             \
      Eigen::Matrix<double, N, 1>&, Eigen::Matrix<double, N, N>&, double, const Eigen::Matrix<double, 1, N>&, double, \
      double, int);                                                                                             \
  NAVMC_KALMAN_INSTANCE_M(PREFIX, N, 3)                                                                         \
  NAVMC_KALMAN_INSTANCE_M(PREFIX, N, 6)
#define NAVMC_KALMAN_EXTERN(N) NAVMC_KALMAN_INSTANCE(extern, N)
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_KALMAN_EXTERN)
#undef NAVMC_KALMAN_EXTERN

}  // namespace navmc::nav
