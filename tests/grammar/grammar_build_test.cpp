// The indexed grammar: symbol table, start symbols, rules per nonterminal, terminal attributes.
#include "engine/grammar/grammar.hpp"

#include <gtest/gtest.h>

#include "fixtures.hpp"

namespace mpseq::grammar {
namespace {

TEST(GrammarBuild, IndexesThePaperGrammar4) {
  auto spec = parse_notation(std::string(testing::kPaperGrammar4) +
                             "@terminal pick_far primitive=pick keywords=stone\n");
  ASSERT_TRUE(spec.has_value());
  auto built = Grammar::build(*spec);
  ASSERT_TRUE(built.has_value()) << built.error().message;
  const Grammar& g = *built;
  EXPECT_EQ(g.nonterminals().size(), 5u);
  EXPECT_EQ(g.terminals().size(), 7u);
  EXPECT_EQ(g.symbol_count(), 12u);
  ASSERT_EQ(g.start().size(), 1u);
  EXPECT_EQ(g.symbol_name(g.start()[0]), "START");
  const SymbolId move = *g.find("MOVE");
  EXPECT_TRUE(g.is_nonterminal(move));
  ASSERT_EQ(g.rules_of(move).size(), 2u);
  const Rule& second = g.rule(g.rules_of(move)[1]);
  EXPECT_EQ(second.id, 2u);
  EXPECT_EQ(second.alternative, 1u);
  EXPECT_EQ(second.p, 0.60);
  EXPECT_EQ(g.symbol_name(second.rhs[0]), "pick_far");
  EXPECT_EQ(g.terminal(*g.find("pick_far")).primitive, "pick");
  EXPECT_EQ(g.terminal(*g.find("pick_far")).keywords, (std::vector<std::string>{"stone"}));
  EXPECT_EQ(g.terminal(*g.find("home")).primitive, "home");
  EXPECT_TRUE(g.terminal(*g.find("home")).keywords.empty());
  EXPECT_FALSE(g.find("nothing").has_value());
}

TEST(GrammarBuild, DefaultStartWithoutExplicitList) {
  GrammarSpec spec;
  spec.rules = {{"A", {"x"}, 1.0, "", ""}, {"START", {"A"}, 1.0, "", ""}};
  auto g = Grammar::build(spec);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->symbol_name(g->start()[0]), "START");
  spec.rules[1].lhs = "B";
  auto h = Grammar::build(spec);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->symbol_name(h->start()[0]), "A");
}

TEST(GrammarBuild, RefusesUnusableGrammarsWithEveryProblem) {
  GrammarSpec empty;
  auto none = Grammar::build(empty);
  ASSERT_FALSE(none.has_value());
  EXPECT_NE(none.error().message.find("no rules"), std::string::npos);
  auto spec = parse_notation("@start X\nSTART -> a (0.5) | LOOP (0.2)\nLOOP -> LOOP (1.0)\n");
  ASSERT_TRUE(spec.has_value());
  auto bad = Grammar::build(*spec);
  ASSERT_FALSE(bad.has_value());
  ASSERT_EQ(bad.error().problems.size(), 3u);  // sum of START, undefined X, LOOP never finishes
  EXPECT_EQ(bad.error().problems[0].where, "2:10");
  EXPECT_EQ(bad.error().problems[1].where, "1:8");
  EXPECT_EQ(bad.error().problems[2].where, "3:9");
}

}  // namespace
}  // namespace mpseq::grammar
