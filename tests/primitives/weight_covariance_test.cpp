// The covariance-only work a ProMP keeps with its covariance (weight_covariance.hpp): the phase-0
// update every evaluation step starts with, and the variance tables. Cached results must be the
// ones the uncached computation gives, to the bit, and safe to fill from many threads.
#include <cstring>
#include <thread>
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
    const auto promp = random_promp(rng, dims, n, noise);
    const Point first = full_point(rng, dims), second = full_point(rng, dims);
    auto a = promp->condition_promp(first, 0.0);
    auto b = promp->condition_promp(second, 0.0);
    ASSERT_TRUE(a && b);
    // The second conditioning reused the first one's covariance rather than computing its own.
    EXPECT_EQ((*a)->cov().data(), (*b)->cov().data()) << dims << "/" << n;
    // The same noise given explicitly takes the general path: the same numbers, bit for bit.
    Point explicit_noise = first;
    explicit_noise.noise = noise;
    auto general = promp->condition_promp(explicit_noise, 0.0);
    ASSERT_TRUE(general);
    EXPECT_NE((*general)->cov().data(), (*a)->cov().data());
    EXPECT_TRUE(same_bits((*general)->cov(), (*a)->cov())) << dims << "/" << n;
    EXPECT_TRUE(same_bits((*general)->mean(), (*a)->mean())) << dims << "/" << n;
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
  const auto promp = random_promp(rng, 3, 8, 1e-3);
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

TEST(WeightCovariance, CachedVariancesAreTheDenseOnes) {
  Random rng(83);
  const auto promp = random_promp(rng, 4, 10, 1e-4);
  auto start = promp->condition_promp(full_point(rng, 4), 0.0);
  ASSERT_TRUE(start);
  for (int round = 0; round < 2; ++round) {  // filled, then read from the cache
    const Trajectory t = (*start)->trajectory(50);
    for (int s = 0; s < 50; s += 7) {
      const Gaussian g = (*start)->state(t.phase[static_cast<std::size_t>(s)]);
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(t.std(s, i), std::sqrt(g.cov(i, i)), 1e-12) << round << " " << s << " " << i;
    }
  }
}

// Many threads meeting a fresh ProMP at once fill the shared caches once and all see the serial
// result (TSan runs this: the name carries "Concurren").
TEST(WeightCovariance, ConcurrentFirstUseAgreesWithSerial) {
  Random rng(84);
  const auto make = [] {
    Random r(85);
    return random_promp(r, 4, 10, 1e-3);
  };
  const Point start = full_point(rng, 4);
  const Point target = make_point({0, 1, 2}, {0.2, -0.1, 0.3});
  const auto serial_promp = make();
  const auto serial = serial_promp->condition_promp(start, 0.0).value();
  const Reach serial_reach = serial->reach(target, std::nullopt, ReachOptions{});
  const Trajectory serial_traj = serial->trajectory(50);

  const auto shared = make();
  constexpr int kThreads = 8;
  std::vector<std::shared_ptr<const ProMP>> got(kThreads);
  std::vector<Reach> reach(kThreads);
  std::vector<Trajectory> traj(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      got[t] = shared->condition_promp(start, 0.0).value();
      reach[t] = got[t]->reach(target, std::nullopt, ReachOptions{});
      traj[t] = got[t]->trajectory(50);
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(got[t]->cov().data(), got[0]->cov().data());
    EXPECT_TRUE(same_bits(got[t]->cov(), serial->cov()));
    EXPECT_TRUE(same_bits(got[t]->mean(), serial->mean()));
    EXPECT_EQ(reach[t].phase, serial_reach.phase);
    EXPECT_EQ(reach[t].distance, serial_reach.distance);
    EXPECT_TRUE(same_bits(traj[t].std, serial_traj.std));
    EXPECT_TRUE(same_bits(traj[t].mean, serial_traj.mean));
  }
}

}  // namespace
}  // namespace mpseq::primitives
