// Numerical robustness: near-singular covariances, one demonstration, long chains of conditionings.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "engine/primitives/learning.hpp"
#include "engine/primitives/promp.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

using testing::make_point;

double min_eigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
}

void expect_valid(const ProMP& p, const std::string& where) {
  ASSERT_TRUE(p.mean().allFinite()) << where;
  ASSERT_TRUE(p.cov().allFinite()) << where;
  EXPECT_TRUE(p.cov().isApprox(p.cov().transpose(), 0.0)) << where << ": not exactly symmetric";
  EXPECT_GE(p.cov().diagonal().minCoeff(), 0.0) << where;
  EXPECT_GE(min_eigenvalue(p.cov()), -1e-10 * std::max(1.0, p.cov().cwiseAbs().maxCoeff())) << where;
  const Trajectory t = p.trajectory(21);
  EXPECT_TRUE(t.mean.allFinite()) << where;
  EXPECT_TRUE(t.std.allFinite()) << where;
  EXPECT_GE(t.std.minCoeff(), 0.0) << where;
}

TEST(ProMPNumerics, NearSingularCovarianceConditionsCleanly) {
  // Eigenvalues from 1 down to 1e-9 in a random orthogonal basis, and no observation noise.
  Random rng(31);
  const int dims = 3, n = 8;
  const Eigen::Index size = dims * n;
  const Eigen::MatrixXd a = testing::random_spd(rng, size);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
  Eigen::VectorXd lambda(size);
  for (Eigen::Index i = 0; i < size; ++i) lambda[i] = i < size / 2 ? 1e-9 : 1.0;
  const Eigen::MatrixXd cov = q * lambda.asDiagonal() * q.transpose();
  auto promp = ProMP::create(GaussianBasis{n, 0.7}, dims, Eigen::VectorXd::Zero(size),
                             0.5 * (cov + cov.transpose()), Eigen::VectorXd::Zero(dims));
  ASSERT_TRUE(promp.has_value()) << promp.error().message;
  Point p = make_point({0, 1, 2}, {0.5, -0.5, 2.0});
  p.noise = 0.0;
  auto c = (*promp)->condition_promp(p, 0.5);
  ASSERT_TRUE(c.has_value());
  expect_valid(**c, "after one noiseless conditioning");
  auto c2 = (*c)->condition_promp(p, 0.5);  // the same point again: S is now (almost) singular
  ASSERT_TRUE(c2.has_value());
  expect_valid(**c2, "after conditioning twice on the same noiseless point");
}

TEST(ProMPNumerics, OneDemonstrationGivesAPositiveDefiniteCovariance) {
  MovementRecording demo;
  demo.points.resize(30, 2);
  for (int t = 0; t < 30; ++t) demo.points.row(t) << std::sin(t * 0.1), std::cos(t * 0.1);
  LearnOptions options;
  options.basis.n = 12;
  auto promp = learn_promp({demo}, 2, options);
  ASSERT_TRUE(promp.has_value()) << promp.error().message;
  EXPECT_GT(min_eigenvalue((*promp)->cov()), 0.0);
  Eigen::LLT<Eigen::MatrixXd> llt((*promp)->cov());
  EXPECT_EQ(llt.info(), Eigen::Success);
  // It can still be conditioned (there is variance to move).
  auto c = (*promp)->condition_promp(make_point({0}, {0.2}), 0.5);
  ASSERT_TRUE(c.has_value());
  expect_valid(**c, "one demonstration, conditioned");
}

TEST(ProMPNumerics, AThousandSuccessiveConditioningsStayValid) {
  Random rng(32);
  auto current = testing::random_promp(rng, 4, 10, 1e-6);
  for (int i = 0; i < 1000; ++i) {
    // Points at random phases and dimensions, some noiseless, some repeated at the same phase.
    const double phase = (i % 7 == 0) ? 0.5 : rng.uniform();
    Point p = make_point({static_cast<int>(rng.below(4))}, {rng.normal()});
    if (i % 3 == 0) p.noise = 0.0;
    auto next = current->condition_promp(p, phase);
    ASSERT_TRUE(next.has_value()) << i << ": " << next.error().message;
    current = std::move(next).value();
    ASSERT_TRUE(current->mean().allFinite()) << i;
    ASSERT_TRUE(current->cov().allFinite()) << i;
    ASSERT_GE(current->cov().diagonal().minCoeff(), 0.0) << i;
  }
  expect_valid(*current, "after 1000 conditionings");
}

}  // namespace
}  // namespace mpseq::primitives
