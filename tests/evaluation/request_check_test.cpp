// Grammar, library and request are checked against each other before anything is evaluated:
// every problem a clear, located error rather than a silent wrong answer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/pick_and_place.hpp"

namespace mpseq::evaluation {
namespace {

using ::testing::HasSubstr;

struct Fixture {
  std::shared_ptr<const grammar::Grammar> g = testing::make_grammar(testing::kPickAndPlaceGrammar);
  std::shared_ptr<const primitives::Library> lib = testing::pick_and_place_library();
  Request ok() const { return testing::pick_and_place_request(*lib, 0.45, 0.30, 0.50, -0.30); }
};

bool has_problem(const std::vector<Problem>& problems, const std::string& where, const std::string& text) {
  for (const auto& p : problems)
    if (p.where == where && p.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(RequestCheck, AValidRequestHasNoProblems) {
  Fixture f;
  EXPECT_TRUE(check_request(*f.g, *f.lib, f.ok()).empty());
}

TEST(RequestCheck, AKeywordNoTargetKeyCouldFill) {
  Fixture f;
  Request r = f.ok();
  r.targets.erase(r.targets.begin());  // no "field" key at all
  const auto problems = check_request(*f.g, *f.lib, r);
  EXPECT_TRUE(has_problem(problems, "/targets", "terminal 'place_left' consumes 'field' targets"));
  EXPECT_TRUE(has_problem(problems, "/targets", "terminal 'place_right' consumes 'field' targets"));
  auto result = evaluate(*f.g, *f.lib, r);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::invalid_input);
}

TEST(RequestCheck, PointsOutsideTheLibrarysDimensions) {
  Fixture f;
  Request r = f.ok();
  r.targets[1].points[0].point.dims = {0, 7};
  r.targets[1].points[0].point.values = Eigen::Vector2d(0.1, 0.2);
  r.viapoints.push_back({testing::make_point(*f.lib, {{"x", 0.1}}), ""});
  r.viapoints[0].point.values[0] = std::numeric_limits<double>::quiet_NaN();
  r.transition.dims = {2, 1, 3, 0};
  const auto problems = check_request(*f.g, *f.lib, r);
  EXPECT_TRUE(has_problem(problems, "/targets/stone/0/point", "dimension index 7"));
  EXPECT_TRUE(has_problem(problems, "/viapoints/0", "finite"));
  EXPECT_TRUE(has_problem(problems, "/transition", "once each"));
}

TEST(RequestCheck, OptionsOutOfRange) {
  Fixture f;
  Request r = f.ok();
  r.options.k_sigma = -1;
  r.options.deadline_ms = std::nan("");
  r.options.max_depth = 0;
  r.options.trajectory_samples = 1'000'000;
  r.n = 0;
  const auto problems = check_request(*f.g, *f.lib, r);
  EXPECT_TRUE(has_problem(problems, "/options/k_sigma", "> 0"));
  EXPECT_TRUE(has_problem(problems, "/options/deadline_ms", "> 0"));
  EXPECT_TRUE(has_problem(problems, "/options/max_depth", "at least 1"));
  EXPECT_TRUE(has_problem(problems, "/options/trajectory_samples", "between 0"));
  EXPECT_TRUE(has_problem(problems, "/n", "between 1"));
  // The options' problems are check_options' own, which a request's reader also calls.
  const auto options = check_options(r.options);
  EXPECT_EQ(options.size(), 4u);
  for (const auto& p : options) EXPECT_TRUE(has_problem(problems, p.where, p.message)) << p.where;
  EXPECT_TRUE(check_options(f.ok().options).empty());
}

TEST(RequestCheck, TrajectoryPhasesOutOfRange) {
  Fixture f;
  Request r = f.ok();
  r.options.trajectory_phases = {0.0, 0.5, std::nan(""), 1.5};
  EXPECT_TRUE(has_problem(check_request(*f.g, *f.lib, r), "/options/trajectory/phases/2", "[0, 1]"));
  r.options.trajectory_phases.assign(10001, 0.5);
  EXPECT_TRUE(has_problem(check_request(*f.g, *f.lib, r), "/options/trajectory/phases", "limit"));
  r.options.trajectory_phases = {0.0, 1.0};
  EXPECT_TRUE(check_request(*f.g, *f.lib, r).empty());
}

TEST(RequestCheck, UnknownStartSymbol) {
  Fixture f;
  Request r = f.ok();
  r.start = "MOVE";  // a nonterminal, but not a start symbol
  EXPECT_TRUE(has_problem(check_request(*f.g, *f.lib, r), "/start", "not a start symbol"));
}

TEST(RequestCheck, ATerminalWithoutAPrimitive) {
  Fixture f;
  auto lib = std::make_shared<primitives::Library>(*f.lib);
  lib->primitives.erase("home");
  auto result = evaluate(*f.g, *lib, f.ok());
  ASSERT_FALSE(result);
  ASSERT_FALSE(result.error().problems.empty());
  EXPECT_THAT(result.error().problems[0].message, HasSubstr("terminal 'home' runs primitive 'home'"));
}

}  // namespace
}  // namespace mpseq::evaluation
