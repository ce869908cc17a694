// Each validation problem, in words and at its place; all of them in one pass.
#include "engine/grammar/validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fixtures.hpp"

namespace mpseq::grammar {
namespace {

std::vector<Problem> problems_of(const std::string& text) {
  auto spec = parse_notation(text);
  EXPECT_TRUE(spec.has_value()) << (spec ? "" : spec.error().message);
  return spec ? validate(*spec) : std::vector<Problem>{};
}

// The single problem of `text`, which must be at `where` and mention `words`.
void expect_only_problem(const std::string& text, const std::string& where, const std::string& words) {
  const auto problems = problems_of(text);
  ASSERT_EQ(problems.size(), 1u) << text << (problems.empty() ? "" : "first: " + problems[0].message);
  EXPECT_EQ(problems[0].where, where) << problems[0].message;
  EXPECT_NE(problems[0].message.find(words), std::string::npos) << problems[0].message;
}

TEST(Validation, ThePaperGrammarsAreValid) {
  EXPECT_TRUE(problems_of(testing::kPaperGrammar2).empty());
  EXPECT_TRUE(problems_of(testing::kPaperGrammar4).empty());
}

TEST(Validation, ProbabilitiesThatDoNotSumToOne) {
  expect_only_problem("START -> A (1.0)\nA -> a (0.5) | b (0.4)\n", "2:6",
                      "the probabilities of the 2 rules of 'A' sum to 0.9, not 1");
  // Within the tolerance of 1e-6 is fine.
  EXPECT_TRUE(problems_of("A -> a (0.3333333) | b (0.6666667)\n").empty());
}

TEST(Validation, NegativeAndNaNProbabilities) {
  const auto negative = problems_of("A -> a (-0.5) | b (1.5)\n");
  ASSERT_EQ(negative.size(), 1u) << negative.back().where << " " << negative.back().message;
  EXPECT_EQ(negative[0].where, "1:8");
  EXPECT_NE(negative[0].message.find("probability -0.5 of a rule of 'A' is negative"), std::string::npos);
  const auto nan = problems_of("A -> a (nan) | b (1.0)\n");
  ASSERT_EQ(nan.size(), 1u);
  EXPECT_EQ(nan[0].where, "1:8");
  EXPECT_NE(nan[0].message.find("not a number (NaN)"), std::string::npos);
  GrammarSpec spec;
  spec.rules.push_back({"A", {"a"}, std::numeric_limits<double>::infinity(), "/rules/0", "/rules/0/p"});
  const auto inf = validate(spec);
  ASSERT_EQ(inf.size(), 1u);
  EXPECT_EQ(inf[0].where, "/rules/0/p");
  EXPECT_NE(inf[0].message.find("infinite"), std::string::npos);
}

TEST(Validation, UndefinedAndTerminalStartSymbols) {
  expect_only_problem("@start MAIN\nSTART -> a (1.0)\n", "1:8", "start symbol 'MAIN' is not defined");
  const auto terminal = problems_of("@start a\nSTART -> a (1.0)\n");
  ASSERT_GE(terminal.size(), 1u);
  EXPECT_EQ(terminal[0].where, "1:8");
  EXPECT_NE(terminal[0].message.find("start symbol 'a' is a terminal"), std::string::npos);
}

TEST(Validation, UnreachableNonterminals) {
  expect_only_problem("START -> a (1.0)\nORPHAN -> b (1.0)\n", "2:11",
                      "nonterminal 'ORPHAN' is unreachable from the start symbol 'START'");
}

TEST(Validation, NonterminalsThatDeriveNoFiniteSentence) {
  const auto problems = problems_of("START -> a (0.5) | LOOP (0.5)\nLOOP -> LOOP b (1.0)\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].where, "2:9");
  EXPECT_NE(problems[0].message.find("nonterminal 'LOOP' derives no finite sentence"), std::string::npos);
  // A cycle of two, each blaming the other.
  const auto pair = problems_of("START -> A (1.0)\nA -> B x (1.0)\nB -> A y (1.0)\n");
  ASSERT_EQ(pair.size(), 3u);
  EXPECT_NE(pair[1].message.find("'A' derives no finite sentence"), std::string::npos);
  EXPECT_NE(pair[1].message.find("('B')"), std::string::npos);
  // A rule of probability 0 does not make a nonterminal productive: sampling could never use it.
  const auto zero = problems_of("START -> START a (1.0) | a (0.0)\n");
  ASSERT_EQ(zero.size(), 1u);
  EXPECT_NE(zero[0].message.find("derives no finite sentence"), std::string::npos);
}

TEST(Validation, ImproperGrammarsWhoseDerivationsRarelyEnd) {
  // S -> S S (0.9) | a (0.1): a derivation ends with probability 1/9.
  const auto problems = problems_of("S -> S S (0.9) | a (0.1)\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("ends only with probability 0.111"), std::string::npos)
      << problems[0].message;
  // The critical case (probability 1, but slowly) is not flagged.
  EXPECT_TRUE(problems_of("S -> S S (0.5) | a (0.5)\n").empty());
}

TEST(Validation, TerminalAttributesOnNonterminalsOrUnusedSymbols) {
  expect_only_problem("START -> a (1.0)\n@terminal START keywords=x\n", "2:11",
                      "'START' has terminal attributes but is a nonterminal");
  expect_only_problem("START -> a (1.0)\n@terminal b\n", "2:11",
                      "terminal 'b' has attributes but no rule uses it");
}

TEST(Validation, DuplicatedRules) {
  expect_only_problem("START -> a (0.5) | a (0.5)\n", "1:20", "appears twice (first at 1:10)");
}

TEST(Validation, NoRulesAtAll) {
  const auto problems = problems_of("# nothing here\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("no rules"), std::string::npos);
}

TEST(Validation, EveryProblemInOnePass) {
  const auto problems = problems_of(
      "@start START GONE\n"
      "START -> A (0.7) | B (0.2)\n"
      "A -> a (nan)\n"
      "B -> B b (1.0)\n"
      "C -> c (1.0)\n");
  std::vector<std::string> where;
  for (const auto& p : problems) where.push_back(p.where);
  EXPECT_EQ(where, (std::vector<std::string>{"3:8", "2:10", "1:8", "5:6", "4:6"}));
}

TEST(Validation, BuildRefusesBlockingProblemsButKeepsAdvisoryOnesForValidate) {
  auto spec = parse_notation("START -> a (1.0)\nORPHAN -> b (1.0)\n");
  ASSERT_TRUE(spec.has_value());
  EXPECT_TRUE(Grammar::build(*spec).has_value());
  EXPECT_EQ(blocking_problems(*spec).size(), 0u);
  auto bad = parse_notation("START -> a (0.4)\nX -> X (1.0)\n");
  ASSERT_TRUE(bad.has_value());
  auto built = Grammar::build(*bad);
  ASSERT_FALSE(built.has_value());
  ASSERT_EQ(built.error().problems.size(), 2u);
  EXPECT_EQ(built.error().problems[0].where, "1:10");
  EXPECT_EQ(built.error().problems[1].where, "2:6");
}

}  // namespace
}  // namespace mpseq::grammar
