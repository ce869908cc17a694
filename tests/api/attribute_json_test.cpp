// User attributes in the grammar's JSON form: exact round trips (text -> JSON -> text and
// JSON -> text -> JSON), located problems of the JSON reader, and the upload schema.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "api/grammar_json.hpp"
#include "api/schema_validation.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/validation.hpp"
#include "grammar/fixtures.hpp"

namespace mpseq::grammar {
namespace {

using nlohmann::json;
using testing::kEq3;
using testing::read_example;

void expect_round_trips(const std::string& text) {
  auto spec = parse_notation(text);
  ASSERT_TRUE(spec) << spec.error().message;
  // text -> JSON -> text
  const std::string printed = print_notation(*spec);
  const json j = api::grammar_to_json(*spec);
  auto from_json = api::grammar_spec_from_json(j);
  ASSERT_TRUE(from_json) << from_json.error().message;
  EXPECT_EQ(*from_json, *spec);
  EXPECT_EQ(print_notation(*from_json), printed);
  // JSON -> text -> JSON
  auto reread = parse_notation(print_notation(*from_json));
  ASSERT_TRUE(reread) << reread.error().message;
  EXPECT_EQ(api::grammar_to_json(*reread), j);
  EXPECT_EQ(api::grammar_to_json(*reread).dump(), j.dump());
  // and text -> text is a fixed point
  EXPECT_EQ(print_notation(*reread), printed);
}

TEST(AttributeNotation, PlainGrammarsHaveNoProgramAndUnchangedForms) {
  auto spec = parse_notation("START -> A (1.00)\nA -> a b (0.70) | a A b (0.30)\n");
  ASSERT_TRUE(spec);
  EXPECT_FALSE(spec->has_user_attributes());
  auto g = Grammar::build(*spec);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->attributes(), nullptr);
  const json j = api::grammar_to_json(*spec);
  EXPECT_FALSE(j.contains("attributes"));
  for (const auto& rule : j["rules"]) EXPECT_EQ(rule.size(), 3u);  // lhs, rhs, p only
}

TEST(AttributeNotation, RoundTripsExactly) {
  expect_round_trips(kEq3);
  expect_round_trips(read_example("anbncn/anbncn.txt"));
  expect_round_trips(read_example("anbncn/paper_eq3.txt"));
  expect_round_trips(
      "@name kinds\n@attribute S inherited real w = 2.0\n@attribute S inherited bool on = true\n"
      "@attribute S synthesized real out = -1e-07\n@attribute T inherited int k = -4\n"
      "@attribute T synthesized bool ok\n"
      "S -> T x (0.25)\n  $1.k = if($0.on, 3, -3)\n  $0.out = $0.w * 0.5\n  cond(T.ok and not (S.w < 1e-3))\n"
      "S -> y (0.75)\n"
      "T -> z (1.00)\n  T.ok = abs(T.k) % 2 == 1 or min(T.k, 0) != max(T.k, 0)\n"
      "@terminal x primitive=px keywords=a,b\n");
}

TEST(AttributeNotation, JsonFormReadsAndLocatesItsProblems) {
  const json good = json::parse(R"({"rules": [
      {"lhs": "START", "rhs": ["A"], "p": 1.0},
      {"lhs": "A", "rhs": ["a", "b"], "p": 0.7, "assign": [{"target": "A.depth", "value": "1"}]},
      {"lhs": "A", "rhs": ["a", "A", "b"], "p": 0.3,
       "assign": [{"target": "A1.depth", "value": "A2.depth + 1"},
                  {"target": "A2.max_depth", "value": "A1.max_depth - 1"}],
       "conditions": ["A1.max_depth > 0"]}],
     "attributes": [{"symbol": "A", "name": "max_depth", "direction": "inherited", "type": "int", "initial": 3},
                    {"symbol": "A", "name": "depth", "direction": "synthesized", "type": "int"}]})");
  auto spec = api::grammar_spec_from_json(good);
  ASSERT_TRUE(spec) << spec.error().message;
  auto eq3 = parse_notation(kEq3);
  ASSERT_TRUE(eq3);
  EXPECT_EQ(*spec, *eq3);
  EXPECT_TRUE(validate(*spec).empty());

  struct Case {
    const char* patch;  // merged into `good`
    const char* where;
    const char* says;
  } cases[] = {
      {R"({"attributes": [{"symbol": "A", "name": "x", "direction": "sideways", "type": "int"}]})",
       "/attributes/0/direction", "inherited"},
      {R"({"attributes": [{"symbol": "A", "name": "x", "direction": "inherited", "type": "float"}]})",
       "/attributes/0/type", "\"int\", \"real\" or \"bool\""},
      {R"({"attributes": [{"symbol": "A", "name": "x", "direction": "inherited", "type": "int", "initial": 1.5}]})",
       "/attributes/0/initial", "must be an int"},
      {R"({"attributes": [{"symbol": "A", "name": "x", "direction": "inherited", "type": "int", "extra": 1}]})",
       "/attributes/0/extra", "unknown member"},
      {R"({"attributes": {"A": []}})", "/attributes", "must be an array"},
  };
  for (const auto& c : cases) {
    json j = good;
    j.merge_patch(json::parse(c.patch));
    auto bad = api::grammar_spec_from_json(j);
    ASSERT_FALSE(bad) << c.patch;
    EXPECT_EQ(bad.error().problems.front().where, c.where) << c.patch;
    EXPECT_NE(bad.error().problems.front().message.find(c.says), std::string::npos)
        << c.patch << ": " << bad.error().problems.front().message;
  }
  json j = good;
  j["rules"][2]["conditions"][0] = 5;
  auto bad = api::grammar_spec_from_json(j);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().problems.front().where, "/rules/2/conditions/0");
  j = good;
  j["rules"][2]["assign"][1]["value"] = "A1.max_depth -";
  auto located = api::grammar_spec_from_json(j);
  ASSERT_TRUE(located);
  auto problems = validate(*located);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].where, "/rules/2/assign/1/value");
  EXPECT_NE(problems[0].message.find("(at character 15)"), std::string::npos) << problems[0].message;
}

// The JSON form of attributed grammars passes the upload schema (schemas/grammar.json), and the
// schema refuses what the reader refuses structurally.
TEST(AttributeNotation, JsonFormPassesTheGrammarSchema) {
  ASSERT_TRUE(api::check_embedded_schemas());
  for (const char* path : {"anbncn/anbncn.txt", "anbncn/paper_eq3.txt"}) {
    auto spec = parse_notation(read_example(path));
    ASSERT_TRUE(spec);
    auto ok = api::validate_against_schema("grammar.json", api::grammar_to_json(*spec));
    EXPECT_TRUE(ok) << path << ": " << (ok ? "" : ok.error().message);
  }
  auto spec = parse_notation(kEq3);
  ASSERT_TRUE(spec);
  json j = api::grammar_to_json(*spec);
  j["attributes"][0]["direction"] = "sideways";
  EXPECT_FALSE(api::validate_against_schema("grammar.json", j));
  j = api::grammar_to_json(*spec);
  j["rules"][2]["assign"][0]["expr"] = "1";
  EXPECT_FALSE(api::validate_against_schema("grammar.json", j));
}

}  // namespace
}  // namespace mpseq::grammar
