// Generic central-difference Jacobians for tests (STYLE.md habit 11: every
// Jacobian checked numerically through the same inject/difference functions
// the code under test uses).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace navmc::test {

/// J(i, j) = d f_i / d x_j at x0 by central differences with per-coordinate
/// steps h (f: R^N -> R^M returning Eigen::Matrix<double, M, 1>). Truncation
/// error O(h^2 f'''), rounding O(eps |f| / h): choose h per coordinate.
template <int M, int N, class Fn>
Eigen::Matrix<double, M, N> numerical_jacobian(Fn&& f, const Eigen::Matrix<double, N, 1>& x0,
                                               const Eigen::Matrix<double, N, 1>& h) {
  Eigen::Matrix<double, M, N> J;
  for (int j = 0; j < N; ++j) {
    Eigen::Matrix<double, N, 1> xp = x0, xm = x0;
    xp(j) += h(j);
    xm(j) -= h(j);
    const Eigen::Matrix<double, M, 1> fp = f(xp);
    const Eigen::Matrix<double, M, 1> fm = f(xm);
    J.col(j) = (fp - fm) / (2.0 * h(j));
  }
  return J;
}

/// Same with one step size for every coordinate.
template <int M, int N, class Fn>
Eigen::Matrix<double, M, N> numerical_jacobian(Fn&& f, const Eigen::Matrix<double, N, 1>& x0, double h) {
  return numerical_jacobian<M, N>(f, x0, Eigen::Matrix<double, N, 1>::Constant(h));
}

/// Frobenius-norm relative difference ||A - B|| / ||B||, or ||A - B|| when B = 0.
template <class DA, class DB>
double relative_difference(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B) {
  const double nb = B.norm();
  const double d = (A - B).norm();
  return nb > 0.0 ? d / nb : d;
}

}  // namespace navmc::test
