// A point assembled from (dimension, value) pairs keeps its dimensions ascending, each value with its
// own dimension, whatever order the pairs come in.
#include <algorithm>

#include <gtest/gtest.h>

#include "engine/primitives/point.hpp"

namespace mpseq::primitives {
namespace {

TEST(PointFrom, SortsTheDimensionsAndKeepsEachValueWithItsDimension) {
  const Point p = point_from({{3, 0.25}, {0, -1.5}, {2, 7.0}});
  EXPECT_EQ(p.dims, (std::vector<int>{0, 2, 3}));
  ASSERT_EQ(p.values.size(), 3);
  EXPECT_EQ(p.values[0], -1.5);
  EXPECT_EQ(p.values[1], 7.0);
  EXPECT_EQ(p.values[2], 0.25);
  EXPECT_FALSE(p.noise.has_value());
  EXPECT_EQ(p.size(), 3u);
}

TEST(PointFrom, GivesThePointOfEveryOrderOfThePairs) {
  std::vector<std::pair<int, double>> pairs{{1, 0.1}, {4, 0.4}, {0, 0.0}, {2, 0.2}};
  const Point reference = point_from(pairs);
  std::sort(pairs.begin(), pairs.end());
  do {
    const Point p = point_from(pairs);
    EXPECT_EQ(p.dims, reference.dims);
    EXPECT_EQ(p.values, reference.values);
  } while (std::next_permutation(pairs.begin(), pairs.end()));
  for (std::size_t i = 0; i < reference.dims.size(); ++i)
    EXPECT_EQ(reference.values[static_cast<Eigen::Index>(i)], 0.1 * reference.dims[i]);
}

TEST(PointFrom, NoPairsIsThePointWithoutDimensions) {
  const Point p = point_from({});
  EXPECT_TRUE(p.dims.empty());
  EXPECT_EQ(p.values.size(), 0);
  EXPECT_EQ(p.size(), 0u);
}

}  // namespace
}  // namespace mpseq::primitives
