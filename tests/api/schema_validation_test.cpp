// validate_against_schema on wrong bodies of every size: the problems of a small one all located,
// a huge one's first problems found in bounded time and memory (issue 21: 8 MiB of wrong rules took
// 12 s and GBs), the same first problems whatever follows them.
#include <gtest/gtest.h>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "api/schema_validation.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The fastest of three validations, in this thread's processor time.
double fastest_validation(const char* schema, const json& document) {
  double fastest = 1e300;
  for (int i = 0; i < 3; ++i) {
    const double start = cpu_seconds();
    const auto result = validate_against_schema(schema, document);
    fastest = std::min(fastest, cpu_seconds() - start);
  }
  return fastest;
}

json rules_of_empty_objects(std::size_t n) {
  json rules = json::array();
  for (std::size_t i = 0; i < n; ++i) rules.push_back(json::object());
  return {{"rules", std::move(rules)}};
}

json valid_rules(std::size_t n) {
  json rules = json::array();
  for (std::size_t i = 0; i < n; ++i) rules.push_back({{"lhs", "S"}, {"rhs", {"a", "b"}}, {"p", 0.5}});
  return {{"rules", std::move(rules)}};
}

TEST(SchemaValidation, ASmallWrongBodyHasEveryProblemLocated) {
  const auto r = validate_against_schema("grammar.json", rules_of_empty_objects(10));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::invalid_input);
  // Per rule: lhs and rhs missing, then the item; then the property holding them.
  ASSERT_EQ(r.error().problems.size(), 31u);
  EXPECT_EQ(r.error().problems[0].where, "/rules/0");
  EXPECT_EQ(r.error().problems[0].message, "Missing required property 'lhs'.");
  EXPECT_EQ(r.error().problems[1].message, "Missing required property 'rhs'.");
  EXPECT_EQ(r.error().problems[2].where, "/rules");
  EXPECT_EQ(r.error().problems[2].message, "Failed to validate item #0 in array.");
  EXPECT_EQ(r.error().problems[30].where, "");
  EXPECT_EQ(r.error().message,
            "the body does not match the schema grammar.json: /rules/0: Missing required property 'lhs'.");
}

TEST(SchemaValidation, AHugeWrongBodyGivesTheSameFirstHundredProblemsAtOnce) {
  const json small = rules_of_empty_objects(1000), huge = rules_of_empty_objects(2000000);
  const auto a = validate_against_schema("grammar.json", small),
             b = validate_against_schema("grammar.json", huge);
  ASSERT_FALSE(a);
  ASSERT_FALSE(b);
  ASSERT_EQ(a.error().problems.size(), 100u);
  ASSERT_EQ(b.error().problems.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(a.error().problems[i].where, b.error().problems[i].where);
    EXPECT_EQ(a.error().problems[i].message, b.error().problems[i].message);
  }
  EXPECT_EQ(a.error().message, b.error().message);
  // 2000 times the rules, about the same time: the walk stops at the hundredth problem (collecting
  // every error took 2000 times as long, and 3 errors a rule).
  EXPECT_LT(fastest_validation("grammar.json", huge), 16 * fastest_validation("grammar.json", small));
}

TEST(SchemaValidation, AProblemAfterManyGoodValuesIsLocated) {
  json body = valid_rules(1000);
  body["rules"][999]["p"] = "x";
  const auto r = validate_against_schema("grammar.json", body);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().problems.at(0).where, "/rules/999/p");
}

TEST(SchemaValidation, AProblemPastTheStepsIsARefusalWithoutAPlace) {
  json body = valid_rules(99999);
  body["rules"][99998]["p"] = "x";
  const auto r = validate_against_schema("grammar.json", body);
  ASSERT_FALSE(r);
  ASSERT_EQ(r.error().problems.size(), 1u);
  EXPECT_EQ(r.error().problems[0].where, "");
  EXPECT_NE(r.error().problems[0].message.find("the problem was not located within the first 100000 values"),
            std::string::npos)
      << r.error().problems[0].message;
}

// A wrong inline grammar in a sequence request is checked in each branch of a oneOf, whose errors
// valijson keeps apart until the branch is done: the steps bound those too.
TEST(SchemaValidation, AHugeWrongBranchOfOneOfIsBounded) {
  const auto request = [](std::size_t rules) {
    return json{{"grammar", rules_of_empty_objects(rules)}, {"library", "tictactoe"}};
  };
  const json small = request(1000), huge = request(2000000);
  const auto r = validate_against_schema("sequence_request.json", huge);
  ASSERT_FALSE(r);
  EXPECT_FALSE(r.error().problems.empty());
  const double t_small = fastest_validation("sequence_request.json", small);
  const double t_huge = fastest_validation("sequence_request.json", huge);
  std::printf("    %.2f ms, then %.2f ms\n", t_small * 1e3, t_huge * 1e3);
  EXPECT_LT(t_huge, 200 * t_small);
}

TEST(SchemaValidation, AValidBodyIsValid) {
  EXPECT_TRUE(validate_against_schema("grammar.json", valid_rules(1000)));
  EXPECT_TRUE(
      validate_against_schema("grammar.json", json::parse(R"({"rules": [{"lhs": "S", "rhs": ["a"]}]})")));
}

}  // namespace
}  // namespace mpseq::api
