// The documents of an asynchronous job: each is the JSON value docs/api.md gives, checked against
// the same value built as a nlohmann tree; a stored success keeps the handler's text byte for byte
// behind the id it gains.
#include "api/job_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "api/problem.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

TEST(JobJson, TheStatusOfAJobNotEndedCarriesItsKindsProgress) {
  EXPECT_EQ(json::parse(job_status_text("a1", "running", {JobKind::sequence, 12, std::nullopt})),
            json({{"id", "a1"}, {"status", "running"}, {"progress", {{"evaluations", 12}}}}));
  EXPECT_EQ(
      json::parse(job_status_text("b2", "queued", {JobKind::induction, 0, std::nullopt})),
      json({{"id", "b2"}, {"status", "queued"}, {"progress", {{"proposals", 0}, {"best_score", nullptr}}}}));
  EXPECT_EQ(json::parse(job_status_text("b2", "running", {JobKind::induction, 9, -3.5}))["progress"],
            json({{"proposals", 9}, {"best_score", -3.5}}));
  EXPECT_EQ(json::parse(job_cancelling_text("c3")), json({{"id", "c3"}, {"status", "cancelling"}}));
}

TEST(JobJson, WithIdPutsTheIdFirstAndKeepsTheRestOfTheText) {
  EXPECT_EQ(with_id(R"({"status":"solved","x":[1.5,2]})", "q\"1"),
            R"({"id":"q\"1","status":"solved","x":[1.5,2]})");
  EXPECT_EQ(with_id("{ }", "q"), R"({"id":"q" })");
  EXPECT_EQ(with_id("{}", "q"), R"({"id":"q"})");
  EXPECT_EQ(with_id("[1]", "q"), R"({"id":"q"})");
}

TEST(JobJson, AStoredSequenceIsTheAnswerWithItsId) {
  auto answer = json_response(200, R"({"bound":"deadline","status":"budget_exhausted"})");
  answer.outcome = "budget_exhausted";
  for (const bool cancel_asked : {false, true})
    EXPECT_EQ(stored_result_text("s1", answer, cancel_asked, {}),
              R"({"id":"s1","bound":"deadline","status":"budget_exhausted"})");
}

// A search cut by the cancel answers 200: it ended cancelled only when the flag was set and its
// bound is the cancel, and then it is stored as a cancelled job, like an induction's 499.
TEST(JobJson, ASequenceCutByItsCancelIsStoredCancelledWithItsProgress) {
  auto cut = json_response(200, R"({"bound":"cancelled","draws":0,"status":"budget_exhausted"})");
  cut.outcome = "budget_exhausted";
  EXPECT_TRUE(ended_cancelled(JobKind::sequence, cut, true));
  EXPECT_FALSE(ended_cancelled(JobKind::sequence, cut, false));
  EXPECT_FALSE(ended_cancelled(JobKind::induction, cut, true)) << "an induction's 200 is finished";
  const JobProgress progress{JobKind::sequence, 7, std::nullopt};
  EXPECT_EQ(json::parse(stored_result_text("s2", cut, true, progress)),
            json({{"id", "s2"}, {"status", "cancelled"}, {"progress", {{"evaluations", 7}}}}));
  EXPECT_EQ(stored_result_text("s2", cut, false, progress),
            R"({"id":"s2","bound":"cancelled","draws":0,"status":"budget_exhausted"})");

  auto solved = json_response(200, R"({"seed":0,"status":"solved"})");
  solved.outcome = "solved";
  EXPECT_FALSE(ended_cancelled(JobKind::sequence, solved, true));
  const auto cancelled_problem = problem(499, "Client Closed Request", "cancelled", {}, "r");
  for (const auto kind : {JobKind::sequence, JobKind::induction}) {
    EXPECT_TRUE(ended_cancelled(kind, cancelled_problem, true));
    EXPECT_FALSE(ended_cancelled(kind, cancelled_problem, false));
  }
}

TEST(JobJson, AStoredInductionIsTheAnswerFinishedWithItsId) {
  const auto answer = json_response(201, R"({"stored":true,"text":"S -> a"})");
  const auto text = stored_result_text("i1", answer, false, {JobKind::induction, 4, 1.0});
  EXPECT_EQ(json::parse(text),
            json({{"id", "i1"}, {"status", "finished"}, {"stored", true}, {"text", "S -> a"}}));
}

TEST(JobJson, AFailureIsCancelledWhenTheJobWasCancelledElseFailedWithItsProblem) {
  const auto problem_answer =
      problem(422, "Unprocessable Content", "bad", {Problem{"/seed", "not a number"}}, "r");
  for (const auto kind : {JobKind::sequence, JobKind::induction}) {
    const JobProgress progress{kind, 5, std::nullopt};
    EXPECT_EQ(json::parse(stored_result_text("f1", problem_answer, false, progress)),
              json({{"id", "f1"}, {"status", "failed"}, {"error", json::parse(problem_answer.body)}}));
    EXPECT_EQ(json::parse(stored_result_text("f1", problem_answer, true, progress)),
              json::parse(job_status_text("f1", "cancelled", progress)));
  }
}

}  // namespace
}  // namespace mpseq::api
