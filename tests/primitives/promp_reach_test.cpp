// Reachability: the k-sigma boundary (per dimension and Mahalanobis) and the most likely phase.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/primitives/promp.hpp"
#include "engine/primitives/reach_search.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

using testing::make_point;
using testing::random_promp;

TEST(ProMPReach, PerDimensionBoundaryIsExactlyKSigma) {
  Random rng(21);
  const auto promp = random_promp(rng, 3, 6, 1e-3);
  const double phase = 0.4;
  const Gaussian g = promp->state(phase);
  const double sigma1 = std::sqrt(g.cov(1, 1));
  ReachOptions options;  // k = 2
  const double inside = g.mean[1] + 2.0 * sigma1 * (1 - 1e-9);
  const double outside = g.mean[1] + 2.0 * sigma1 * (1 + 1e-9);
  const Reach in = promp->reach(make_point({0, 1}, {g.mean[0], inside}), phase, options);
  const Reach out = promp->reach(make_point({0, 1}, {g.mean[0], outside}), phase, options);
  EXPECT_TRUE(in.reachable);
  EXPECT_FALSE(out.reachable);
  EXPECT_NEAR(in.distance, 2.0, 1e-7);
  EXPECT_EQ(out.worst_dim, 1);
  EXPECT_DOUBLE_EQ(in.phase, phase);
  // On the other side, and with k = 3.
  options.k_sigma = 3.0;
  EXPECT_TRUE(
      promp->reach(make_point({1}, {g.mean[1] - 3.0 * sigma1 * (1 - 1e-9)}), phase, options).reachable);
  EXPECT_FALSE(
      promp->reach(make_point({1}, {g.mean[1] - 3.0 * sigma1 * (1 + 1e-9)}), phase, options).reachable);
}

TEST(ProMPReach, MahalanobisMatchesTheQuadraticForm) {
  Random rng(22);
  const auto promp = random_promp(rng, 3, 5, 1e-3);
  const double phase = 0.7;
  const Gaussian g = promp->state(phase);
  // Marginal over dims {0, 2}; the distance must equal sqrt(d^T C^-1 d) computed densely.
  Eigen::Matrix2d c;
  c << g.cov(0, 0), g.cov(0, 2), g.cov(2, 0), g.cov(2, 2);
  const Eigen::Vector2d dir(0.6, -0.8);
  // Scale dir so that the Mahalanobis distance is exactly 2.
  const double unit = std::sqrt(dir.dot(c.inverse() * dir));
  const Eigen::Vector2d at_two = 2.0 * dir / unit;
  ReachOptions options{2.0, Metric::mahalanobis};
  const Reach in = promp->reach(
      make_point({0, 2}, {g.mean[0] + at_two[0] * (1 - 1e-9), g.mean[2] + at_two[1] * (1 - 1e-9)}), phase,
      options);
  const Reach out = promp->reach(
      make_point({0, 2}, {g.mean[0] + at_two[0] * (1 + 1e-9), g.mean[2] + at_two[1] * (1 + 1e-9)}), phase,
      options);
  EXPECT_NEAR(in.distance, 2.0, 1e-7);
  EXPECT_TRUE(in.reachable);
  EXPECT_FALSE(out.reachable);
}

TEST(ProMPReach, MostLikelyPhaseOfAPointOnTheMean) {
  // A ProMP whose mean is a straight line x(z) = z (weights = centres reproduce it closely) with
  // constant variance: the point x = 0.3 is most likely at phase ~0.3, where its distance is ~0.
  const int n = 15;
  GaussianBasis basis{n, 0.5};
  Eigen::VectorXd mean(n);
  for (int i = 0; i < n; ++i) mean[i] = basis.centre(i);
  auto promp = ProMP::create(basis, 1, mean, 1e-4 * Eigen::MatrixXd::Identity(n, n),
                             Eigen::VectorXd::Constant(1, 1e-6));
  ASSERT_TRUE(promp.has_value());
  // Where exactly does the mean equal 0.3? Solve by bisection on the mean itself (monotone).
  double lo = 0, hi = 1;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((*promp)->state(mid).mean[0] < 0.3 ? lo : hi) = mid;
  }
  const Reach r = (*promp)->reach(make_point({0}, {0.3}), std::nullopt, ReachOptions{});
  EXPECT_NEAR(r.phase, 0.5 * (lo + hi), 1e-5);
  EXPECT_LT(r.distance, 1e-3);
  EXPECT_TRUE(r.reachable);
  EXPECT_EQ(r.worst_dim, 0);
}

TEST(ProMPReach, MostLikelyPhaseIsNoWorseThanAFineGrid) {
  Random rng(23);
  const auto promp = random_promp(rng, 2, 8, 1e-3);
  const Point p = make_point({0, 1}, {0.2, -0.4});
  for (Metric metric : {Metric::per_dimension, Metric::mahalanobis}) {
    ReachOptions options{2.0, metric};
    const Reach best = promp->reach(p, std::nullopt, options);
    for (int i = 0; i <= 2000; ++i) {
      const Reach r = promp->reach(p, i / 2000.0, options);
      EXPECT_GE(r.distance, best.distance - 1e-6) << "phase " << i / 2000.0;
    }
  }
}

// The refinement after the grid: a smooth minimum is found to the phase tolerance in a few
// evaluations (parabolic steps), a kink (|z - c|, a mean crossing the point) still to the
// tolerance through golden sections, and a minimum at the end of [0, 1] stays there.
TEST(ProMPReach, RefinementFindsSmoothAndKinkedMinimaToTheTolerance) {
  struct Case {
    double minimum;
    bool kink;
    int max_refinements;
  };
  for (const Case c : {Case{0.312345678, false, 8}, Case{0.6789012, true, 16}, Case{0.0, false, 8},
                       Case{1.0, true, 12}}) {
    int calls = 0;
    auto at = [&](double z) {
      ++calls;
      Reach r;
      r.distance = c.kink ? 1.0 + std::abs(z - c.minimum) : 1.0 + (z - c.minimum) * (z - c.minimum);
      return r;
    };
    const Reach r = most_likely_phase(at);
    EXPECT_NEAR(r.phase, c.minimum, kPhaseTolerance) << c.minimum;
    EXPECT_DOUBLE_EQ(r.distance, at(r.phase).distance) << "the distance belongs to the phase";
    EXPECT_LE(calls - 1 - kPhaseGridPoints, c.max_refinements) << c.minimum;
  }
}

TEST(ProMPReach, InvalidPointIsNeverReachable) {
  Random rng(24);
  const auto promp = random_promp(rng, 2, 4);
  const Reach r = promp->reach(make_point({5}, {0.0}), 0.5, ReachOptions{});
  EXPECT_FALSE(r.reachable);
}

}  // namespace
}  // namespace mpseq::primitives
