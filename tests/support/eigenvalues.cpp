#include "support/eigenvalues.hpp"

#include <Eigen/Eigenvalues>

namespace navmc::test {

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace navmc::test
