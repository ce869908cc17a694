#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/random.hpp"

namespace mpseq {
namespace {

TEST(Random, KnownFirstOutputsPinTheSequenceAcrossMachines) {
  // Reference values computed independently from the published xoshiro256** and SplitMix64 algorithms
  // (Python, see the comment in random.cpp); any change to the generator changes every seeded result.
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(state), 0x6E789E6AA1B965F4ULL);
}

TEST(Random, SameSeedSameStreamDifferentSeedDifferent) {
  Random a(7), b(7), c(8);
  std::vector<std::uint64_t> va, vb, vc;
  for (int i = 0; i < 16; ++i) {
    va.push_back(a.next_u64());
    vb.push_back(b.next_u64());
    vc.push_back(c.next_u64());
  }
  EXPECT_EQ(va, vb);
  EXPECT_NE(va, vc);
  auto s0 = Random::stream(7, 0), s1 = Random::stream(7, 1);
  EXPECT_NE(s0.next_u64(), s1.next_u64());
}

TEST(Random, UniformAndBelowAreUniform) {
  Random r(42);
  const int n = 200000;
  std::vector<int> counts(10, 0);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    counts[r.below(10)]++;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
  EXPECT_LT(chi2, 27.88);  // chi-square 9 dof, p = 0.001
}

TEST(Random, NormalHasUnitMoments) {
  Random r(3);
  const int n = 200000;
  double m1 = 0, m2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    m1 += x;
    m2 += x * x;
  }
  m1 /= n;
  m2 /= n;
  EXPECT_NEAR(m1, 0.0, 0.01);
  EXPECT_NEAR(m2, 1.0, 0.015);
}

}  // namespace
}  // namespace mpseq
