// The text notation: the paper's lines verbatim, the directives, canonical printing and exact round
// trips, and every malformed input as a located error.
#include "engine/grammar/notation.hpp"

#include <gtest/gtest.h>

#include "engine/grammar/limits.hpp"
#include "fixtures.hpp"

namespace mpseq::grammar {
namespace {

using testing::kPaperGrammar2;
using testing::kPaperGrammar4;

GrammarSpec parsed(const std::string& text) {
  auto spec = parse_notation(text);
  EXPECT_TRUE(spec.has_value()) << (spec ? "" : spec.error().message);
  return spec ? std::move(*spec) : GrammarSpec{};
}

TEST(Notation, PaperGrammar4ParsesVerbatim) {
  const GrammarSpec spec = parsed(kPaperGrammar4);
  ASSERT_EQ(spec.rules.size(), 7u);
  EXPECT_EQ(spec.rules[1].lhs, "MOVE");
  EXPECT_EQ(spec.rules[1].rhs, (std::vector<std::string>{"pick_near", "TO"}));
  EXPECT_EQ(spec.rules[1].p, 0.40);
  EXPECT_EQ(spec.rules[2].rhs, (std::vector<std::string>{"pick_far", "TO"}));
  EXPECT_EQ(spec.rules[2].p, 0.60);
  EXPECT_EQ(spec.rules[4].p, 0.53);
  EXPECT_EQ(spec.rules[5].rhs, (std::vector<std::string>{"close", "place_left", "open"}));
  EXPECT_EQ(spec.start, (std::vector<std::string>{"START"}));
  EXPECT_EQ(spec.rules[2].where, "2:31");
  EXPECT_EQ(spec.rules[2].where_p, "2:43");
}

TEST(Notation, UnicodeArrowCommentsAndContinuationLines) {
  const GrammarSpec spec = parsed(
      "# the move grammar\n"
      "START → MOVE (1.00)   # one move\n"
      "\n"
      "MOVE → pick_near TO (0.40)\n"
      "     | pick_far TO (0.60)\n"
      "TO -> home (1)\n");
  ASSERT_EQ(spec.rules.size(), 4u);
  EXPECT_EQ(spec.rules[2].lhs, "MOVE");
  EXPECT_EQ(spec.rules[2].rhs, (std::vector<std::string>{"pick_far", "TO"}));
  EXPECT_EQ(spec.rules[2].where, "5:8");
  EXPECT_EQ(spec.rules[3].p, 1.0);
}

TEST(Notation, DirectivesForNameStartAndTerminalAttributes) {
  const GrammarSpec spec = parsed(
      "@name tictactoe\n"
      "@start MOVE\n"
      "START -> MOVE (1.0)\n"
      "MOVE -> pick_far home (1.0)\n"
      "@terminal pick_far primitive=pick keywords=stone,field\n"
      "@terminal home\n");
  EXPECT_EQ(spec.name, "tictactoe");
  EXPECT_EQ(spec.start, (std::vector<std::string>{"MOVE"}));
  EXPECT_EQ(spec.where_start, "2:8");
  ASSERT_EQ(spec.terminals.size(), 2u);
  EXPECT_EQ(spec.terminals.at("pick_far").primitive, "pick");
  EXPECT_EQ(spec.terminals.at("pick_far").keywords, (std::vector<std::string>{"stone", "field"}));
  EXPECT_EQ(spec.terminals.at("home").primitive, "home");
  EXPECT_TRUE(spec.terminals.at("home").keywords.empty());
  EXPECT_EQ(spec.terminal_where.at("pick_far"), "5:11");
}

TEST(Notation, DefaultStartIsStartWhenItHasRulesElseTheFirstLeftHandSide) {
  EXPECT_EQ(parsed("A -> START (1.0)\nSTART -> x (1.0)\n").start, (std::vector<std::string>{"START"}));
  EXPECT_EQ(parsed("B -> x (1.0)\nA -> B (1.0)\n").start, (std::vector<std::string>{"B"}));
}

TEST(Notation, CanonicalTextOfThePaperGrammar) {
  EXPECT_EQ(print_notation(parsed(kPaperGrammar4)), kPaperGrammar4);
  EXPECT_EQ(print_notation(parsed(kPaperGrammar2)),
            "START -> A (1.00)\n"
            "A -> a b (0.70) | a A b (0.30)\n");
  const GrammarSpec with_attributes = parsed(
      "@terminal pick_far keywords=stone\n@start MOVE\n@name ttt\nSTART -> MOVE (1.0)\nMOVE -> pick_far "
      "(1.0)\n");
  EXPECT_EQ(print_notation(with_attributes),
            "@name ttt\n@start MOVE\n\nSTART -> MOVE (1.00)\nMOVE -> pick_far (1.00)\n\n"
            "@terminal pick_far keywords=stone\n");
}

TEST(Notation, ProbabilitiesPrintShortestAndReadBackExactly) {
  EXPECT_EQ(format_probability(0.4), "0.40");
  EXPECT_EQ(format_probability(1.0), "1.00");
  EXPECT_EQ(format_probability(0.125), "0.125");
  EXPECT_EQ(format_probability(1e-7), "1e-07");
  Random r(5);
  for (int i = 0; i < 2000; ++i) {
    const double p = r.uniform();
    const GrammarSpec spec = parsed("A -> a (" + format_probability(p) + ")\n");
    EXPECT_EQ(spec.rules[0].p, p);
  }
}

TEST(Notation, LongAlternativeListsBreakIntoContinuationLines) {
  std::string text = "S -> ";
  for (int i = 0; i < 20; ++i) text += (i ? " | t" : "t") + std::to_string(i) + " (0.05)";
  const GrammarSpec spec = parsed(text + "\n");
  const std::string printed = print_notation(spec);
  EXPECT_NE(printed.find("\n  | t1 (0.05)\n"), std::string::npos) << printed;
  EXPECT_EQ(parsed(printed), spec);
  EXPECT_EQ(print_notation(parsed(printed)), printed);
}

// text -> spec -> text is exact on the canonical text, and spec -> text -> spec the identity,
// for the paper's grammars and for random specs with names, start symbols and attributes.
TEST(Notation, RoundTripsExactly) {
  std::vector<GrammarSpec> specs{parsed(kPaperGrammar2), parsed(kPaperGrammar4)};
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    testing::RandomGrammarShape shape;
    shape.nonterminals = 1 + static_cast<int>(seed % 6);
    shape.terminals = 1 + static_cast<int>(seed % 4);
    GrammarSpec spec = testing::random_spec(seed, shape);
    Random r(seed);
    if (r.uniform() < 0.5) spec.name = "g" + std::to_string(seed);
    if (r.uniform() < 0.3) spec.start = {spec.rules.back().lhs};
    if (r.uniform() < 0.5) spec.terminals["a"] = {r.uniform() < 0.5 ? "a" : "prim_a", {}};
    if (r.uniform() < 0.5) spec.terminals["b"] = {"b", {"stone", "field"}};
    specs.push_back(spec);
  }
  for (const auto& spec : specs) {
    const std::string text = print_notation(spec);
    const GrammarSpec back = parsed(text);
    EXPECT_EQ(back, spec) << text;
    EXPECT_EQ(print_notation(back), text);
  }
}

struct BadInput {
  std::string text;
  std::string where;
  std::string message;  // a part of the message
};

TEST(Notation, EveryMalformedLineIsALocatedError) {
  const std::vector<BadInput> cases{
      {"A b (1.0)\n", "1:3", "expected '->' after 'A'"},
      {"A -> b\n", "1:7", "has no probability"},
      {"A -> b (x)\n", "1:8", "'x' is not a probability"},
      {"A -> b (0.5\n", "1:8", "missing ')'"},
      {"A -> b (0.5) c\n", "1:14", "after the probability"},
      {"A -> (1.0)\n", "1:6", "has a probability but no symbols"},
      {"A -> b (0.5) |\n", "1:15", "nothing after '|'"},
      {"A -> b (0.5) | | c (0.5)\n", "1:16", "empty alternative"},
      {"A -> b % c (1.0)\n", "1:8", "unexpected '%'"},
      {"A -> b -> c (1.0)\n", "1:8", "a second '->'"},
      {"| b (1.0)\n", "1:1", "continues the rule line above"},
      {"@nam x\n", "1:1", "unknown directive '@nam'"},
      {"@name\n", "1:6", "@name needs a name"},
      {"@name a b\n", "1:9", "takes one name"},
      {"@start\n", "1:1", "@start needs at least one symbol"},
      {"@start A\n@start B\n", "2:1", "declared twice (first at 1:8)"},
      {"@terminal x color=red\n", "1:13", "unknown terminal attribute 'color'"},
      {"@terminal x keywords=\n", "1:13", "empty keyword list"},
      {"@terminal x keywords=a,,b\n", "1:13", "keyword '' is empty"},
      {"@terminal x\n@terminal x\n", "2:11", "declared twice (first at 1:11)"},
      {"A -> b (1.0)\n  é -> c (1.0)\n", "2:3", "expected a nonterminal here, found 'é'"},
  };
  for (const auto& c : cases) {
    auto spec = parse_notation(c.text);
    ASSERT_FALSE(spec.has_value()) << c.text;
    ASSERT_FALSE(spec.error().problems.empty());
    EXPECT_EQ(spec.error().problems.front().where, c.where)
        << c.text << " -> " << spec.error().problems.front().message;
    EXPECT_NE(spec.error().problems.front().message.find(c.message), std::string::npos)
        << c.text << " -> " << spec.error().problems.front().message;
  }
}

TEST(Notation, AllProblemsOfADocumentAreReportedTogether) {
  auto spec = parse_notation("A -> b\nB c (1.0)\nC -> d (0.5) | e (0.5)\nD -> (x)\n");
  ASSERT_FALSE(spec.has_value());
  ASSERT_EQ(spec.error().problems.size(), 3u);
  EXPECT_EQ(spec.error().problems[0].where, "1:7");
  EXPECT_EQ(spec.error().problems[1].where, "2:3");
  EXPECT_EQ(spec.error().problems[2].where, "4:6");
}

TEST(Notation, NonUtf8BytesAreLocatedErrors) {
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"A -> \xff (1.0)\n", "1:6"},
           {"A -> b (1.0)\nB -> \xC0\xAF (1.0)\n", "2:6"},  // overlong '/'
           {"A -> \xED\xA0\x80 (1.0)\n", "1:6"},            // a UTF-16 surrogate
           {"A -> b (1.0) # caf\xE9\n", "1:19"},            // Latin-1 in a comment
           {"A -> b\x01 (1.0)\n", "1:7"}}) {                // a control character
    auto spec = parse_notation(text);
    ASSERT_FALSE(spec.has_value()) << text;
    EXPECT_EQ(spec.error().problems.front().where, where) << spec.error().problems.front().message;
  }
}

TEST(Notation, SizeLimitsAreEnforcedWithoutCrashing) {
  // 50 MB: refused at once, by size.
  std::string huge(50u << 20, ' ');
  auto big = parse_notation(huge);
  ASSERT_FALSE(big.has_value());
  EXPECT_EQ(big.error().code, ErrorCode::limit_exceeded);
  // A line over 64 KiB.
  auto long_line = parse_notation("A -> " + std::string(70'000, 'a') + " (1.0)\n");
  ASSERT_FALSE(long_line.has_value());
  EXPECT_EQ(long_line.error().code, ErrorCode::limit_exceeded);
  // A right-hand side of more than 1024 symbols.
  std::string rhs;
  for (int i = 0; i < 1100; ++i) rhs += " a";
  auto wide = parse_notation("A ->" + rhs + " (1.0)\n");
  ASSERT_FALSE(wide.has_value());
  EXPECT_EQ(wide.error().code, ErrorCode::limit_exceeded);
  // A name over 128 bytes.
  auto long_name = parse_notation("A -> " + std::string(200, 'x') + " (1.0)\n");
  ASSERT_FALSE(long_name.has_value());
  EXPECT_EQ(long_name.error().problems.front().where, "1:6");
}

TEST(Notation, AProblemFarInALongTextIsLocatedByItsLineAndColumn) {
  std::string text;
  for (int i = 0; i < 3000; ++i) text += "N" + std::to_string(i) + " → x (1.0)  # café → ∞\n";
  // On line 3001, after "A → " (4 characters) and 1000 names of 19 letters and a space: column 20005.
  text += "A →";
  for (int i = 0; i < 1000; ++i) text += " abcdefghijklmnopqrs";
  text += " % (1.0)  # ∞\n";
  auto spec = parse_notation(text);
  ASSERT_FALSE(spec.has_value());
  EXPECT_EQ(spec.error().problems.front().where, "3001:20005") << spec.error().problems.front().message;
}

TEST(Notation, ManyRulesWithinTheLimitsParse) {
  std::string text;
  for (int i = 0; i < 5000; ++i)
    text += "N" + std::to_string(i) + " -> N" + std::to_string(i + 1) + " (0.50) | x (0.50)\n";
  text += "N5000 -> x (1.00)\n";
  const GrammarSpec spec = parsed(text);
  EXPECT_EQ(spec.rules.size(), 10001u);
  EXPECT_TRUE(print_notation(spec) == text);  // (not EXPECT_EQ: it would print 200 kB)
}

}  // namespace
}  // namespace mpseq::grammar
