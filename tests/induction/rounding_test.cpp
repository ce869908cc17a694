// The probabilities a learned grammar writes: exact sums and no zero for any number of rules.
#include <numeric>

#include "engine/induction/baselines.hpp"
#include "engine/induction/rounding.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

TEST(Rounding, FourDecimalsSumToOneAndKeepEveryRule) {
  const auto r = rounded({0.333333, 0.333333, 0.333334});
  EXPECT_NEAR(std::accumulate(r.begin(), r.end(), 0.0), 1.0, 1e-12);
  for (double x : r) EXPECT_NEAR(x, 1.0 / 3.0, 1e-4);
  const auto tiny = rounded({1e-9, 1.0 - 1e-9});
  EXPECT_DOUBLE_EQ(tiny[0], 1e-4);
  EXPECT_DOUBLE_EQ(tiny[1], 1.0 - 1e-4);
}

TEST(Rounding, ManyRulesGetMoreDecimalsAndStillSumToOne) {
  // 10 of count 21, 989 of count 19, one of 999: four decimals each would sum to 1.0001.
  std::vector<double> counts(10, 21.0);
  counts.insert(counts.end(), 989, 19.0);
  counts.push_back(999.0);
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  std::vector<double> p;
  for (double c : counts) p.push_back(c / total);
  const auto r = rounded(p);
  EXPECT_NEAR(std::accumulate(r.begin(), r.end(), 0.0), 1.0, 1e-9);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_GT(r[k], 0.0);
    EXPECT_NEAR(r[k], p[k], 1e-5);
  }
  // The grammar that memorises those demonstrations builds.
  SequenceCorpus corpus;
  for (std::size_t k = 0; k < counts.size(); ++k)
    corpus.sequences.push_back({{"a", "t" + std::to_string(k)}, static_cast<std::uint64_t>(counts[k]), ""});
  EXPECT_TRUE(build(memorise(corpus)));
}

}  // namespace
}  // namespace mpseq::induction::testing
