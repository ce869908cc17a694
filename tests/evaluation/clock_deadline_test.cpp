// The deadline follows the clock the caller passes in the request's control: with a clock that
// advances a fixed step at every reading, the search stops at an exact, reproducible point.
#include <gtest/gtest.h>

#include <chrono>

#include "engine/core/clock.hpp"
#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/pick_and_place.hpp"
#include "support/primitives/worlds.hpp"

namespace mpseq::evaluation {
namespace {

// Each reading is `step` later than the one before; it starts at the clock's epoch.
class SteppingClock final : public Clock {
 public:
  explicit SteppingClock(std::chrono::milliseconds step) : step_(step) {}
  time_point now() const override {
    ++readings_;
    return time_point{} + step_ * readings_;
  }
  std::int64_t readings() const { return readings_; }

 private:
  std::chrono::milliseconds step_;
  mutable std::int64_t readings_ = 0;  // a fake clock's own state: it is the test's, not the engine's
};

// An exponential search that never succeeds: only a bound ends it.
Request endless(const primitives::Library& lib) {
  Request r;
  r.transition = testing::make_point(lib, {{"x", 0.0}});
  r.viapoints.push_back({testing::make_point(lib, {{"x", -50.0}}), "far away"});
  r.options.trajectory_samples = 0;
  r.options.max_depth = 100000;
  r.options.max_evaluations = 1'000'000'000'000ull;
  return r;
}

TEST(ClockDeadline, ASteppingClockStopsTheSearchAtTheExpectedEvaluation) {
  const auto g = testing::make_grammar("S -> S S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library();
  Request r = endless(*lib);
  r.options.deadline_ms = 250;
  for (int step_ms : {1, 5, 25}) {
    SteppingClock clock{std::chrono::milliseconds(step_ms)};
    Control control;
    control.clock = &clock;
    auto result = evaluate(*g, *lib, r, control);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, Status::budget_exhausted);
    EXPECT_EQ(result->bound, Bound::deadline);
    // Reading 1 starts the budget (deadline at 1 + 250 / step readings); evaluation k reads the
    // clock once more, as reading k + 1, so the first evaluation at or past the deadline is 250 / step.
    EXPECT_EQ(result->stats.evaluations, static_cast<std::uint64_t>(250 / step_ms)) << "step " << step_ms;
    // One more reading for the elapsed time, on the same clock.
    EXPECT_EQ(clock.readings(), static_cast<std::int64_t>(250 / step_ms) + 2);
    EXPECT_DOUBLE_EQ(result->stats.elapsed_ms, static_cast<double>((clock.readings() - 1) * step_ms));
    EXPECT_NE(result->reason.find("deadline of 250 ms"), std::string::npos) << result->reason;
  }
}

TEST(ClockDeadline, AStoppedClockNeverReachesTheDeadline) {
  // The engine reads no other clock: with time standing still, only the evaluation bound stops it.
  struct Stopped final : Clock {
    time_point now() const override { return time_point{}; }
  } clock;
  const auto g = testing::make_grammar("S -> S S (0.5) | forth back (0.5)\n");
  const auto lib = testing::line_library();
  Request r = endless(*lib);
  r.options.deadline_ms = 1;
  r.options.max_evaluations = 3000;
  Control control;
  control.clock = &clock;
  auto result = evaluate(*g, *lib, r, control);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->bound, Bound::max_evaluations);
  EXPECT_EQ(result->stats.evaluations, 3000u);
  EXPECT_EQ(result->stats.elapsed_ms, 0.0);
}

}  // namespace
}  // namespace mpseq::evaluation
