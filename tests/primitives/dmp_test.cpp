// DMP: learning, generalisation to a new start and goal, and its reachability rule.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/primitives/dmp.hpp"
#include "tests/primitives/fixtures.hpp"
#include "tests/support/primitives/reaching_demonstrations.hpp"

namespace mpseq::primitives {
namespace {

using mpseq::testing::learned_dmp;
using mpseq::testing::reaching_demonstrations;
using testing::make_point;

TEST(DMP, ReproducesTheDemonstrationShape) {
  const auto dmp = learned_dmp();
  // The mean start and goal are those of the demonstrations; the bump in y is reproduced.
  EXPECT_NEAR(dmp->state(0.0).mean[0], dmp->start().mean[0], 1e-12);
  EXPECT_NEAR(dmp->endpoint()[0], dmp->goal().mean[0], 1e-12);
  const Eigen::VectorXd mid = dmp->state(0.5).mean;
  const Eigen::VectorXd line = 0.5 * (dmp->start().mean + dmp->goal().mean);
  EXPECT_NEAR(mid[0], line[0], 0.05);
  EXPECT_NEAR(mid[1] - line[1], 0.3, 0.05);
  // The spread left after explaining start and goal is well below the demonstrations' own spread.
  EXPECT_LT(dmp->noise().maxCoeff(), 0.1 * dmp->start().cov.diagonal().minCoeff());
}

TEST(DMP, TrajectoryAtPhasesIsTheStateAtEachPhase) {
  const auto dmp = learned_dmp();
  const Trajectory even = dmp->trajectory(11);
  const Trajectory at = dmp->trajectory_at(evenly_spaced_phases(11));
  EXPECT_EQ(at.phase, even.phase);
  EXPECT_EQ(at.mean, even.mean);
  EXPECT_EQ(at.std, even.std);
  const std::vector<double> phases = {1.0, 0.37, 0.0};
  const Trajectory t = dmp->trajectory_at(phases);
  for (std::size_t s = 0; s < phases.size(); ++s) {
    const Gaussian g = dmp->state(phases[s]);
    for (int d = 0; d < dmp->dims(); ++d) {
      EXPECT_EQ(t.mean(static_cast<Eigen::Index>(s), d), g.mean[d]);
      EXPECT_EQ(t.std(static_cast<Eigen::Index>(s), d), std::sqrt(g.cov(d, d)));
    }
  }
}

TEST(DMP, ReproducesASingleDemonstrationClosely) {
  Random rng(52);
  LearnOptions options;
  options.basis.n = 20;
  const auto demos = reaching_demonstrations(rng, 1);
  auto dmp = learn_dmp(demos, 2, options);
  ASSERT_TRUE(dmp.has_value());
  EXPECT_LT((*dmp)->noise().maxCoeff(), 1e-4);  // rms residual below 1 cm on a 1 m movement
  const Eigen::Index last = demos[0].points.rows() - 1;
  EXPECT_NEAR((*dmp)->state(0.5).mean[1], demos[0].points(last / 2, 1), 0.02);
}

TEST(DMP, StartsAtANewStartAndReachesANewGoal) {
  const auto dmp = learned_dmp();
  Point start = make_point({0, 1}, {-0.5, 0.4});
  start.noise = 0.0;
  Point goal = make_point({0, 1}, {2.0, -1.0});
  goal.noise = 0.0;
  auto from = dmp->condition(start, 0.0);
  ASSERT_TRUE(from.has_value()) << from.error().message;
  auto to = (*from)->condition(goal, 1.0);
  ASSERT_TRUE(to.has_value()) << to.error().message;
  const auto* moved = dynamic_cast<const DMP*>(to->get());
  ASSERT_NE(moved, nullptr);
  // The integrated trajectory itself (not only the corrected mean) starts and ends there.
  const Eigen::MatrixXd run = moved->rollout(moved->start().mean, moved->goal().mean);
  EXPECT_NEAR(run(0, 0), -0.5, 1e-9);
  EXPECT_NEAR(run(0, 1), 0.4, 1e-9);
  // The spring's lag leaves the integrated end within 2% of how far the goal moved; the mean is exact.
  EXPECT_NEAR(run(kDmpRolloutSteps, 0), 2.0, 0.02 * 2.5);
  EXPECT_NEAR(run(kDmpRolloutSteps, 1), -1.0, 0.02 * 1.4);
  EXPECT_NEAR((*to)->endpoint()[0], 2.0, 1e-9);
  EXPECT_NEAR((*to)->trajectory(11).mean(0, 1), 0.4, 1e-9);
  // A partial point moves only its dimension's start (the others keep their mean up to correlation).
  Point x_only = make_point({0}, {0.7});
  x_only.noise = 0.0;
  auto partial = dmp->condition(x_only, 0.0);
  ASSERT_TRUE(partial.has_value());
  EXPECT_NEAR((*partial)->state(0.0).mean[0], 0.7, 1e-9);
  // With its own noise (the default), the start moves towards the point but not onto it.
  auto soft = dmp->condition(make_point({0}, {0.7}), 0.0);
  ASSERT_TRUE(soft.has_value());
  const double s0 = dmp->start().mean[0], v = dmp->start().cov(0, 0), r = dmp->noise()[0];
  EXPECT_NEAR((*soft)->state(0.0).mean[0], s0 + v / (v + r) * (0.7 - s0), 1e-9);
}

TEST(DMP, ReachabilityRuleUsesStartAndGoalRegions) {
  const auto dmp = learned_dmp();
  const double sx = std::sqrt(dmp->start().cov(0, 0) + dmp->noise()[0]);
  const double gx = std::sqrt(dmp->goal().cov(0, 0) + dmp->noise()[0]);
  const ReachOptions options;
  const double s0 = dmp->start().mean[0], g0 = dmp->goal().mean[0];
  EXPECT_TRUE(dmp->reach(make_point({0}, {s0 + 2 * sx * (1 - 1e-9)}), 0.0, options).reachable);
  EXPECT_FALSE(dmp->reach(make_point({0}, {s0 + 2 * sx * (1 + 1e-9)}), 0.0, options).reachable);
  EXPECT_TRUE(dmp->reach(make_point({0}, {g0 - 2 * gx * (1 - 1e-9)}), 1.0, options).reachable);
  EXPECT_FALSE(dmp->reach(make_point({0}, {g0 - 2 * gx * (1 + 1e-9)}), 1.0, options).reachable);
  // In between: the interpolated spread around the trajectory.
  const Gaussian mid = dmp->state(0.5);
  EXPECT_NEAR(mid.cov(0, 0), 0.5 * dmp->start().cov(0, 0) + 0.5 * dmp->goal().cov(0, 0) + dmp->noise()[0],
              1e-15);
  // The goal is most likely at phase 1.
  const Reach at_goal = dmp->reach(make_point({0, 1}, {g0, dmp->goal().mean[1]}), std::nullopt, options);
  EXPECT_NEAR(at_goal.phase, 1.0, 1e-3);
  EXPECT_TRUE(at_goal.reachable);
}

TEST(DMP, ConditioningInBetweenIsAClearError) {
  const auto dmp = learned_dmp();
  auto r = dmp->condition(make_point({0}, {0.5}), 0.5);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("phase 0"), std::string::npos);
}

}  // namespace
}  // namespace mpseq::primitives
