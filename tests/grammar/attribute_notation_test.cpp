// User attributes in the text notation: what they read, the canonical text, and every kind of load
// error at its place.
#include <gtest/gtest.h>

#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/validation.hpp"
#include "grammar/fixtures.hpp"

namespace mpseq::grammar {
namespace {

using testing::kEq3;

TEST(AttributeNotation, ThePapersEquation3ReadsAsWritten) {
  auto spec = parse_notation(kEq3);
  ASSERT_TRUE(spec) << spec.error().message;
  ASSERT_EQ(spec->attributes.size(), 2u);
  EXPECT_EQ(spec->attributes[0].symbol, "A");
  EXPECT_EQ(spec->attributes[0].name, "max_depth");
  EXPECT_EQ(spec->attributes[0].direction, AttributeDirection::inherited);
  EXPECT_EQ(spec->attributes[0].type, ValueType::integer);
  EXPECT_EQ(spec->attributes[0].initial, Value::integer(3));
  EXPECT_EQ(spec->attributes[1].direction, AttributeDirection::synthesized);
  EXPECT_FALSE(spec->attributes[1].initial);
  ASSERT_EQ(spec->rules.size(), 3u);
  ASSERT_EQ(spec->rules[1].assignments.size(), 1u);
  EXPECT_EQ(spec->rules[1].assignments[0].target, "A.depth");
  EXPECT_EQ(spec->rules[1].assignments[0].expression, "1");
  const auto& r = spec->rules[2];
  ASSERT_EQ(r.assignments.size(), 2u);
  EXPECT_EQ(r.assignments[0].target, "A1.depth");
  EXPECT_EQ(r.assignments[0].expression, "A2.depth + 1");  // the comment is not part of it
  EXPECT_EQ(r.assignments[0].where, "7:3");
  EXPECT_EQ(r.assignments[0].where_expression, "7:14");
  ASSERT_EQ(r.conditions.size(), 1u);
  EXPECT_EQ(r.conditions[0].expression, "A1.max_depth > 0");
  EXPECT_EQ(r.conditions[0].where, "9:8");
  EXPECT_TRUE(validate(*spec).empty());
  auto g = Grammar::build(*spec);
  ASSERT_TRUE(g) << g.error().message;
  ASSERT_NE(g->attributes(), nullptr);
}

TEST(AttributeNotation, CanonicalTextPutsEachRuleWithStatementsOnItsOwnLine) {
  auto spec = parse_notation(
      "@attribute A inherited int max_depth = 3\n@attribute A synthesized int depth\nSTART -> A (1.00)\n"
      "A -> a b (0.70)\n  A.depth = 1\n  | a A b (0.30)\n  cond(A1.max_depth>0)\n"
      "  A2.max_depth = A1.max_depth - 1\n  A1.depth = A2.depth+1\n");
  ASSERT_TRUE(spec) << spec.error().message;
  EXPECT_EQ(print_notation(*spec),
            "@attribute A inherited int max_depth = 3\n"
            "@attribute A synthesized int depth\n"
            "\n"
            "START -> A (1.00)\n"
            "A -> a b (0.70)\n"
            "  A.depth = 1\n"
            "A -> a A b (0.30)\n"
            "  A2.max_depth = A1.max_depth - 1\n"
            "  A1.depth = A2.depth+1\n"
            "  cond(A1.max_depth>0)\n");
}

// The text notation's own syntax errors, at line:column.
TEST(AttributeNotation, MalformedDeclarationsAndStatementsAreLocated) {
  struct Case {
    std::string text;
    std::string where;
    std::string says;
  } cases[] = {
      {"@attribute A sideways int x\nA -> a (1.0)\n", "1:14", "expected 'inherited' or 'synthesized'"},
      {"@attribute A inherited float x\nA -> a (1.0)\n", "1:24", "expected a type"},
      {"@attribute A inherited int 9x\nA -> a (1.0)\n", "1:28", "expected an attribute name"},
      {"@attribute A inherited int x = 1.5\nA -> a (1.0)\n", "1:32", "is not an int value"},
      {"@attribute A inherited int x = 1 2\nA -> a (1.0)\n", "1:34", "unexpected text"},
      {"A.x = 1\nA -> a (1.0)\n", "1:1", "belongs to the rule line above it, but there is none"},
      {"A -> a (1.0)\n  cond(A.x > 0\n", "2:7", "')' at the end of the line is missing"},
      {"A -> a (1.0)\n  cond()\n", "2:8", "empty condition"},
      {"A -> a (1.0)\n  A.x =\n", "2:8", "nothing after '='"},
      {"@name n\n  cond(1 > 0)\n", "2:3", "belongs to the rule line above"},
  };
  for (const auto& c : cases) {
    auto spec = parse_notation(c.text);
    ASSERT_FALSE(spec) << c.text;
    EXPECT_EQ(spec.error().problems.front().where, c.where)
        << c.text << spec.error().problems.front().message;
    EXPECT_NE(spec.error().problems.front().message.find(c.says), std::string::npos)
        << c.text << ": " << spec.error().problems.front().message;
  }
  // A rule line that fails takes its statements with it: one problem, not one per statement.
  auto spec = parse_notation("A -> a\n  A.x = 1\n  cond(A.x > 0)\nB -> b (1.0)\n");
  ASSERT_FALSE(spec);
  EXPECT_EQ(spec.error().problems.size(), 1u) << spec.error().message;
}

// Load-time checks of the attribute program: each kind of error, with its location.
TEST(AttributeNotation, EveryKindOfAttributeErrorIsLocated) {
  const std::string head =
      "@attribute A inherited int max_depth = 3\n"
      "@attribute A synthesized int depth\n"
      "START -> A (1.00)\n";
  struct Case {
    std::string rules;  // from line 4
    std::string where;
    std::string says;
  } cases[] = {
      // unknown attribute
      {"A -> a (1.00)\n  A.depth = A.dpth + 1\n", "5:13",
       "'A' has no attribute 'dpth' (declared: max_depth, depth)"},
      // unknown occurrence
      {"A -> a (1.00)\n  A.depth = A3.depth\n", "5:13", "'A3' names occurrence 3 of 'A', but A -> a has 1"},
      {"A -> a (1.00)\n  A.depth = B.depth\n", "5:13", "'B' is not a symbol of the rule A -> a"},
      {"A -> a A (1.00)\n  A1.depth = A.depth\n  A2.max_depth = 0\n", "5:14", "'A' occurs 2 times"},
      {"A -> a (1.00)\n  A.depth = $2.x\n", "5:13", "'$2' is beyond the rule"},
      // a terminal has no attributes
      {"A -> a (1.00)\n  A.depth = a.n\n", "5:13", "'a' has no attributes (terminals have none)"},
      // type mismatch
      {"A -> a (1.00)\n  A.depth = A.max_depth > 1\n", "5:13",
       "type mismatch: A.depth is int but the expression gives a bool"},
      {"A -> a (1.00)\n  A.depth = 1\n  cond(A.max_depth + 1)\n", "6:8", "a condition must be a bool"},
      {"A -> a (1.00)\n  A.depth = 1 + (A.max_depth > 0)\n", "5:18", "needs a number here"},
      // an inherited attribute read before it can be known
      {"A -> A a A (1.00)\n  A1.depth = 1\n  A2.max_depth = A3.depth\n  A3.max_depth = 1\n", "6:18",
       "inherited attribute A2.max_depth is read before it can be known: it needs 'depth' of the 3rd symbol "
       "(A)"},
      {"A -> a A (1.00)\n  A2.max_depth = A2.max_depth - 1\n  A1.depth = 1\n", "5:18",
       "of the same 2nd symbol"},
      {"A -> a (1.00)\n  A.depth = A.depth + 1\n", "5:13", "own synthesized attribute 'depth'"},
      // assigning what the rule does not own
      {"A -> a (1.00)\n  A.depth = 1\n  A.max_depth = 2\n", "6:3", "A.max_depth is inherited"},
      {"A -> a A (1.00)\n  A1.depth = 1\n  A2.depth = 2\n  A2.max_depth = 0\n", "6:3",
       "A2.depth is synthesized"},
      {"A -> a (1.00)\n  A.depth = 1\n  A.depth = 2\n", "6:3",
       "A.depth is assigned twice in this rule (first at 5:3)"},
      // missing values
      {"A -> a (1.00)\n", "4:6", "does not assign its synthesized attribute A.depth"},
      // expressions refused at load
      {"A -> a (1.00)\n  A.depth = 1 / 0\n", "5:15", "always fails: division by zero"},
      {"A -> a (1.00)\n  A.depth = 9223372036854775807 * 2\n", "5:33", "always fails: integer overflow"},
      {"A -> a (1.00)\n  A.depth = 1 +\n", "5:16", "expected a value"},
  };
  for (const auto& c : cases) {
    auto spec = parse_notation(head + c.rules);
    ASSERT_TRUE(spec) << c.rules << spec.error().message;
    auto problems = validate(*spec);
    ASSERT_FALSE(problems.empty()) << c.rules;
    EXPECT_EQ(problems.front().where, c.where) << c.rules << problems.front().message;
    EXPECT_NE(problems.front().message.find(c.says), std::string::npos)
        << c.rules << ": " << problems.front().message;
    auto g = Grammar::build(*spec);
    EXPECT_FALSE(g) << c.rules;  // every attribute problem is blocking
  }
}

TEST(AttributeNotation, DeclarationErrors) {
  struct Case {
    std::string text;
    std::string where;
    std::string says;
  } cases[] = {
      {"@attribute a inherited int x = 0\nSTART -> a (1.0)\n", "1:1", "not a nonterminal"},
      {"@attribute START inherited int x\nSTART -> a (1.0)\n", "1:1",
       "of start symbol 'START' needs an initial value"},
      {"@attribute START synthesized int x = 0\n@attribute START inherited int x = 1\nSTART -> a (1.0)\n",
       "2:1", "declared twice (first at 1:1)"},
      {"@attribute B inherited int k\nSTART -> B (1.0)\nB -> b (1.0)\n", "2:10",
       "does not assign inherited attribute B.k of its 1st symbol"},
  };
  for (const auto& c : cases) {
    auto spec = parse_notation(c.text);
    ASSERT_TRUE(spec) << c.text << spec.error().message;
    auto problems = validate(*spec);
    ASSERT_FALSE(problems.empty()) << c.text;
    EXPECT_EQ(problems.front().where, c.where) << c.text << problems.front().message;
    EXPECT_NE(problems.front().message.find(c.says), std::string::npos)
        << c.text << ": " << problems.front().message;
  }
}

}  // namespace
}  // namespace mpseq::grammar
