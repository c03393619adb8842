// Generic fixed-size Kalman filter core: prediction and the Joseph-form
// measurement update with an optional chi-square gate
// (seed (17)-(21) open loop, (22)-(26) closed loop; EQUATIONS.md "Kalman filter").
// Every function works in place on caller-owned storage, for any state size N
// and measurement size M, without heap allocation. The gain is obtained by an
// LLT solve of S (never an explicit inverse).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace navmc::nav {

/// Outcome of one measurement update.
template <int N, int M>
struct KalmanUpdateResult {
  bool accepted = false;              // the state and covariance were updated
  bool gated = false;                 // rejected because nis > gate threshold
  bool innovation_cov_ok = true;      // S = H P H^T + R was positive definite (LLT succeeded)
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
///   K = P^- H^T S^-1 (seed (21), via LLT of S), x^+ = x^- + K v (seed (19)),
///   P^+ = (I - K H) P^- (I - K H)^T + K R K^T (Joseph, seed (20), (25)).
/// gate_threshold > 0 rejects the update (state and covariance untouched)
/// when NIS > gate_threshold; the caller computes the threshold from a
/// chi-square quantile with M degrees of freedom. A non positive-definite S
/// also rejects the update.
template <int N, int M>
KalmanUpdateResult<N, M> joseph_update(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P,
                                       const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, N>& H,
                                       const Eigen::Matrix<double, M, M>& R, double gate_threshold = 0.0) {
  KalmanUpdateResult<N, M> out;
  Eigen::Matrix<double, N, M> PHt;
  PHt.noalias() = P * H.transpose();
  out.S.noalias() = H * PHt;
  out.S += R;
  out.S = out.S.template selfadjointView<Eigen::Upper>();
  out.innovation = z;
  out.innovation.noalias() -= H * x;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(out.S);
  if (llt.info() != Eigen::Success) {
    out.innovation_cov_ok = false;
    return out;
  }
  out.nis = out.innovation.dot(llt.solve(out.innovation));
  if (gate_threshold > 0.0 && !(out.nis <= gate_threshold)) {
    out.gated = true;
    return out;
  }
  // K^T = S^-1 (P H^T)^T since S is symmetric.
  out.K = llt.solve(PHt.transpose()).transpose();
  x.noalias() += out.K * out.innovation;
  Eigen::Matrix<double, N, N> IKH = Eigen::Matrix<double, N, N>::Identity();
  IKH.noalias() -= out.K * H;
  // Joseph form as a Gram matrix: with P^- = L L^T and R = L_R L_R^T,
  // P^+ = W1 W1^T + W2 W2^T, W1 = (I - K H) L, W2 = K L_R. Rounding then
  // perturbs the factors, not the sum, so P^+ stays positive semi-definite up
  // to eps |P| even when |I - K H| is large (a very precise measurement of a
  // poorly known state); the product (I - KH) P (I - KH)^T would carry an error
  // eps |I - KH|^2 |P|. Falls back to that product if P^- or R is not PD.
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt_P(P);
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt_R(R);
  if (llt_P.info() == Eigen::Success && llt_R.info() == Eigen::Success) {
    const Eigen::Matrix<double, N, N> L = llt_P.matrixL();
    const Eigen::Matrix<double, M, M> L_R = llt_R.matrixL();
    Eigen::Matrix<double, N, N> W1;
    W1.noalias() = IKH * L;
    Eigen::Matrix<double, N, M> W2;
    W2.noalias() = out.K * L_R;
    P.noalias() = W1 * W1.transpose();
    P.noalias() += W2 * W2.transpose();
  } else {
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

}  // namespace navmc::nav
