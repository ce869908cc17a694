// ProMP conditioning against the textbook dense computation, and its basic properties.
#include <gtest/gtest.h>

#include "engine/primitives/promp.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

using testing::dense_condition;
using testing::dense_psi;
using testing::make_point;
using testing::random_promp;

TEST(ProMPCondition, MatchesDenseJointGaussianConditioning) {
  Random rng(11);
  for (const auto& [dims, n] : std::vector<std::pair<int, int>>{{1, 5}, {2, 10}, {3, 7}, {7, 20}}) {
    const auto promp = random_promp(rng, dims, n, 1e-3);
    // A partial point: every other dimension.
    std::vector<int> given;
    std::vector<double> values;
    for (int i = 0; i < dims; i += 2) {
      given.push_back(i);
      values.push_back(rng.normal());
    }
    const double phase = 0.37;
    const Point p = make_point(given, values);
    auto conditioned = promp->condition_promp(p, phase);
    ASSERT_TRUE(conditioned.has_value());
    const Eigen::MatrixXd psi = dense_psi(n, 0.7, dims, given, phase);
    const Eigen::MatrixXd r = 1e-3 * Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(given.size()),
                                                               static_cast<Eigen::Index>(given.size()));
    const auto expected = dense_condition(promp->mean(), promp->cov(), psi, p.values, r);
    const double scale = promp->cov().cwiseAbs().maxCoeff();
    EXPECT_LT(((*conditioned)->mean() - expected.mean).cwiseAbs().maxCoeff(),
              1e-8 * (1 + expected.mean.cwiseAbs().maxCoeff()))
        << dims << "/" << n;
    EXPECT_LT(((*conditioned)->cov() - expected.cov).cwiseAbs().maxCoeff(), 1e-9 * scale) << dims << "/" << n;
  }
}

TEST(ProMPCondition, PointOwnNoiseReplacesObservationNoise) {
  Random rng(12);
  const auto promp = random_promp(rng, 2, 6, 1e-2);
  Point p = make_point({1}, {0.5});
  p.noise = 0.25;
  auto conditioned = promp->condition_promp(p, 0.8);
  ASSERT_TRUE(conditioned.has_value());
  const auto expected = dense_condition(promp->mean(), promp->cov(), dense_psi(6, 0.7, 2, {1}, 0.8), p.values,
                                        Eigen::MatrixXd::Constant(1, 1, 0.25));
  EXPECT_LT(((*conditioned)->mean() - expected.mean).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(((*conditioned)->cov() - expected.cov).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ProMPCondition, MeanPassesThroughThePointAndVarianceShrinks) {
  Random rng(13);
  const auto promp = random_promp(rng, 3, 10, 1e-6);
  const Point p = make_point({0, 1, 2}, {1.0, -2.0, 0.5});
  const double phase = 0.6;
  auto conditioned = promp->condition_promp(p, phase);
  ASSERT_TRUE(conditioned.has_value());
  const Gaussian before = promp->state(phase);
  const Gaussian after = (*conditioned)->state(phase);
  for (int i = 0; i < 3; ++i) {
    // Within a few standard deviations of the posterior (noise 1e-6 -> sigma ~1e-3).
    EXPECT_NEAR(after.mean[i], p.values[i], 5e-3) << i;
    EXPECT_LT(after.cov(i, i), before.cov(i, i)) << i;
    EXPECT_LT(after.cov(i, i), 3e-6) << i;
  }
}

TEST(ProMPCondition, TwoPointsInEitherOrderAgree) {
  Random rng(14);
  const auto promp = random_promp(rng, 3, 8, 1e-3);
  const Point a = make_point({0, 2}, {0.3, -0.7});
  const Point b = make_point({1}, {1.1});
  auto ab = (*promp->condition_promp(a, 0.2))->condition_promp(b, 0.9);
  auto ba = (*promp->condition_promp(b, 0.9))->condition_promp(a, 0.2);
  ASSERT_TRUE(ab.has_value());
  ASSERT_TRUE(ba.has_value());
  EXPECT_LT(((*ab)->mean() - (*ba)->mean()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(((*ab)->cov() - (*ba)->cov()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ProMPCondition, RejectsInvalidPointsAndPhases) {
  Random rng(15);
  const auto promp = random_promp(rng, 2, 4);
  EXPECT_FALSE(promp->condition(make_point({2}, {0.0}), 0.5).has_value());
  EXPECT_FALSE(promp->condition(make_point({1, 0}, {0.0, 1.0}), 0.5).has_value());
  EXPECT_FALSE(promp->condition(make_point({0}, {std::nan("")}), 0.5).has_value());
  EXPECT_FALSE(promp->condition(make_point({0}, {0.0}), 1.5).has_value());
  EXPECT_FALSE(promp->condition(make_point({0}, {0.0}), std::nan("")).has_value());
}

}  // namespace
}  // namespace mpseq::primitives
