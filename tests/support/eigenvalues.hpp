// Eigenvalues of a symmetric matrix for the tests' checks, in one
// instantiation of Eigen's solver (dynamic size, compiled once in
// eigenvalues.cpp: add it to the SOURCES of a suite that uses this): a
// fixed-size solver per matrix size costs seconds of compile time each, and
// the dynamic one about 3 s per unit that includes it (GCC 12, 2026-12-22).
#pragma once

#include <Eigen/Core>

namespace navmc::test {

/// The eigenvalues of the symmetric matrix A, ascending.
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& A);

}  // namespace navmc::test
