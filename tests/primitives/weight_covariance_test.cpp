// The covariance-only work a prepared ProMP carries with its covariance (weight_covariance.hpp):
// the phase-0 update every evaluation step starts with, and the variance tables. What is built at
// preparation must be what the unprepared primitive computes when asked, to the bit.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "engine/primitives/promp.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

using testing::dense_condition;
using testing::dense_psi;
using testing::make_point;
using testing::random_promp;

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

Point full_point(Random& rng, int dims) {
  std::vector<int> given;
  std::vector<double> values;
  for (int i = 0; i < dims; ++i) {
    given.push_back(i);
    values.push_back(rng.normal());
  }
  return make_point(given, values);
}

TEST(WeightCovariance, StartUpdateIsSharedAndEqualsTheGeneralConditioning) {
  Random rng(81);
  for (const auto& [dims, n] : std::vector<std::pair<int, int>>{{1, 5}, {4, 10}, {7, 20}}) {
    const double noise = 1e-3;
    const auto model = random_promp(rng, dims, n, noise);
    const auto promp = model->prepared({50});
    const Point first = full_point(rng, dims), second = full_point(rng, dims);
    auto a = promp->condition_promp(first, 0.0);
    auto b = promp->condition_promp(second, 0.0);
    ASSERT_TRUE(a && b);
    // Both took the covariance prepared with the primitive rather than computing their own.
    EXPECT_EQ((*a)->cov().data(), (*b)->cov().data()) << dims << "/" << n;
    // The unprepared primitive computes it: the same numbers, bit for bit; so does the general
    // path, which the same noise given explicitly takes.
    auto unprepared = model->condition_promp(first, 0.0);
    Point explicit_noise = first;
    explicit_noise.noise = noise;
    auto general = promp->condition_promp(explicit_noise, 0.0);
    ASSERT_TRUE(unprepared && general);
    EXPECT_NE((*unprepared)->cov().data(), (*a)->cov().data());
    EXPECT_NE((*general)->cov().data(), (*a)->cov().data());
    for (const auto& other : {*unprepared, *general}) {
      EXPECT_TRUE(same_bits(other->cov(), (*a)->cov())) << dims << "/" << n;
      EXPECT_TRUE(same_bits(other->mean(), (*a)->mean())) << dims << "/" << n;
    }
    // And both are the textbook conditioning.
    std::vector<int> all(static_cast<std::size_t>(dims));
    for (int i = 0; i < dims; ++i) all[static_cast<std::size_t>(i)] = i;
    const auto expected = dense_condition(promp->mean(), promp->cov(), dense_psi(n, 0.7, dims, all, 0.0),
                                          second.values, noise * Eigen::MatrixXd::Identity(dims, dims));
    EXPECT_LT(((*b)->mean() - expected.mean).cwiseAbs().maxCoeff(), 1e-8 * (1 + expected.mean.cwiseAbs().maxCoeff()));
    EXPECT_LT(((*b)->cov() - expected.cov).cwiseAbs().maxCoeff(), 1e-9 * promp->cov().cwiseAbs().maxCoeff());
  }
}

TEST(WeightCovariance, PartialOrLaterPointsAreNotTakenForTheStartUpdate) {
  Random rng(82);
  const auto promp = random_promp(rng, 3, 8, 1e-3)->prepared({50});
  const Point full = full_point(rng, 3);
  auto start = promp->condition_promp(full, 0.0);
  auto later = promp->condition_promp(full, 0.25);
  auto partial = promp->condition_promp(make_point({0, 2}, {0.1, 0.2}), 0.0);
  ASSERT_TRUE(start && later && partial);
  EXPECT_FALSE(same_bits((*start)->cov(), (*later)->cov()));
  EXPECT_FALSE(same_bits((*start)->cov(), (*partial)->cov()));
  // Conditioning the conditioned primitive again at phase 0 is a different update (smaller variance).
  auto twice = (*start)->condition_promp(full, 0.0);
  ASSERT_TRUE(twice);
  EXPECT_LT((*twice)->state(0.0).cov.trace(), (*start)->state(0.0).cov.trace());
}

// The variances a trajectory reads, from the tables built at preparation (50 samples) and computed
// per call (37), are the single-phase marginals'.
TEST(WeightCovariance, PreparedAndComputedVariancesAreTheDenseOnes) {
  Random rng(83);
  const auto promp = random_promp(rng, 4, 10, 1e-4)->prepared({50});
  auto start = promp->condition_promp(full_point(rng, 4), 0.0);
  ASSERT_TRUE(start);
  for (const auto& p : {promp, *start})
    for (int samples : {50, 37}) {
      const Trajectory t = p->trajectory(samples);
      for (int s = 0; s < samples; s += 7) {
        const Gaussian g = p->state(t.phase[static_cast<std::size_t>(s)]);
        for (int i = 0; i < 4; ++i)
          EXPECT_NEAR(t.std(s, i), std::sqrt(g.cov(i, i)), 1e-12) << samples << " " << s << " " << i;
      }
    }
}

// A prepared primitive answers every question with the bits of the primitive it was prepared
// from: the reach search on the grid (both metrics), conditioning at phase 0 and later, and what
// the conditioned primitives answer in turn, trajectories at a prepared and another sample count,
// and draws.
TEST(WeightCovariance, APreparedPrimitiveAnswersWithTheUnpreparedOnesBits) {
  Random rng(84);
  for (const auto& [dims, n] : std::vector<std::pair<int, int>>{{1, 5}, {4, 10}, {3, 20}}) {
    const auto model = random_promp(rng, dims, n, 1e-3);
    const auto prepared = model->prepared({50, 12});
    const Point start = full_point(rng, dims);
    std::vector<int> some;
    std::vector<double> values;
    for (int i = 0; i < dims; i += 2) {
      some.push_back(i);
      values.push_back(0.3 * rng.normal());
    }
    const Point target = make_point(some, values);
    std::vector<std::shared_ptr<const ProMP>> ours{prepared}, theirs{model};
    for (const auto& [p, phase] : std::vector<std::pair<Point, double>>{{start, 0.0}, {target, 0.6}}) {
      ours.push_back(ours.back()->condition_promp(p, phase).value());
      theirs.push_back(theirs.back()->condition_promp(p, phase).value());
    }
    for (std::size_t k = 0; k < ours.size(); ++k) {
      SCOPED_TRACE(::testing::Message() << dims << "/" << n << " conditioned " << k);
      EXPECT_TRUE(same_bits(ours[k]->mean(), theirs[k]->mean()));
      EXPECT_TRUE(same_bits(ours[k]->cov(), theirs[k]->cov()));
      for (Metric metric : {Metric::per_dimension, Metric::mahalanobis}) {
        const Reach a = ours[k]->reach(target, std::nullopt, ReachOptions{2.0, metric});
        const Reach b = theirs[k]->reach(target, std::nullopt, ReachOptions{2.0, metric});
        EXPECT_EQ(a.phase, b.phase);
        EXPECT_EQ(a.distance, b.distance);
        EXPECT_EQ(a.worst_dim, b.worst_dim);
      }
      for (int samples : {50, 12, 37, 101, 1}) {
        const Trajectory a = ours[k]->trajectory(samples), b = theirs[k]->trajectory(samples);
        EXPECT_TRUE(same_bits(a.mean, b.mean)) << samples;
        EXPECT_TRUE(same_bits(a.std, b.std)) << samples;
        EXPECT_TRUE(same_bits(ours[k]->sample(9, samples), theirs[k]->sample(9, samples))) << samples;
      }
      EXPECT_TRUE(same_bits(ours[k]->endpoint(), theirs[k]->endpoint()));
    }
  }
}

}  // namespace
}  // namespace mpseq::primitives
