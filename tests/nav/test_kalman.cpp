// Kalman core against closed forms (docs/CHECK_VALUES.md "Kalman filter closed
// forms") and the Joseph form's numerical safety.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "nav/filter/kalman.hpp"
#include "nav/ins/error_model.hpp"
#include "support/eigenvalues.hpp"

namespace navmc::nav {
namespace {

// Scalar random walk observed in noise, q = r = 1:
// P- = (q + sqrt(q^2 + 4 q r)) / 2 = 1.6180339887, K = P+ = 0.6180339887.
TEST(Kalman, ScalarRandomWalkRiccatiSteadyState) {
  Eigen::Matrix<double, 1, 1> x = Eigen::Matrix<double, 1, 1>::Zero();
  Eigen::Matrix<double, 1, 1> P = Eigen::Matrix<double, 1, 1>::Constant(100.0);
  const Eigen::Matrix<double, 1, 1> Phi = Eigen::Matrix<double, 1, 1>::Identity();
  const Eigen::Matrix<double, 1, 1> Q = Eigen::Matrix<double, 1, 1>::Constant(1.0);
  const Eigen::Matrix<double, 1, 1> H = Eigen::Matrix<double, 1, 1>::Identity();
  const Eigen::Matrix<double, 1, 1> R = Eigen::Matrix<double, 1, 1>::Constant(1.0);
  double P_minus = 0.0, K = 0.0, P_plus = 0.0;
  for (int k = 0; k < 60; ++k) {
    predict<1>(x, P, Phi, Q);
    P_minus = P(0, 0);
    const auto u = joseph_update<1, 1>(x, P, Eigen::Matrix<double, 1, 1>::Constant(std::sin(k)), H, R);
    ASSERT_TRUE(u.accepted);
    K = u.K(0, 0);
    P_plus = P(0, 0);
  }
  EXPECT_NEAR(P_minus, 1.6180339887, 1e-10);
  EXPECT_NEAR(K, 0.6180339887, 1e-10);
  EXPECT_NEAR(P_plus, 0.6180339887, 1e-10);  // P+ = K r
}

// Position-velocity, white acceleration PSD q_c = 0.01, dt = 1, position
// measured with r = 1, exact Q (Van Loan): steady P- = [[0.56394583,
// 0.12505782], [., 0.05009481]], K = [0.36059166, 0.07996301].
TEST(Kalman, PositionVelocitySteadyState) {
  SquareMatrix<2> F;
  F << 0.0, 1.0, 0.0, 0.0;
  SquareMatrix<2> Qc = SquareMatrix<2>::Zero();
  Qc(1, 1) = 0.01;
  const DiscreteModel<2> d = discretize<2>(F, Qc, 1.0, Discretization::van_loan);
  SquareMatrix<2> Q_expected;
  Q_expected << 1.0 / 3.0, 0.5, 0.5, 1.0;
  EXPECT_LT((d.Q - 0.01 * Q_expected).cwiseAbs().maxCoeff(), 1e-16);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  SquareMatrix<2> P = 10.0 * SquareMatrix<2>::Identity();
  const Eigen::Matrix<double, 1, 2> H(1.0, 0.0);
  const Eigen::Matrix<double, 1, 1> R = Eigen::Matrix<double, 1, 1>::Constant(1.0);
  SquareMatrix<2> P_minus;
  Eigen::Vector2d K;
  for (int k = 0; k < 500; ++k) {
    predict<2>(x, P, d.Phi, d.Q);
    P_minus = P;
    const auto u = joseph_update<2, 1>(x, P, Eigen::Matrix<double, 1, 1>::Constant(0.1 * k), H, R);
    K = u.K;
  }
  EXPECT_NEAR(P_minus(0, 0), 0.56394583, 1e-8);
  EXPECT_NEAR(P_minus(0, 1), 0.12505782, 1e-8);
  EXPECT_NEAR(P_minus(1, 0), 0.12505782, 1e-8);
  EXPECT_NEAR(P_minus(1, 1), 0.05009481, 1e-8);
  EXPECT_NEAR(K(0), 0.36059166, 1e-8);
  EXPECT_NEAR(K(1), 0.07996301, 1e-8);
}

TEST(Kalman, InnovationNisAndGate) {
  Eigen::Vector2d x(1.0, -2.0);
  SquareMatrix<2> P;
  P << 4.0, 1.0, 1.0, 3.0;
  Eigen::Matrix2d H;
  H << 1.0, 0.0, 0.5, 1.0;
  Eigen::Matrix2d R;
  R << 0.5, 0.1, 0.1, 0.7;
  const Eigen::Vector2d z(3.0, 1.0);
  // Independent evaluation (explicit inverse is fine in a test oracle).
  const Eigen::Vector2d v = z - H * x;
  const Eigen::Matrix2d S = H * P * H.transpose() + R;
  const double nis = v.dot(S.inverse() * v);
  const Eigen::Matrix2d K = P * H.transpose() * S.inverse();
  const Eigen::Vector2d x_expected = x + K * v;
  const Eigen::Matrix2d P_expected = (Eigen::Matrix2d::Identity() - K * H) * P;  // optimal-gain form
  {  // gate rejects: x and P untouched
    Eigen::Vector2d x1 = x;
    SquareMatrix<2> P1 = P;
    const auto u = joseph_update<2, 2>(x1, P1, z, H, R, 0.5 * nis);
    EXPECT_FALSE(u.accepted);
    EXPECT_TRUE(u.gated);
    EXPECT_NEAR(u.nis, nis, 1e-14 * nis);
    EXPECT_EQ(x1, x);
    EXPECT_EQ(P1, P);
  }
  {  // gate passes
    Eigen::Vector2d x1 = x;
    SquareMatrix<2> P1 = P;
    const auto u = joseph_update<2, 2>(x1, P1, z, H, R, 2.0 * nis);
    EXPECT_TRUE(u.accepted);
    EXPECT_LT((u.innovation - v).norm(), 1e-14);
    EXPECT_LT((u.S - S).norm(), 1e-14);
    EXPECT_LT((u.K - K).norm(), 1e-14);
    EXPECT_LT((x1 - x_expected).norm(), 1e-13);
    EXPECT_LT((P1 - P_expected).norm(), 1e-13);
    EXPECT_EQ(P1, P1.transpose());
  }
  {  // S not positive definite: rejected and reported
    Eigen::Vector2d x1 = x;
    SquareMatrix<2> P1 = P;
    const auto u = joseph_update<2, 2>(x1, P1, z, H, Eigen::Matrix2d(-100.0 * Eigen::Matrix2d::Identity()));
    EXPECT_FALSE(u.accepted);
    EXPECT_FALSE(u.innovation_cov_ok);
    EXPECT_EQ(P1, P);
  }
}

// Joseph form over 10^6 predict/update cycles with an ill-conditioned R
// (condition number 1e12): P stays exactly symmetric and positive definite.
TEST(Kalman, ScalarJosephUpdateEqualsTheDenseJosephForm) {
  // scalar_joseph_update against the Joseph form written out densely here:
  // K = P h^T / (h P h^T + r), x+ = x + K (z - h x),
  // P+ = (I - K h) P (I - K h)^T + K r K^T; with the consider rows of K
  // zeroed (Schmidt), where the same formula holds for that gain.
  // N is a filter capacity (the instance the filter runs); the reference is
  // dynamic-size (one instance of Eigen's products).
  constexpr int N = 21;
  using Eigen::MatrixXd, Eigen::VectorXd;
  MatrixXd A(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = std::sin(1.0 + 3.0 * i + 7.0 * j) + (i == j ? 3.0 : 0.0);
  const Eigen::Matrix<double, N, N> P0 = A * A.transpose();
  Eigen::Matrix<double, 1, N> h;
  for (int j = 0; j < N; ++j) h(j) = std::cos(0.5 + 2.0 * j);
  Eigen::Matrix<double, N, 1> x0;
  for (int j = 0; j < N; ++j) x0(j) = 0.1 * std::sin(0.3 * j);
  const double r = 0.7, z = 1.3;
  const MatrixXd P0d = P0, hd = h;
  const VectorXd x0d = x0;
  for (const int estimated : {N, N - 4}) {
    Eigen::Matrix<double, N, 1> x = x0;
    Eigen::Matrix<double, N, N> P = P0;
    const auto k = scalar_joseph_update<N>(x, P, z, h, r, 0.0, estimated);
    ASSERT_TRUE(k.accepted);
    const double S = (hd * P0d * hd.transpose())(0, 0) + r;
    VectorXd K = P0d * hd.transpose() / S;
    K.tail(N - estimated).setZero();
    const double v = z - (hd * x0d)(0, 0);
    const MatrixXd IKh = MatrixXd::Identity(N, N) - K * hd;
    const MatrixXd P_ref = IKh * P0d * IKh.transpose() + r * K * K.transpose();
    EXPECT_NEAR(k.nis, v * v / S, 1e-12 * v * v / S);
    EXPECT_LT((VectorXd(x) - (x0d + K * v)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((MatrixXd(P) - P_ref).cwiseAbs().maxCoeff(), 1e-11 * P0.cwiseAbs().maxCoeff());
    EXPECT_EQ(P, P.transpose());
    if (estimated < N) {  // considered states keep their covariance
      EXPECT_EQ((P.bottomRightCorner<4, 4>()), (P0.bottomRightCorner<4, 4>()));
    }
  }
  // A gated update leaves x and P untouched.
  Eigen::Matrix<double, N, 1> x = x0;
  Eigen::Matrix<double, N, N> P = P0;
  const auto g = scalar_joseph_update<N>(x, P, 1e6, h, r, 3.84, N);
  EXPECT_FALSE(g.accepted);
  EXPECT_TRUE(g.gated);
  EXPECT_EQ(x, x0);
  EXPECT_EQ(P, P0);
}

TEST(Kalman, JosephKeepsCovariancePositiveDefiniteWithIllConditionedR) {
  constexpr int N = 3;
  SquareMatrix<N> Phi;
  Phi << 1.0, 0.01, 0.0, 0.0, 1.0, 0.01, 0.0, 0.0, 0.999;
  const SquareMatrix<N> Q = 1e-8 * SquareMatrix<N>::Identity();
  Eigen::Matrix<double, 2, N> H;
  H << 1.0, 0.5, 0.0, 0.0, 1.0, 0.3;
  const double a = 0.7;
  Eigen::Matrix2d U;
  U << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const Eigen::Matrix2d R = U * Eigen::Vector2d(1.0, 1e-12).asDiagonal() * U.transpose();
  {
    const Eigen::VectorXd eig = test::symmetric_eigenvalues(R);
    EXPECT_NEAR(eig.maxCoeff() / eig.minCoeff(), 1e12, 1e8);
  }
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  SquareMatrix<N> P = SquareMatrix<N>::Identity();
  int not_pd = 0, not_symmetric = 0, rejected = 0;
  double min_eig = 1e300;
  for (int k = 0; k < 1000000; ++k) {
    predict<N>(x, P, Phi, Q);
    const Eigen::Vector2d z(std::sin(1e-3 * k), std::cos(1.3e-3 * k));
    const auto u = joseph_update<N, 2>(x, P, z, H, R);
    if (!u.accepted) ++rejected;
    if (!(P == P.transpose())) ++not_symmetric;
    if (Eigen::LLT<SquareMatrix<N>>(P).info() != Eigen::Success) ++not_pd;
    if (k % 100000 == 0) {
      min_eig = std::min(min_eig, test::symmetric_eigenvalues(P).minCoeff());
    }
  }
  EXPECT_EQ(rejected, 0);
  EXPECT_EQ(not_symmetric, 0);
  EXPECT_EQ(not_pd, 0);
  EXPECT_GT(min_eig, 0.0);
  EXPECT_TRUE(P.allFinite());
}

// Schmidt-Kalman consider update (Schmidt 1966; Brink 2017): the covariance
// equals that of the full filter whose gain has the considered rows zeroed,
// computed here densely with Eigen (K = P H^T S^-1 by an LU inverse, then the
// Joseph form (I - K H) P (I - K H)^T + K R K^T), to 1e-9 relative; and the
// closed forms P_ee+ = P_ee - K_e S K_e^T, P_cc+ = P_cc hold.
TEST(Kalman, SchmidtConsiderUpdateEqualsFullFilterWithConsideredGainRowsZeroed) {
  // N is a filter capacity (the instance the filter runs); the reference is
  // dynamic-size (one instance of Eigen's products).
  constexpr int N = 48, M = 6, E = 15;
  using Eigen::MatrixXd, Eigen::VectorXd;
  MatrixXd A = MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = std::sin(1.3 * i + 0.7 * j * j + 0.1);
  const VectorXd scale = VectorXd::LinSpaced(N, 1e-3, 10.0);
  MatrixXd P0d = scale.asDiagonal() * (A * A.transpose() + 0.5 * MatrixXd::Identity(N, N)) * scale.asDiagonal();
  P0d = P0d.selfadjointView<Eigen::Upper>();
  MatrixXd Hd(M, N);
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) Hd(i, j) = std::cos(0.9 * i * j + 0.3 * i + 0.2);
  MatrixXd Rd = MatrixXd::Identity(M, M) * 0.2;
  Rd(0, 1) = Rd(1, 0) = 0.05;
  Eigen::Matrix<double, M, 1> z;
  z << 0.3, -0.2, 0.5, 0.1, -0.4, 0.25;
  const Eigen::Matrix<double, N, N> P0 = P0d;
  const Eigen::Matrix<double, M, N> H = Hd;
  const Eigen::Matrix<double, M, M> R = Rd;

  // Reference, dense.
  const MatrixXd S = Hd * P0d * Hd.transpose() + Rd;
  MatrixXd K = P0d * Hd.transpose() * S.inverse();
  K.bottomRows(N - E).setZero();
  const MatrixXd IKH = MatrixXd::Identity(N, N) - K * Hd;
  const MatrixXd P_ref = IKH * P0d * IKH.transpose() + K * Rd * K.transpose();
  const VectorXd x_ref = K * VectorXd(z);

  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, N> P = P0;
  const auto u = joseph_update<N, M>(x, P, z, H, R, 0.0, E);
  ASSERT_TRUE(u.accepted);
  const MatrixXd Pd = P;
  const VectorXd sd = P_ref.diagonal().cwiseSqrt();
  const double rel = ((Pd - P_ref).array().abs() / (sd * sd.transpose()).array()).maxCoeff();
  EXPECT_LT(rel, 1e-9);
  EXPECT_LT((VectorXd(x) - x_ref).cwiseAbs().maxCoeff(), 1e-9 * x_ref.cwiseAbs().maxCoeff());
  EXPECT_EQ(x.tail<N - E>().cwiseAbs().maxCoeff(), 0.0);  // considered states are never updated
  EXPECT_EQ(u.K.bottomRows<N - E>().cwiseAbs().maxCoeff(), 0.0);
  // Closed forms of the Schmidt update.
  const MatrixXd Ke = K.topRows(E);
  const MatrixXd Pee = P0d.topLeftCorner(E, E) - Ke * S * Ke.transpose();
  EXPECT_LT((Pd.topLeftCorner(E, E) - Pee).cwiseAbs().maxCoeff(), 1e-9 * Pee.cwiseAbs().maxCoeff());
  const MatrixXd Pcc0 = P0d.bottomRightCorner(N - E, N - E);
  EXPECT_LT((Pd.bottomRightCorner(N - E, N - E) - Pcc0).cwiseAbs().maxCoeff(), 1e-12 * Pcc0.cwiseAbs().maxCoeff());
  // Against the optimal full filter from the same prior: P+(K) = P+(K_opt) +
  // (K - K_opt) S (K - K_opt)^T, and the estimated rows of K are the optimal
  // ones, so the estimated block is the same after one update; the considered
  // block keeps its prior while the full filter shrinks it (the difference
  // reaches the navigation states through the next propagations).
  Eigen::Matrix<double, N, 1> x_full = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, N> P_full = P0;
  ASSERT_TRUE((joseph_update<N, M>(x_full, P_full, z, H, R)).accepted);
  const MatrixXd Pf = P_full;
  const MatrixXd Pee_full = Pf.topLeftCorner(E, E);
  EXPECT_LT((Pd.topLeftCorner(E, E) - Pee_full).cwiseAbs().maxCoeff(), 1e-9 * Pee_full.cwiseAbs().maxCoeff());
  const MatrixXd D = Pd.bottomRightCorner(N - E, N - E) - Pf.bottomRightCorner(N - E, N - E);
  EXPECT_GT(D.trace(), 0.0);
  EXPECT_GE(test::symmetric_eigenvalues(D).minCoeff(), -1e-9 * D.norm());
}

}  // namespace
}  // namespace navmc::nav
