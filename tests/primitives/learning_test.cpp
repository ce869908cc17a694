// Learning a ProMP from demonstrations drawn from a known ProMP recovers its mean and covariance.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/primitives/learning.hpp"
#include "engine/primitives/limits.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

// Demonstrations y(t) = Phi(t) w (+ noise), w ~ N(mean, cov), lengths 25..74, uneven time stamps
// over an arbitrary interval (so the normalisation to [0, 1] is exercised).
std::vector<MovementRecording> draw_demonstrations(Random& rng, const GaussianBasis& basis, int dims,
                                                   const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                                                   int count, double noise_sd) {
  std::vector<MovementRecording> demos;
  for (int k = 0; k < count; ++k) {
    const Eigen::VectorXd w = testing::sample_gaussian(rng, mean, cov);
    const int t = 25 + static_cast<int>(rng.below(50));
    MovementRecording d;
    d.time.resize(t);
    double clock = 3.0 + rng.uniform();
    for (int i = 0; i < t; ++i) {
      d.time[i] = clock;
      clock += 0.5 + rng.uniform();
    }
    const Eigen::VectorXd z = (d.time.array() - d.time[0]) / (d.time[t - 1] - d.time[0]);
    const Eigen::MatrixXd phi = basis.matrix(z);
    d.points.resize(t, dims);
    for (int j = 0; j < dims; ++j)
      for (int i = 0; i < t; ++i)
        d.points(i, j) = phi.row(i).dot(w.segment(j * basis.n, basis.n)) + noise_sd * rng.normal();
    demos.push_back(std::move(d));
  }
  return demos;
}

TEST(ProMPLearning, RecoversMeanAndCovarianceOfAKnownProMP) {
  Random rng(41);
  const int dims = 2, n = 5;
  const GaussianBasis basis{n, 0.5};
  const Eigen::Index size = dims * n;
  const Eigen::VectorXd mean = testing::normal_vector(rng, size);
  const Eigen::MatrixXd cov = testing::random_spd(rng, size, 0.5, 0.05);
  const int count = 4000;
  auto learned =
      learn_promp(draw_demonstrations(rng, basis, dims, mean, cov, count, 1e-4), dims, LearnOptions{basis});
  ASSERT_TRUE(learned.has_value()) << learned.error().message;
  // Sampling error of a mean is sigma / sqrt(count); of a covariance entry about
  // sqrt((S_ii S_jj + S_ij^2) / count). Allow 5 of those.
  for (Eigen::Index i = 0; i < size; ++i) {
    EXPECT_NEAR((*learned)->mean()[i], mean[i], 5.0 * std::sqrt(cov(i, i) / count)) << i;
    for (Eigen::Index j = 0; j < size; ++j) {
      const double se = std::sqrt((cov(i, i) * cov(j, j) + cov(i, j) * cov(i, j)) / count);
      EXPECT_NEAR((*learned)->cov()(i, j), cov(i, j), 5.0 * se + 1e-5) << i << "," << j;
    }
  }
  // The residual noise estimate is the injected variance (1e-8) up to the floor.
  EXPECT_LT((*learned)->noise().maxCoeff(), 1e-7);
}

TEST(ProMPLearning, EstimatesObservationNoiseFromResiduals) {
  Random rng(42);
  const GaussianBasis basis{6, 0.6};
  const Eigen::VectorXd mean = testing::normal_vector(rng, 6);
  const Eigen::MatrixXd cov = testing::random_spd(rng, 6, 0.1);
  const double sd = 0.05;
  auto learned = learn_promp(draw_demonstrations(rng, basis, 1, mean, cov, 400, sd), 1, LearnOptions{basis});
  ASSERT_TRUE(learned.has_value());
  // Residuals of a 6-parameter fit on ~50 samples: variance a little below sd^2 (dof loss ~12%).
  EXPECT_NEAR((*learned)->noise()[0], sd * sd, 0.25 * sd * sd);
}

TEST(ProMPLearning, EvenlySpacedWhenNoTimeAndFewerSamplesThanWeights) {
  MovementRecording a, b;
  a.points = Eigen::MatrixXd{{0.0}, {0.5}, {1.0}};
  b.points = Eigen::MatrixXd{{0.0}, {0.25}, {0.5}, {0.75}, {1.0}};  // a different length
  LearnOptions options;
  options.basis.n = 10;  // more weights than samples: the ridge keeps it solvable
  auto learned = learn_promp({a, b}, 1, options);
  ASSERT_TRUE(learned.has_value()) << learned.error().message;
  EXPECT_NEAR((*learned)->state(0.0).mean[0], 0.0, 0.05);
  EXPECT_NEAR((*learned)->state(0.5).mean[0], 0.5, 0.05);
  EXPECT_NEAR((*learned)->endpoint()[0], 1.0, 0.05);
}

TEST(ProMPLearning, BadDemonstrationsNameTheirField) {
  LearnOptions options;
  MovementRecording one;
  one.points = Eigen::MatrixXd{{0.0}};
  auto r = learn_promp({one}, 1, options);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().problems.at(0).where, "/demonstrations/0/points");
  MovementRecording backwards;
  backwards.points = Eigen::MatrixXd{{0.0}, {1.0}, {2.0}};
  backwards.time = Eigen::Vector3d(0.0, 2.0, 1.0);
  r = learn_promp({backwards}, 1, options);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().problems.at(0).where, "/demonstrations/0/time/2");
  EXPECT_FALSE(learn_promp({}, 1, options).has_value());
  options.basis.n = 0;
  EXPECT_FALSE(learn_promp({backwards}, 1, options).has_value());
}

// A demonstration has one check, recording_problem, at the place given: each defect named, a sound
// demonstration none, and check_demonstrations refuses with the same problem at its index; the count
// of demonstrations likewise has check_demonstration_count alone.
TEST(ProMPLearning, EachDemonstrationIsCheckedInOnePlace) {
  MovementRecording ok;
  ok.points = Eigen::MatrixXd{{0.0, 1.0}, {1.0, 2.0}, {2.0, 3.0}};
  ok.time = Eigen::Vector3d(0.0, 0.5, 2.0);
  EXPECT_FALSE(recording_problem(ok, 2, "/d").has_value());
  const auto expect = [](const MovementRecording& demo, const std::string& where,
                         const std::string& message) {
    const auto p = recording_problem(demo, 2, "/d");
    ASSERT_TRUE(p.has_value()) << message;
    EXPECT_EQ(p->where, where);
    EXPECT_EQ(p->message, message);
  };
  MovementRecording bad = ok;
  bad.points = Eigen::MatrixXd{{0.0, 1.0}};
  bad.time.resize(0);
  expect(bad, "/d/points", "a demonstration needs at least 2 samples");
  bad = ok;
  bad.points = Eigen::MatrixXd{{0.0}, {1.0}, {2.0}};
  expect(bad, "/d/points", "every sample must give every dimension");
  bad = ok;
  bad.points(1, 1) = NAN;
  expect(bad, "/d/points", "samples must be finite");
  bad = ok;
  bad.time = Eigen::Vector2d(0.0, 1.0);
  expect(bad, "/d/time", "needs one stamp per sample");
  bad = ok;
  bad.time[0] = INFINITY;
  expect(bad, "/d/time", "stamps must be finite");
  bad = ok;
  bad.time[2] = 0.5;
  expect(bad, "/d/time/2", "time must increase strictly");
  auto refused = check_demonstrations({ok, bad}, 2);
  ASSERT_FALSE(refused);
  ASSERT_EQ(refused.error().problems.size(), 1u);
  EXPECT_EQ(refused.error().problems[0].where, "/demonstrations/1/time/2");
  EXPECT_EQ(refused.error().problems[0].message, "time must increase strictly");

  const auto limit = static_cast<std::size_t>(limits::kMaxDemonstrations);
  EXPECT_TRUE(check_demonstration_count(limit));
  const auto too_many = check_demonstration_count(limit + 1);
  ASSERT_FALSE(too_many);
  EXPECT_EQ(too_many.error().code, ErrorCode::limit_exceeded);
  const auto all = check_demonstrations(std::vector<MovementRecording>(limit + 1, ok), 2);
  ASSERT_FALSE(all);
  EXPECT_EQ(all.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(all.error().message, too_many.error().message);
  EXPECT_TRUE(check_demonstrations(std::vector<MovementRecording>(limit, ok), 2));
}

}  // namespace
}  // namespace mpseq::primitives
