// The parse and sample bodies the handlers refuse: status, detail and every problem with its JSON
// pointer, byte for byte. The ranges are the engine's (derivation::check_sample, grammar::
// check_sequence_length); the handlers only read the members' shapes, so these answers also show that
// the engine's problems reach the client unchanged. And the validate operation's summary, the engine's.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "api/grammar_handlers.hpp"
#include "api/grammar_json.hpp"
#include "engine/derivation/limits.hpp"
#include "engine/grammar/limits.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

std::shared_ptr<const grammar::Grammar> tiny() {
  auto g = load_grammar("@name tiny\nS -> a S (0.5) | a (0.5)\n");
  EXPECT_TRUE(g) << (g ? "" : g.error().message);
  return *g;
}

Request with_body(const json& body) {
  Request r;
  r.body = body.dump();
  r.request_id = "r1";
  return r;
}

json refusal(int status, const std::string& detail, const json& errors) {
  const std::string title = status == 413 ? "Content Too Large" : "Unprocessable Content";
  return {{"type", "about:blank"}, {"title", title},   {"status", status},
          {"detail", detail},      {"errors", errors}, {"request_id", "r1"}};
}

json at(const std::string& pointer, const std::string& message) {
  return {{"pointer", pointer}, {"message", message}};
}

void expect_answer(const Response& response, const json& expected) {
  EXPECT_EQ(response.status, expected["status"].get<int>());
  EXPECT_EQ(response.content_type, "application/problem+json");
  EXPECT_EQ(response.body, expected.dump()) << response.body;
}

const std::string kSampleRange = "must be between 1 and " + std::to_string(derivation::limits::kMaxSamples);
const std::string kDepthRange =
    "must be between 1 and " + std::to_string(derivation::limits::kMaxSampleDepth);

TEST(GrammarRequest, SampleCountOutsideItsRange) {
  const auto g = tiny();
  for (std::uint64_t n : {std::uint64_t{0}, std::uint64_t{derivation::limits::kMaxSamples + 1}, UINT64_MAX})
    expect_answer(handle_sample(*g, with_body({{"n", n}})),
                  refusal(422, "invalid sample request", json::array({at("/n", kSampleRange)})));
}

TEST(GrammarRequest, SampleDepthOutsideItsRange) {
  const auto g = tiny();
  for (std::uint64_t d : {std::uint64_t{0}, std::uint64_t{derivation::limits::kMaxSampleDepth + 1}})
    expect_answer(handle_sample(*g, with_body({{"max_depth", d}})),
                  refusal(422, "invalid sample request", json::array({at("/max_depth", kDepthRange)})));
}

TEST(GrammarRequest, SampleShapesAndRangesListedInTheMembersOrder) {
  const auto g = tiny();
  expect_answer(handle_sample(*g, with_body({{"x", 1}, {"n", 0}, {"seed", -1}, {"max_depth", 20000}})),
                refusal(422, "invalid sample request",
                        json::array({at("/x", "unknown member"), at("/n", kSampleRange),
                                     at("/seed", "must not be negative"), at("/max_depth", kDepthRange)})));
  expect_answer(
      handle_sample(*g, with_body({{"n", 1.5}, {"max_depth", -2}})),
      refusal(422, "invalid sample request",
              json::array({at("/n", "must be an integer"), at("/max_depth", "must not be negative")})));
}

TEST(GrammarRequest, SampleAtTheLimitsIsAnswered) {
  const auto g = tiny();
  const auto response = handle_sample(
      *g, with_body({{"n", 3}, {"seed", 5}, {"max_depth", derivation::limits::kMaxSampleDepth}}));
  ASSERT_EQ(response.status, 200) << response.body;
  EXPECT_EQ(json::parse(response.body)["samples"].size(), 3u);
}

// A body of more terminals than the limit is refused on its length alone, before any element is read:
// one problem, not one per element.
TEST(GrammarRequest, ParseSequenceTooLongIsRefusedBeforeItsElements) {
  const auto g = tiny();
  const std::size_t n = grammar::limits::kMaxSequenceLength + 1;
  const json expected = refusal(413,
                                "the sequence has " + std::to_string(n) + " symbols; the limit is " +
                                    std::to_string(grammar::limits::kMaxSequenceLength),
                                json::array({at("/sequence", "too long")}));
  expect_answer(handle_parse(*g, with_body({{"sequence", json(std::vector<std::string>(n, "a"))}})),
                expected);
  expect_answer(handle_parse(*g, with_body({{"sequence", json(std::vector<int>(n, 7))}})), expected);
  expect_answer(handle_parse(*g, with_body({{"sequence", json(std::vector<std::string>(n, "nope"))}})),
                expected);
}

TEST(GrammarRequest, ParseElementsOfTheWrongShapeOrName) {
  const auto g = tiny();
  expect_answer(handle_parse(*g, with_body({{"sequence", {"a", 3}}, {"y", true}})),
                refusal(422, "invalid parse request",
                        json::array({at("/y", "unknown member"), at("/sequence/1", "must be a string")})));
  expect_answer(
      handle_parse(*g, with_body({{"sequence", {"a", "S", "b"}}})),
      refusal(422, "2 symbols of the sequence are not terminals of the grammar",
              json::array({at("/sequence/1", "'S' is a nonterminal; a sequence consists of terminals"),
                           at("/sequence/2", "'b' is not a terminal of grammar 'tiny'")})));
}

// The validate operation sums up a grammar's problems in grammar::problems_summary's sentence, the
// one Grammar::build refuses with: the first problem's message when there is one, else the count.
TEST(GrammarRequest, ValidateSumsUpTheProblemsAsTheEngineDoes) {
  const std::string one = "S -> S (1.0)\n";
  const Response r = handle_validate(one, nullptr);
  ASSERT_EQ(r.status, 422) << r.body;
  const json body = json::parse(r.body);
  ASSERT_EQ(body["errors"].size(), 1u);
  EXPECT_EQ(body["detail"], "the grammar has a problem: " + body["errors"][0]["message"].get<std::string>());
  auto spec = read_grammar_spec(one);
  ASSERT_TRUE(spec);
  auto built = grammar::Grammar::build(std::move(*spec));
  ASSERT_FALSE(built);
  EXPECT_EQ(built.error().message, body["detail"]);

  const json two = json::parse(handle_validate("S -> a (0.5) | b (-0.5)\nT -> a (1.0)\n", nullptr).body);
  ASSERT_GE(two["errors"].size(), 2u);
  EXPECT_EQ(two["detail"], "the grammar has " + std::to_string(two["errors"].size()) + " problems");
}

}  // namespace
}  // namespace mpseq::api
