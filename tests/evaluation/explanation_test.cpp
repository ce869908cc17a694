// Unsolvable requests say which assert failed where, most specific first, in a sentence a
// non-expert understands and in machine-readable form.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/pick_and_place.hpp"

namespace mpseq::evaluation {
namespace {

using ::testing::HasSubstr;

Result run(const Request& r) {
  const auto g = testing::make_grammar(testing::kPickAndPlaceGrammar);
  const auto lib = testing::pick_and_place_library();
  auto result = evaluate(*g, *lib, r);
  EXPECT_TRUE(result);
  return std::move(result).value();
}

TEST(Explanation, AStoneNoPickReachesNamesBothPicksAndTheClosestMiss) {
  const auto lib = testing::pick_and_place_library();
  // y = 0.55 is 5 σ beyond both picks' reach (they end at y 0.30 ± 0.05).
  Request r = testing::pick_and_place_request(*lib, 0.70, 0.55, 0.50, -0.30);
  const Result result = run(r);
  ASSERT_EQ(result.status, Status::unsolvable);
  ASSERT_FALSE(result.failures.empty());
  const Failure& f = result.failures[0];
  EXPECT_EQ(f.assertion, Failure::Assertion::reachable_target);
  EXPECT_EQ(f.keyword, "stone");
  EXPECT_EQ(f.label, "4");
  ASSERT_EQ(f.primitives.size(), 2u);
  EXPECT_EQ(f.primitive, "pick_far") << "pick_far ends closer to x 0.70";
  EXPECT_EQ(f.dimension, 1) << "y is the dimension that misses";
  EXPECT_GT(f.distance, 2.0);
  EXPECT_EQ(f.symbol_path, (std::vector<std::string>{"START", "MOVE", f.terminal}));
  EXPECT_EQ(f.point.size(), 3u);
  EXPECT_THAT(
      f.message,
      HasSubstr("no primitive that uses stone 4 (pick_near, pick_far) reaches it: pick_far misses by"));
  EXPECT_THAT(f.message, HasSubstr("σ in y"));
  EXPECT_THAT(result.reason, HasSubstr("No primitive that uses stone 4"));
}

TEST(Explanation, AFieldNoPlaceReachesIsMoreSpecificThanEarlierFailures) {
  const auto lib = testing::pick_and_place_library();
  // A near stone (pick_far fails on it at step 0) and a field off the board (both places fail at step 2).
  Request r = testing::pick_and_place_request(*lib, 0.45, 0.30, 0.50, -0.60);
  const Result result = run(r);
  ASSERT_EQ(result.status, Status::unsolvable);
  ASSERT_GE(result.failures.size(), 2u);
  EXPECT_EQ(result.failures[0].keyword, "field");
  EXPECT_EQ(result.failures[0].progress, 2u) << "after pick_near and close";
  EXPECT_EQ(result.failures[0].primitives.size(), 2u);
  ASSERT_EQ(result.failures[0].symbol_path.size(), 5u);  // START MOVE TO LEFT|RIGHT place_*
  EXPECT_EQ(result.failures[0].symbol_path[2], "TO");
  EXPECT_EQ(result.failures[1].keyword, "stone");
  EXPECT_EQ(result.failures[1].primitives, (std::vector<std::string>{"pick_far"}));
  EXPECT_THAT(result.failures[1].message,
              HasSubstr("pick_far, the only primitive that uses stone 4, does not reach it"));
}

TEST(Explanation, NoTargetLeft) {
  const auto lib = testing::pick_and_place_library();
  Request r = testing::pick_and_place_request(*lib, 0.45, 0.30, 0.50, -0.30);
  r.targets[0].points.clear();  // "field": []
  const Result result = run(r);
  ASSERT_EQ(result.status, Status::unsolvable);
  EXPECT_EQ(result.failures[0].assertion, Failure::Assertion::target_present);
  EXPECT_THAT(result.failures[0].message,
              HasSubstr("another field target, but all 0 given were already used"));
}

TEST(Explanation, AStartThePrimitivesCannotLeave) {
  const auto lib = testing::pick_and_place_library();
  Request r = testing::pick_and_place_request(*lib, 0.45, 0.30, 0.50, -0.30);
  r.transition = testing::make_point(*lib, {{"z", 1.5}});  // far above every pick's start
  const Result result = run(r);
  ASSERT_EQ(result.status, Status::unsolvable);
  EXPECT_EQ(result.failures[0].assertion, Failure::Assertion::reachable_transition);
  EXPECT_EQ(result.failures[0].dimension, 2);
  EXPECT_THAT(result.failures[0].message, HasSubstr("cannot start from the start position"));
  EXPECT_THAT(result.failures[0].message, HasSubstr("in z"));
}

TEST(Explanation, AnUnvisitedViapointNamesTheClosestMiss) {
  const auto lib = testing::pick_and_place_library();
  Request r = testing::pick_and_place_request(*lib, 0.45, 0.30, 0.50, -0.30);
  r.viapoints.push_back({testing::make_point(*lib, {{"x", 3.0}}), "obstacle"});
  const Result result = run(r);
  ASSERT_EQ(result.status, Status::unsolvable);
  const Failure& f = result.failures[0];
  EXPECT_EQ(f.assertion, Failure::Assertion::viapoints_empty);
  EXPECT_EQ(f.progress, 5u);
  EXPECT_EQ(f.label, "obstacle");
  EXPECT_FALSE(f.primitive.empty());
  EXPECT_THAT(f.message, HasSubstr("leaves via-point obstacle {x: 3.000} unvisited: the closest primitive"));
}

}  // namespace
}  // namespace mpseq::evaluation
