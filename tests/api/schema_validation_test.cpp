// validate_against_schema on wrong bodies of every size: the problems of a small one all located,
// a huge one's first problems found in bounded time and memory (issue 21: 8 MiB of wrong rules took
// 12 s and GBs), the same first problems whatever follows them.
#include <gtest/gtest.h>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/schema_registry.hpp"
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

json schema(std::string_view file) {
  return json::parse(*embedded_schema(file));
}

// The keys of an object, to compare with the ones a schema node may have.
std::set<std::string> keys(const json& object) {
  std::set<std::string> out;
  for (const auto& member : object.items()) out.insert(member.key());
  return out;
}

// validate_against_schema on a mutable document sets aside the covariances that are arrays of
// arrays of numbers, on the grounds that the schemas ask nothing else of them and nothing else
// looks into them: these schema texts. Whoever changes them changes api/schema_validation.cpp's
// matrix places with them.
TEST(SchemaValidation, TheSchemasAskNothingOfACovarianceButArraysOfArraysOfNumbers) {
  EXPECT_EQ(schema("common.json")["definitions"]["matrix"],
            json::parse(R"({"type": "array", "items": {"type": "array", "items": {"type": "number"}}})"));
  const json primitive = schema("primitive.json");
  EXPECT_EQ(primitive["properties"]["cov"], json::parse(R"({"$ref": "common.json#/definitions/matrix"})"));
  const std::set<std::string> plain = {"$schema", "title", "description", "type", "required", "properties"};
  EXPECT_EQ(keys(primitive), plain) << "no allOf, oneOf, if, dependencies, ... over the whole primitive";
  const json library = schema("library.json");
  EXPECT_EQ(keys(library), plain);
  EXPECT_EQ(keys(library["properties"]["primitives"]),
            (std::set<std::string>{"type", "maxProperties", "additionalProperties"}));
  EXPECT_EQ(library["properties"]["primitives"]["additionalProperties"],
            json::parse(R"({"$ref": "primitive.json"})"));
  const json inline_library = schema("sequence_request.json")["properties"]["library"];
  EXPECT_EQ(keys(inline_library), (std::set<std::string>{"oneOf"}));
  ASSERT_EQ(inline_library["oneOf"].size(), 2u);
  EXPECT_EQ(inline_library["oneOf"][0]["type"], "string");
  EXPECT_EQ(inline_library["oneOf"][1], json::parse(R"({"$ref": "library.json"})"));
}

json library_with(json cov) {
  json identity = json::array({json::array({1.0, 0.0}), json::array({0.0, 1.0})});
  return {{"name", "l"},
          {"dims", {"x"}},
          {"primitives",
           {{"a", {{"type", "promp"}, {"basis", {{"n", 2}}}, {"mean", {0, 0}}, {"cov", std::move(cov)}}},
            {"b", {{"type", "promp"}, {"basis", {{"n", 2}}}, {"mean", {0, 0}}, {"cov", identity}}}}}};
}

std::vector<std::pair<std::string, std::string>> answer(const Expected<void>& result) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!result) {
    out.emplace_back("", result.error().message);
    for (const auto& p : result.error().problems) out.emplace_back(p.where, p.message);
  }
  return out;
}

// The answer with covariances set aside is the whole check's, valid or not, and the document is
// given back as it was.
TEST(SchemaValidation, SettingCovariancesAsideGivesTheWholeChecksAnswer) {
  json big = json::array();
  for (int r = 0; r < 300; ++r) {
    json row = json::array();
    for (int c = 0; c < 300; ++c) row.push_back(r == c ? 1.0 : 0.0);
    big.push_back(std::move(row));
  }
  std::vector<json> documents = {
      library_with(big),
      library_with(json::parse(R"([[1, 0], [0, "1"]])")),
      library_with(json::parse(R"([[1, 0], 2])")),
      library_with(json::parse(R"(7)")),
      library_with(json::parse(R"([[[1]], [0, 1]])")),
      library_with(json::parse(R"([[1, null], [0, 1]])")),
      library_with(json::parse(R"([])")),
  };
  json wrong_name = library_with(big);
  wrong_name["name"] = 3;
  documents.push_back(wrong_name);
  json primitives_array = library_with(big);
  primitives_array["primitives"] = json::array({primitives_array["primitives"]["a"]});
  documents.push_back(primitives_array);
  std::vector<std::pair<std::string, json>> cases;
  for (const auto& d : documents) {
    cases.emplace_back("library.json", d);
    cases.emplace_back("sequence_request.json",
                       json{{"grammar", "g"}, {"library", d}, {"targets", json::object()}});
  }
  std::size_t valid = 0, refused = 0;
  for (auto& [file, document] : cases) {
    const json before = document;
    const auto whole = validate_against_schema(file, std::as_const(document));
    const auto aside = validate_against_schema(file, document);
    EXPECT_EQ(answer(aside), answer(whole)) << file << ": " << before.dump().substr(0, 300);
    EXPECT_EQ(document, before) << "the document is given back as it was";
    (whole ? valid : refused) += 1;
  }
  EXPECT_GE(valid, 2u);
  EXPECT_GE(refused, 8u);
}

}  // namespace
}  // namespace mpseq::api
