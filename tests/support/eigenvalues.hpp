// Eigenvalues of a symmetric matrix for the tests' checks, in one
// instantiation of Eigen's solver (dynamic size): a fixed-size solver per
// matrix size costs seconds of compile time each (GCC 12, 2026-12-22).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace navmc::test {

/// The eigenvalues of the symmetric matrix A, ascending.
inline Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace navmc::test
