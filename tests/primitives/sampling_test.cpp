// Seeded samples: reproducible, and distributed as the primitive says.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/primitives/dmp.hpp"
#include "engine/primitives/promp.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

TEST(Sampling, SameSeedSameMovementDifferentSeedDifferent) {
  Random rng(71);
  const auto promp = testing::random_promp(rng, 2, 6, 1e-4);
  EXPECT_EQ(promp->sample(5, 11), promp->sample(5, 11));
  EXPECT_NE(promp->sample(5, 11), promp->sample(6, 11));
}

TEST(Sampling, ProMPSamplesHaveTheMeanAndVarianceOfTheState) {
  Random rng(72);
  const auto promp = testing::random_promp(rng, 2, 6, 1e-4);
  const int draws = 20000, phases = 5;
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(phases, 2), sum_sq = Eigen::MatrixXd::Zero(phases, 2);
  for (int k = 0; k < draws; ++k) {
    const Eigen::MatrixXd s = promp->sample(1000 + k, phases);
    sum += s;
    sum_sq += s.array().square().matrix();
  }
  const Trajectory t = promp->trajectory(phases);
  for (int p = 0; p < phases; ++p)
    for (int i = 0; i < 2; ++i) {
      const double mean = sum(p, i) / draws, var = sum_sq(p, i) / draws - mean * mean;
      const double expected_var = t.std(p, i) * t.std(p, i) - promp->noise()[i];  // samples are noise-free
      EXPECT_NEAR(mean, t.mean(p, i), 5 * std::sqrt(expected_var / draws)) << p << "," << i;
      EXPECT_NEAR(var, expected_var, 5 * expected_var * std::sqrt(2.0 / draws)) << p << "," << i;
    }
}

TEST(Sampling, DMPSamplesStartAndEndInTheirRegions) {
  GaussianBasis basis{5, 0.7};
  Gaussian start{Eigen::Vector2d(0.0, 0.0), 0.01 * Eigen::Matrix2d::Identity()};
  Gaussian goal{Eigen::Vector2d(1.0, 2.0), 0.04 * Eigen::Matrix2d::Identity()};
  auto dmp = DMP::create(basis, DmpGains{}, Eigen::VectorXd::Zero(10), start, goal, Eigen::Vector2d(1e-6, 1e-6));
  ASSERT_TRUE(dmp.has_value());
  const int draws = 4000;
  double start_sq = 0, goal_sum = 0;
  for (int k = 0; k < draws; ++k) {
    const Eigen::MatrixXd s = (*dmp)->sample(k, 3);
    start_sq += s(0, 0) * s(0, 0);
    goal_sum += s(2, 1);
  }
  EXPECT_NEAR(start_sq / draws, 0.01, 5 * 0.01 * std::sqrt(2.0 / draws));
  EXPECT_NEAR(goal_sum / draws, 2.0, 5 * 0.2 / std::sqrt(draws));
}

}  // namespace
}  // namespace mpseq::primitives
