// The expression language of user attributes: parsing with offsets, type checking, checked
// arithmetic, and the bounds that keep every expression small and finite.
#include "engine/grammar/expression.hpp"
#include "engine/grammar/expression_evaluator.hpp"
#include "engine/grammar/expression_parser.hpp"
#include "engine/grammar/type_check.hpp"

#include "engine/core/random.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <map>
#include <string>

namespace mpseq::grammar {
namespace {

// References resolve to fixed values: ints named i*, reals r*, bools b* (any occurrence).
struct Env {
  std::map<std::string, Value> values{{"A.i", Value::integer(7)},    {"A.j", Value::integer(-3)},
                                      {"A.zero", Value::integer(0)}, {"A.r", Value::real(0.5)},
                                      {"A.b", Value::boolean(true)}, {"A2.big", Value::integer(INT64_MAX)}};
  std::optional<ValueType> type(const Reference& r, std::string& why) const {
    auto it = values.find(r.occurrence + "." + r.attribute);
    if (it == values.end()) {
      why = "unknown " + r.occurrence + "." + r.attribute;
      return std::nullopt;
    }
    return it->second.type;
  }
};

Expected<Value> run(const std::string& text, const Env& env = {}) {
  auto parsed = parse_expression(text);
  if (!parsed.expression) return Error::invalid("parse: " + parsed.problem.message);
  Expression e = *parsed.expression;
  if (auto p = type_check(e, [&](const Reference& r, std::string& why) { return env.type(r, why); }))
    return Error::invalid("check@" + std::to_string(p->offset) + ": " + p->message);
  return evaluate(e, [&](std::uint32_t k) {
    const auto& r = e.references[k];
    return env.values.at(r.occurrence + "." + r.attribute);
  });
}

ExpressionProblem problem_of(const std::string& text, const Env& env = {}) {
  auto parsed = parse_expression(text);
  if (!parsed.expression) return parsed.problem;
  Expression e = *parsed.expression;
  auto p = type_check(e, [&](const Reference& r, std::string& why) { return env.type(r, why); });
  EXPECT_TRUE(p.has_value()) << text;
  return p.value_or(ExpressionProblem{});
}

TEST(AttributeExpression, ArithmeticFollowsIntAndRealRules) {
  EXPECT_EQ(*run("1 + 2 * 3"), Value::integer(7));
  EXPECT_EQ(*run("(1 + 2) * 3"), Value::integer(9));
  EXPECT_EQ(*run("7 / 2"), Value::integer(3));    // ints divide truncating
  EXPECT_EQ(*run("-7 / 2"), Value::integer(-3));  // toward zero
  EXPECT_EQ(*run("-7 % 3"), Value::integer(-1));
  EXPECT_EQ(*run("7 / 2.0"), Value::real(3.5));
  EXPECT_EQ(*run("A.i - A.j * 2"), Value::integer(13));
  EXPECT_EQ(*run("A.r * 4"), Value::real(2.0));
  EXPECT_EQ(*run("- - 3"), Value::integer(3));
  EXPECT_EQ(*run("1e3 + 0.5"), Value::real(1000.5));
}

TEST(AttributeExpression, ComparisonsLogicAndFunctions) {
  EXPECT_EQ(*run("A.i > 3 and A.j < 0"), Value::boolean(true));
  EXPECT_EQ(*run("A.i == 7.0"), Value::boolean(true));
  EXPECT_EQ(*run("not A.b or A.i != 7"), Value::boolean(false));
  EXPECT_EQ(*run("A.b == true"), Value::boolean(true));
  EXPECT_EQ(*run("min(A.i, A.j, 4)"), Value::integer(-3));
  EXPECT_EQ(*run("max(A.i, A.r)"), Value::real(7.0));
  EXPECT_EQ(*run("abs(A.j)"), Value::integer(3));
  EXPECT_EQ(*run("if(A.b, A.i, 0)"), Value::integer(7));
  EXPECT_EQ(*run("if(not A.b, 1, 2.5)"), Value::real(2.5));
  // and/or short-circuit: the division is never evaluated.
  EXPECT_EQ(*run("A.zero != 0 and 10 / A.zero > 1"), Value::boolean(false));
  EXPECT_EQ(*run("A.zero == 0 or 10 / A.zero > 1"), Value::boolean(true));
}

TEST(AttributeExpression, OverflowAndDivisionByZeroAreRuntimeErrors) {
  auto e = run("A2.big + 1");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("integer overflow in '+'"), std::string::npos) << e.error().message;
  EXPECT_NE(e.error().message.find("character 8"), std::string::npos) << e.error().message;
  EXPECT_FALSE(run("A2.big * 2"));
  EXPECT_FALSE(run("-A2.big - 2"));
  EXPECT_FALSE(run("abs(-A2.big - 1)"));
  auto d = run("A.i / A.zero");
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("division by zero"), std::string::npos);
  EXPECT_FALSE(run("A.i % A.zero"));
  EXPECT_FALSE(run("A.r / A.zero"));
  EXPECT_FALSE(run("A.r * 1e308 * 1e308"));  // not finite
}

TEST(AttributeExpression, ConstantFailuresAreRefusedAtLoad) {
  auto p = problem_of("A.i + (9223372036854775807 + 1)");
  EXPECT_NE(p.message.find("always fails: integer overflow"), std::string::npos) << p.message;
  EXPECT_EQ(p.offset, 27u);
  p = problem_of("A.i / (2 - 2)");
  EXPECT_NE(p.message.find("always fails: division by zero"), std::string::npos) << p.message;
  EXPECT_EQ(problem_of("9223372036854775808").message.find("out of range") != std::string::npos, true);
}

TEST(AttributeExpression, TypeErrorsAreLocated) {
  auto p = problem_of("A.i + A.b");
  EXPECT_EQ(p.offset, 6u);
  EXPECT_NE(p.message.find("needs a number"), std::string::npos) << p.message;
  p = problem_of("A.i and A.b");
  EXPECT_EQ(p.offset, 0u);
  EXPECT_NE(p.message.find("needs a bool here, not an int"), std::string::npos) << p.message;
  p = problem_of("A.r % 2");
  EXPECT_NE(p.message.find("ints on both sides"), std::string::npos);
  p = problem_of("A.b == 1");
  EXPECT_NE(p.message.find("compares a bool with a number"), std::string::npos);
  p = problem_of("if(A.b, 1, true)");
  EXPECT_NE(p.message.find("different types"), std::string::npos);
  p = problem_of("A.nope + 1");
  EXPECT_EQ(p.offset, 0u);
  EXPECT_EQ(p.message, "unknown A.nope");
}

TEST(AttributeExpression, SyntaxErrorsAreLocated) {
  struct Case {
    const char* text;
    std::size_t offset;
    const char* says;
  } cases[] = {
      {"", 0, "empty expression"},
      {"1 +", 3, "expected a value"},
      {"(1 + 2", 6, "missing ')'"},
      {"1 < 2 < 3", 6, "do not chain"},
      {"A.x = 1", 4, "compare with '=='"},
      {"depth + 1", 0, "not an attribute reference"},
      {"A.1x", 2, "attribute names start"},
      {"min(1)", 0, "two or more"},
      {"abs(1, 2)", 0, "one argument"},
      {"1 ** 2", 3, "no power"},
      {"A.i && A.b", 4, "'and'"},
      {".5", 0, "0.5"},
      {"2 # comment", 2, "unexpected character"},
      {"1 2", 2, "after the expression"},
      {"12abc", 2, "in a number"},
  };
  for (const auto& c : cases) {
    auto parsed = parse_expression(c.text);
    ASSERT_FALSE(parsed.expression) << c.text;
    EXPECT_EQ(parsed.problem.offset, c.offset) << c.text << ": " << parsed.problem.message;
    EXPECT_NE(parsed.problem.message.find(c.says), std::string::npos)
        << c.text << ": " << parsed.problem.message;
  }
}

// No expression runs long: nesting, size and length are bounded, so deep or huge input is refused
// with a message rather than recursing or looping.
TEST(AttributeExpression, SizeAndNestingAreBounded) {
  std::string deep(limits::kMaxExpressionNesting + 1, '(');
  deep += "1" + std::string(limits::kMaxExpressionNesting + 1, ')');
  auto parsed = parse_expression(deep);
  ASSERT_FALSE(parsed.expression);
  EXPECT_NE(parsed.problem.message.find("nested more than"), std::string::npos);

  std::string negations(10000, '-');
  parsed = parse_expression(negations + "1");
  ASSERT_FALSE(parsed.expression);
  EXPECT_NE(parsed.problem.message.find("longer than"), std::string::npos);
  parsed = parse_expression(std::string(200, '-') + "1");
  ASSERT_FALSE(parsed.expression);
  EXPECT_NE(parsed.problem.message.find("nested more than"), std::string::npos);

  std::string wide = "1";
  for (int k = 0; k < 200; ++k) wide += "+1";
  parsed = parse_expression(wide);
  ASSERT_FALSE(parsed.expression);
  EXPECT_NE(parsed.problem.message.find("more than 256 parts"), std::string::npos);

  std::string ok = "1";
  for (int k = 0; k < 100; ++k) ok += "+1";
  EXPECT_EQ(*run(ok), Value::integer(101));
}

TEST(AttributeExpression, ValuesFormatAndParseBack) {
  for (const Value& v :
       {Value::integer(0), Value::integer(-12), Value::integer(INT64_MIN), Value::real(2.0), Value::real(0.1),
        Value::real(-1e-300), Value::real(1e300), Value::boolean(true), Value::boolean(false)}) {
    const std::string text = format_value(v);
    auto back = parse_value(text, v.type);
    ASSERT_TRUE(back) << text;
    EXPECT_EQ(*back, v) << text;
  }
  EXPECT_EQ(format_value(Value::real(2.0)), "2.0");
  EXPECT_EQ(*parse_value("3", ValueType::real), Value::real(3.0));
  EXPECT_FALSE(parse_value("inf", ValueType::real));
  EXPECT_FALSE(parse_value("1.5", ValueType::integer));
  EXPECT_FALSE(parse_value("yes", ValueType::boolean));
}

// Random text from the expression alphabet: every input either parses or fails at an offset inside
// it, and whatever type-checks evaluates to a value or a run-time error, never a crash.
TEST(AttributeExpression, ArbitraryInputNeverCrashes) {
  const std::string alphabet = "0123456789 .+-*/%()<>=!,A.ijrbzero$_ andornotminmaxabsiftruefalse";
  const Env env;
  Random random(17);
  std::size_t parsed = 0, evaluated = 0;
  for (int k = 0; k < 20000; ++k) {
    std::string text;
    const auto length = 1 + random.below(24);
    for (std::uint64_t i = 0; i < length; ++i) text += alphabet[random.below(alphabet.size())];
    if (random.below(2)) text = "A.i " + text;
    auto p = parse_expression(text);
    if (!p.expression) {
      EXPECT_LE(p.problem.offset, text.size()) << text;
      EXPECT_FALSE(p.problem.message.empty()) << text;
      continue;
    }
    ++parsed;
    Expression e = *p.expression;
    if (type_check(e, [&](const Reference& r, std::string& why) { return env.type(r, why); })) continue;
    ++evaluated;
    auto v = evaluate(e, [&](std::uint32_t i) {
      return env.values.at(e.references[i].occurrence + "." + e.references[i].attribute);
    });
    if (v) {
      EXPECT_EQ(v->type, e.nodes[e.root].type) << text;
    }
  }
  EXPECT_GT(parsed, 100u);
  EXPECT_GT(evaluated, 50u);
}

}  // namespace
}  // namespace mpseq::grammar
