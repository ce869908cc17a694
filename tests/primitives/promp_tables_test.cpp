// The tabulated fast paths (basis tables, grid quadratic forms, the covariance downdate kernel)
// against the plain formulas they replace.
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "engine/primitives/basis_tables.hpp"
#include "engine/primitives/covariance.hpp"
#include "engine/primitives/promp.hpp"
#include "engine/primitives/column_combination.hpp"
#include "engine/primitives/quadratic_forms.hpp"
#include "engine/primitives/reach_search.hpp"
#include "engine/primitives/vector_path.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

using testing::make_point;
using testing::random_promp;

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// A controller's phases go through activations computed for them alone, the sample counts through
// the tables: at the same phases both give the same bits, and at any phase the marginal's numbers.
TEST(ProMPTables, TrajectoryAtPhasesIsTheTabulatedTrajectoryAtTheSamePhases) {
  Random rng(43);
  for (int n : {1, 3, 10, 15}) {
    const auto promp = random_promp(rng, 4, n, 1e-3);
    for (int samples : {1, 2, 7, 50, 101}) {
      const Trajectory tabulated = promp->trajectory(samples);
      const Trajectory at = promp->trajectory_at(evenly_spaced_phases(samples));
      EXPECT_EQ(at.phase, tabulated.phase);
      EXPECT_TRUE(same_bits(at.mean, tabulated.mean)) << n << " " << samples;
      EXPECT_TRUE(same_bits(at.std, tabulated.std)) << n << " " << samples;
    }
    const std::vector<double> phases = {0.9, 0.0, 0.123, 1.0, 0.5};
    const Trajectory at = promp->trajectory_at(phases);
    ASSERT_EQ(at.phase, phases);
    for (std::size_t s = 0; s < phases.size(); ++s) {
      const Gaussian g = promp->marginal({0, 1, 2, 3}, phases[s]);
      for (int d = 0; d < 4; ++d) {
        EXPECT_NEAR(at.mean(static_cast<Eigen::Index>(s), d), g.mean[d], 1e-12);
        EXPECT_NEAR(at.std(static_cast<Eigen::Index>(s), d), std::sqrt(g.cov(d, d)), 1e-12);
      }
    }
  }
}

// Sizes that exercise the 8-row, 2-row and scalar paths of the quadratic forms.
TEST(ProMPTables, TrajectoryMatchesTheMarginalAtEachPhase) {
  Random rng(41);
  for (int n : {1, 3, 7, 10}) {
    const auto promp = random_promp(rng, 3, n, 1e-3);
    for (int samples : {1, 2, 9, 13, 50, 101}) {
      const Trajectory t = promp->trajectory(samples);
      for (int s = 0; s < samples; ++s) {
        const Gaussian g = promp->state(t.phase[static_cast<std::size_t>(s)]);
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(t.mean(s, i), g.mean[i], 1e-12) << n << " " << samples << " " << s;
          EXPECT_NEAR(t.std(s, i), std::sqrt(g.cov(i, i)), 1e-12) << n << " " << samples << " " << s;
        }
      }
    }
  }
}

TEST(ProMPTables, StartpointAndEndpointAreTheMeanAtPhaseZeroAndOne) {
  Random rng(40);
  for (int n : {1, 4, 10}) {
    const auto promp = random_promp(rng, 3, n, 1e-3);
    const Eigen::VectorXd start = promp->startpoint(), end = promp->endpoint();
    const Gaussian at0 = promp->state(0.0), at1 = promp->state(1.0);
    EXPECT_EQ(0, std::memcmp(start.data(), at0.mean.data(), sizeof(double) * 3)) << n;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(end[i], at1.mean[i], 1e-12) << n;
  }
}

TEST(ProMPTables, GridSearchAgreesWithReachAtTheFoundPhase) {
  Random rng(42);
  for (int n : {3, 10, 17}) {
    const auto promp = random_promp(rng, 3, n, 1e-3);
    const Point p = make_point({0, 2}, {0.1, -0.2});
    for (Metric metric : {Metric::per_dimension, Metric::mahalanobis}) {
      const ReachOptions options{2.0, metric};
      const Reach best = promp->reach(p, std::nullopt, options);
      const Reach again = promp->reach(p, best.phase, options);
      EXPECT_NEAR(best.distance, again.distance, 1e-9 * std::max(1.0, best.distance));
      for (int i = 0; i <= 100; ++i)
        EXPECT_GE(promp->reach(p, i / 100.0, options).distance, best.distance - 1e-9);
    }
  }
}

// The grid read from the tables (means by the column kernel, variances from the covariance's cache)
// finds what evaluating the primitive at each phase one by one finds: the same phase, distance,
// verdict and worst dimension, for both metrics, several points and a primitive that has been
// conditioned (so its tables are built fresh).
TEST(ProMPReach, TabulatedGridAgreesWithReachPhaseByPhase) {
  Random rng(31);
  const auto prior = random_promp(rng, 3, 10, 1e-3);
  auto conditioned = prior->condition_promp(make_point({0, 2}, {0.1, -0.2}), 0.4);
  ASSERT_TRUE(conditioned);
  for (const auto& promp : {prior, conditioned.value()}) {
    for (const Point& p : {make_point({0, 1, 2}, {0.2, -0.4, 0.1}), make_point({1}, {0.5}),
                           make_point({0, 2}, {-0.3, 0.3})}) {
      for (Metric metric : {Metric::per_dimension, Metric::mahalanobis}) {
        const ReachOptions options{2.0, metric};
        const Reach tabulated = promp->reach(p, std::nullopt, options);
        const Reach one_by_one =
            most_likely_phase([&](double z) { return promp->reach(p, z, options); });
        SCOPED_TRACE(::testing::Message() << "mahalanobis " << (metric == Metric::mahalanobis) << " dims " << p.size());
        EXPECT_EQ(tabulated.phase, one_by_one.phase);
        EXPECT_EQ(tabulated.distance, one_by_one.distance);
        EXPECT_EQ(tabulated.reachable, one_by_one.reachable);
        EXPECT_EQ(tabulated.worst_dim, one_by_one.worst_dim);
      }
    }
  }
}

// Activations at one phase live in a buffer of limits::kMaxBasisFunctions: tables for a larger (or empty)
// basis refuse to exist rather than let a trusted constructor overrun it.
TEST(ProMPTables, BasisPastTheLimitIsRefused) {
  EXPECT_THROW(BasisTables(GaussianBasis{limits::kMaxBasisFunctions + 1}), std::length_error);
  EXPECT_THROW(BasisTables(GaussianBasis{0}), std::length_error);
  const BasisTables widest(GaussianBasis{limits::kMaxBasisFunctions});
  EXPECT_EQ(widest.grid().cols(), limits::kMaxBasisFunctions);
}

TEST(CovarianceDowndate, MatchesTheDenseFormulaAndIsExactlySymmetric) {
  Random rng(43);
  for (int size : {1, 3, 4, 5, 8, 13, 40}) {
    for (int d : {1, 2, 7}) {
      const Eigen::MatrixXd a = testing::random_spd(rng, size);
      Eigen::MatrixXd b(size, d);
      for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = 0.1 * rng.normal();
      const Eigen::MatrixXd got = subtract_outer_product(a, b);
      const Eigen::MatrixXd want = a - b * b.transpose();
      EXPECT_TRUE(got.isApprox(got.transpose(), 0.0)) << size << " " << d;
      for (Eigen::Index i = 0; i < size; ++i)
        for (Eigen::Index j = 0; j < size; ++j)
          if (want(i, i) >= 0 && want(j, j) >= 0) {
            EXPECT_NEAR(got(i, j), want(i, j), 1e-12 * (1 + std::abs(want(i, j)))) << size << " " << d;
          }
    }
  }
}

// Results must not depend on the CPU: every vector path the CPU has gives the scalar path's bits.
// Sizes cover the full tiles, the narrower tiles and the scalar edges of each path.
std::vector<VectorPath> available_paths() {
  std::vector<VectorPath> paths;
  for (VectorPath p : {VectorPath::sse2, VectorPath::avx})
    if (vector_path_available(p)) paths.push_back(p);
  return paths;
}

TEST(VectorPaths, DowndateGivesTheScalarBitsOnEveryPath) {
  Random rng(44);
  EXPECT_TRUE(vector_path_available(widest_vector_path()));
  for (int size : {1, 3, 4, 5, 7, 8, 11, 12, 13, 16, 21, 40, 140}) {
    for (int d : {1, 2, 4, 7}) {
      const Eigen::MatrixXd a = testing::random_spd(rng, size);
      Eigen::MatrixXd b(size, d);
      for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = 0.1 * rng.normal();
      const Eigen::MatrixXd scalar = subtract_outer_product(a, b, VectorPath::scalar);
      for (VectorPath path : available_paths()) {
        const Eigen::MatrixXd got = subtract_outer_product(a, b, path);
        EXPECT_EQ(0, std::memcmp(got.data(), scalar.data(), sizeof(double) * static_cast<std::size_t>(got.size())))
            << to_string(path) << " " << size << " " << d;
      }
    }
  }
}

TEST(VectorPaths, QuadraticFormsGiveTheScalarBitsOnEveryPath) {
  Random rng(45);
  for (int n : {1, 2, 5, 10, 20}) {
    const Eigen::MatrixXd sigma = testing::random_spd(rng, n);
    for (int rows : {1, 2, 3, 4, 5, 8, 15, 16, 17, 50, 101}) {
      Eigen::MatrixXd phi(rows, n);
      for (Eigen::Index i = 0; i < phi.size(); ++i) phi.data()[i] = std::abs(rng.normal());
      Eigen::VectorXd scalar(rows), got(rows);
      quadratic_forms(phi, sigma, scalar, VectorPath::scalar);
      for (Eigen::Index r = 0; r < rows; ++r)  // and the scalar path is the quadratic form
        EXPECT_NEAR(scalar[r], phi.row(r).dot(sigma * phi.row(r).transpose()), 1e-12 * (1 + std::abs(scalar[r])));
      for (VectorPath path : available_paths()) {
        got.setConstant(std::nan(""));
        quadratic_forms(phi, sigma, got, path);
        EXPECT_EQ(0, std::memcmp(got.data(), scalar.data(), sizeof(double) * static_cast<std::size_t>(rows)))
            << to_string(path) << " " << n << " " << rows;
      }
    }
  }
}

TEST(VectorPaths, ColumnCombinationGivesTheScalarBitsOnEveryPath) {
  Random rng(46);
  for (int rows : {1, 3, 4, 5, 8, 15, 16, 17, 20, 33, 140}) {
    for (int n : {1, 2, 10, 20}) {
      Eigen::MatrixXd a(rows, n + 3);
      for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = rng.normal();
      Eigen::VectorXd w(n);
      for (Eigen::Index i = 0; i < n; ++i) w[i] = std::abs(rng.normal());
      Eigen::VectorXd scalar(rows), got(rows);
      combine_columns(a, 2, w, scalar, VectorPath::scalar);
      const Eigen::VectorXd product = a.middleCols(2, n) * w;  // and the scalar path is the product
      EXPECT_LT((scalar - product).cwiseAbs().maxCoeff(), 1e-12 * (1 + product.cwiseAbs().maxCoeff()))
          << rows << " " << n;
      for (VectorPath path : available_paths()) {
        got.setConstant(std::nan(""));
        combine_columns(a, 2, w, got, path);
        EXPECT_EQ(0, std::memcmp(got.data(), scalar.data(), sizeof(double) * static_cast<std::size_t>(rows)))
            << to_string(path) << " " << rows << " " << n;
      }
    }
  }
}

}  // namespace
}  // namespace mpseq::primitives
