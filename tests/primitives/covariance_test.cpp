// Which matrices are covariances (covariance.hpp): the verdict of covariance_problem against an
// independent one, the eigenvalues, and against the pivoted LDLT rule alone on matrices at the
// tolerance's edge, so the Cholesky shortcut for positive definite matrices changes no verdict.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "engine/primitives/covariance.hpp"

namespace mpseq::primitives {
namespace {

// Q diag(eigenvalues) Q^T with a random orthogonal Q, exactly symmetric.
Eigen::MatrixXd with_eigenvalues(const Eigen::VectorXd& eigenvalues, unsigned seed) {
  std::srand(seed);
  const Eigen::Index n = eigenvalues.size();
  const Eigen::MatrixXd q =
      Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::Random(n, n)).householderQ();
  Eigen::MatrixXd m = q * eigenvalues.asDiagonal() * q.transpose();
  m.triangularView<Eigen::StrictlyUpper>() = m.transpose();
  return m;
}

double smallest_eigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
}

// The rule without the shortcut: the pivoted LDLT's smallest pivot against the tolerance.
bool ldlt_accepts(const Eigen::MatrixXd& m) {
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(m);
  return ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() >= -kPsdTolerance * scale;
}

TEST(CovarianceProblem, DefiniteMatricesAndAZeroVarianceAreCovariances) {
  const Eigen::Index n = 60;
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd definite = b * b.transpose() + Eigen::MatrixXd::Identity(n, n);
  EXPECT_GT(smallest_eigenvalue(definite), 0.5);
  EXPECT_EQ(covariance_problem(definite), std::nullopt);
  // Rank 10 of 60: Cholesky fails at a zero pivot, and the verdict is the LDLT's (which may find
  // no usable pivot in the rounding of a rank-deficient product).
  const Eigen::MatrixXd thin = Eigen::MatrixXd::Random(n, 10);
  Eigen::MatrixXd semi = thin * thin.transpose();
  semi.triangularView<Eigen::StrictlyUpper>() = semi.transpose();
  EXPECT_NE(Eigen::LLT<Eigen::MatrixXd>(semi).info(), Eigen::Success);
  EXPECT_EQ(!covariance_problem(semi).has_value(), ldlt_accepts(semi));
  // A variance of zero with its row and column: semi-definite, accepted.
  Eigen::MatrixXd zero_row = definite;
  zero_row.row(7).setZero();
  zero_row.col(7).setZero();
  EXPECT_EQ(covariance_problem(zero_row), std::nullopt);
}

TEST(CovarianceProblem, AnIndefiniteMatrixIsRefusedByItsPivot) {
  Eigen::VectorXd eigenvalues = Eigen::VectorXd::LinSpaced(40, 0.1, 4.0);
  eigenvalues[0] = -1e-3;
  const Eigen::MatrixXd m = with_eigenvalues(eigenvalues, 3);
  EXPECT_LT(smallest_eigenvalue(m), -0.9e-3);
  const auto problem = covariance_problem(m);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(problem->rfind("not positive semi-definite (LDLT pivot ", 0), 0u) << *problem;
}

// Matrices whose smallest eigenvalue is -t of the largest, on both sides of the tolerance (1e-9):
// covariance_problem says what the LDLT rule alone says, and both agree with the eigenvalues
// wherever the eigenvalue is clear of the tolerance.
TEST(CovarianceProblem, TheVerdictAtTheToleranceIsTheLdltRulesAlone) {
  const double ts[] = {1e-2, 1e-5, 1e-8, 2e-9, 1e-9, 5e-10, 1e-10, 1e-12, 1e-15, 0.0, -1e-12, -1e-6};
  for (const Eigen::Index n : {5, 50, 200}) {
    for (const double t : ts) {
      Eigen::VectorXd eigenvalues = Eigen::VectorXd::LinSpaced(n, 0.01, 1.0);
      eigenvalues[n / 2] = -t;
      const Eigen::MatrixXd m = with_eigenvalues(eigenvalues, static_cast<unsigned>(n));
      const bool accepted = !covariance_problem(m).has_value();
      EXPECT_EQ(accepted, ldlt_accepts(m)) << "n " << n << ", t " << t;
      const double smallest = smallest_eigenvalue(m) / m.cwiseAbs().maxCoeff();
      if (smallest < -1e-7) {
        EXPECT_FALSE(accepted) << "n " << n << ", t " << t;
      }
      if (smallest > -1e-11) {
        EXPECT_TRUE(accepted) << "n " << n << ", t " << t;
      }
    }
  }
}

}  // namespace
}  // namespace mpseq::primitives
