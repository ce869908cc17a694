// Every evaluation is bounded — recursion depth, symbol evaluations, a deadline, the caller's
// cancel flag — and hitting a bound is an explained budget_exhausted result, never a hang.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/pick_and_place.hpp"
#include "support/primitives/worlds.hpp"

namespace mpseq::evaluation {
namespace {

Request with_unreachable_viapoint(const primitives::Library& lib) {
  Request r;
  r.transition = testing::make_point(lib, {{"x", 0.0}});
  r.viapoints.push_back({testing::make_point(lib, {{"x", -50.0}}), "far away"});
  r.options.trajectory_samples = 0;
  return r;
}

TEST(Bounds, RecursionWithAnUnreachableViapointStopsAtTheDepthBound) {
  const auto g = testing::make_grammar("S -> forth back S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library();
  Request r = with_unreachable_viapoint(*lib);
  r.options.max_depth = 64;
  auto result = evaluate(*g, *lib, r);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, Status::budget_exhausted);
  EXPECT_EQ(result->bound, Bound::max_depth);
  EXPECT_NE(result->reason.find("max_depth"), std::string::npos) << result->reason;
  // Linear in the depth: each level tries its two rules and runs forth and back after each.
  EXPECT_LE(result->stats.evaluations, 6u * 64u + 6u);
  EXPECT_EQ(result->stats.deepest, 65u);
  ASSERT_FALSE(result->failures.empty());
  // The unvisited via-point is named, with the closest miss.
  bool named = false;
  for (const auto& f : result->failures)
    named = named || (f.assertion == Failure::Assertion::viapoints_empty && f.label == "far away");
  EXPECT_TRUE(named);
}

TEST(Bounds, ExponentialSearchStopsAtTheEvaluationBound) {
  const auto g = testing::make_grammar("S -> S S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library();
  Request r = with_unreachable_viapoint(*lib);
  r.options.max_depth = 1000;
  r.options.max_evaluations = 5000;
  r.options.deadline_ms = 60'000;
  auto result = evaluate(*g, *lib, r);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, Status::budget_exhausted);
  EXPECT_EQ(result->bound, Bound::max_evaluations);
  EXPECT_EQ(result->stats.evaluations, 5000u);
  EXPECT_NE(result->reason.find("5000 symbol evaluations"), std::string::npos) << result->reason;
}

TEST(Bounds, TheDeadlineIsCheckedInsideTheSearch) {
  const auto g = testing::make_grammar("S -> S S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library();
  Request r = with_unreachable_viapoint(*lib);
  r.options.max_depth = 100000;
  r.options.max_evaluations = 1'000'000'000'000ull;
  r.options.deadline_ms = 20;
  auto result = evaluate(*g, *lib, r);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, Status::budget_exhausted);
  EXPECT_EQ(result->bound, Bound::deadline);
  EXPECT_NE(result->reason.find("deadline"), std::string::npos);
}

TEST(Bounds, TheCancelFlagStopsAnotherThreadsSearch) {
  const auto g = testing::make_grammar("S -> S S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library();
  Request r = with_unreachable_viapoint(*lib);
  r.options.max_depth = 100000;
  r.options.max_evaluations = 1'000'000'000'000ull;
  r.options.deadline_ms = 600'000;
  std::atomic<bool> cancel{false};
  std::atomic<std::uint64_t> progress{0};
  std::thread canceller([&] {
    while (progress.load() < 1000) std::this_thread::yield();
    cancel = true;
  });
  auto result = evaluate(*g, *lib, r, Control{&cancel, &progress});
  canceller.join();
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, Status::budget_exhausted);
  EXPECT_EQ(result->bound, Bound::cancelled);
  EXPECT_GE(progress.load(), 1000u);
  EXPECT_EQ(progress.load(), result->stats.evaluations) << "progress ends at the final count";
}

TEST(Bounds, DeepDerivationsNeedNoCallStack) {
  // 20 000 steps through 10 000 via-points: far deeper than a recursive evaluator's stack allows.
  const auto g = testing::make_grammar("S -> forth back S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library(3);
  const int n = 10000;
  Request r;
  r.transition = testing::make_point(*lib, {{"x", 0.0}});
  for (int i = 0; i < n; ++i) r.viapoints.push_back({testing::make_point(*lib, {{"x", 0.5}}), ""});
  r.options.max_depth = n + 100;
  r.options.max_evaluations = 100 * n;
  r.options.deadline_ms = 600'000;
  r.options.trajectory_samples = 0;
  r.seed = 3;
  auto result = evaluate(*g, *lib, r);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, Status::solved) << result->reason;
  const auto& seq = result->sequences[0];
  // Forth passes the via-point on its way, back then finds the next one there at its start… each
  // primitive passes one, so n via-points take n or more primitives.
  EXPECT_GE(seq.steps.size(), static_cast<std::size_t>(n));
  std::size_t passed = 0;
  for (const auto& s : seq.steps) passed += s.consumed.size();
  EXPECT_EQ(passed, static_cast<std::size_t>(n));
  EXPECT_GE(result->stats.deepest, static_cast<std::uint32_t>(n / 2));
}

TEST(Bounds, MostProbableIsBoundedToo) {
  const auto g = testing::make_grammar("S -> S S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library();
  Request r = with_unreachable_viapoint(*lib);
  r.mode = Mode::most_probable;
  r.options.max_depth = 1000;
  r.options.max_evaluations = 3000;
  auto result = evaluate(*g, *lib, r);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, Status::budget_exhausted);
  EXPECT_EQ(result->bound, Bound::max_evaluations);
  EXPECT_LE(result->stats.evaluations, 3000u);
}

}  // namespace
}  // namespace mpseq::evaluation
