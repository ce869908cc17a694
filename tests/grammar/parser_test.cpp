// The chart parser against independent computations: brute-force enumeration of derivations on
// random grammars (unary chains and cycles, ambiguity, left recursion), closed forms, and the
// Viterbi tree's own product.
#include "engine/grammar/parser.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/grammar/validation.hpp"
#include "fixtures.hpp"

namespace mpseq::grammar {
namespace {

using testing::BruteForce;
using testing::kPaperGrammar2;
using testing::kPaperGrammar4;
using testing::make_grammar;
using testing::symbols;

double tree_product(const Derivation& d) {
  double p = 1.0;
  for (const auto& node : d.nodes)
    if (node.rule) p *= node.p;
  return p;
}

// Every node's children are exactly its rule's right-hand side.
void expect_well_formed(const Grammar& g, const Derivation& d) {
  for (const auto& node : d.nodes) {
    if (!node.rule) {
      EXPECT_TRUE(g.is_terminal(node.symbol));
      continue;
    }
    const Rule& rule = g.rule(*node.rule);
    EXPECT_EQ(rule.lhs, node.symbol);
    ASSERT_EQ(rule.rhs.size(), node.children.size());
    for (std::size_t k = 0; k < rule.rhs.size(); ++k)
      EXPECT_EQ(d.nodes[node.children[k]].symbol, rule.rhs[k]);
    EXPECT_EQ(node.p, rule.p);
  }
}

TEST(Parser, PaperGrammar4SentenceHasItsOnlyDerivationsProbability) {
  const Grammar g = make_grammar(kPaperGrammar4);
  const auto w = symbols(g, {"pick_far", "close", "place_left", "open", "home"});
  auto r = parse(g, w);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_NEAR(r->probability, 1.0 * 0.60 * 0.47 * 1.0, 1e-12);
  ASSERT_TRUE(r->best.has_value());
  EXPECT_NEAR(r->best->probability, 0.282, 1e-12);
  EXPECT_EQ(r->best->tree.leaves(), w);
  expect_well_formed(g, r->best->tree);
  EXPECT_EQ(g.symbol_name(r->best->tree.root().symbol), "START");
}

TEST(Parser, PaperGrammar2AnBnClosedForm) {
  const Grammar g = make_grammar(kPaperGrammar2);
  for (int n = 1; n <= 30; ++n) {
    std::vector<std::string> names(static_cast<std::size_t>(n), "a");
    names.insert(names.end(), static_cast<std::size_t>(n), "b");
    auto r = parse(g, symbols(g, names));
    ASSERT_TRUE(r.has_value());
    const double expected = 0.7 * std::pow(0.3, n - 1);
    EXPECT_NEAR(r->probability / expected, 1.0, 1e-12) << n;
    ASSERT_TRUE(r->best);
    EXPECT_NEAR(r->best->probability / expected, 1.0, 1e-12);
    EXPECT_EQ(r->best->tree.depth(), static_cast<std::size_t>(n + 2));
  }
}

TEST(Parser, SequenceOutsideTheLanguageHasProbabilityZeroAndNoBest) {
  const Grammar g = make_grammar(kPaperGrammar2);
  for (const auto& names : std::vector<std::vector<std::string>>{{"a"}, {"a", "a", "b"}, {"b", "a"}, {}}) {
    auto r = parse(g, symbols(g, names));
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->probability, 0.0);
    EXPECT_FALSE(r->best.has_value());
  }
}

TEST(Parser, UnknownTerminalIsALocatedError) {
  const Grammar g = make_grammar(kPaperGrammar4);
  std::vector<std::string> names{"pick_far", "jump", "TO"};
  auto r = to_sequence(g, names);
  ASSERT_FALSE(r.has_value());
  ASSERT_EQ(r.error().problems.size(), 2u);
  EXPECT_EQ(r.error().problems[0].where, "/sequence/1");
  EXPECT_NE(r.error().problems[0].message.find("'jump' is not a terminal"), std::string::npos);
  EXPECT_EQ(r.error().problems[1].where, "/sequence/2");
  EXPECT_NE(r.error().problems[1].message.find("nonterminal"), std::string::npos);
}

TEST(Parser, UnaryCycleMatchesGeometricSeries) {
  // A -> B (0.3) | a (0.7);  B -> A (0.6) | b (0.4). inside(A, "a") = 0.7 / (1 − 0.18).
  const Grammar g = make_grammar("A -> B (0.3) | a (0.7)\nB -> A (0.6) | b (0.4)\n");
  auto r = parse(g, symbols(g, {"a"}));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->probability, 0.7 / (1 - 0.18), 1e-12);
  ASSERT_TRUE(r->best);
  EXPECT_NEAR(r->best->probability, 0.7, 1e-12);
  auto rb = parse(g, symbols(g, {"b"}));
  ASSERT_TRUE(rb.has_value());
  EXPECT_NEAR(rb->probability, 0.3 * 0.4 / (1 - 0.18), 1e-12);
  EXPECT_NEAR(rb->best->probability, 0.12, 1e-12);
  EXPECT_EQ(rb->best->tree.nodes.size(), 3u);
}

TEST(Parser, LeftRecursionCountsEveryBracketing) {
  // S -> S S (0.4) | a (0.6): inside(a^n) = Catalan(n−1) 0.4^(n−1) 0.6^n.
  const Grammar g = make_grammar("S -> S S (0.4) | a (0.6)\n");
  double catalan = 1;
  for (int n = 1; n <= 12; ++n) {
    auto r = parse(g, symbols(g, std::vector<std::string>(static_cast<std::size_t>(n), "a")));
    ASSERT_TRUE(r.has_value());
    const double expected = catalan * std::pow(0.4, n - 1) * std::pow(0.6, n);
    EXPECT_NEAR(r->probability / expected, 1.0, 1e-10) << n;
    EXPECT_NEAR(r->best->probability / (std::pow(0.4, n - 1) * std::pow(0.6, n)), 1.0, 1e-10);
    catalan = catalan * 2 * (2 * n - 1) / (n + 1);
  }
}

TEST(Parser, LongRightHandSide) {
  std::string rule = "S ->";
  for (int i = 0; i < 200; ++i) rule += i % 2 ? " b" : " a";
  const Grammar g = make_grammar(rule + " (0.5) | X (0.5)\nX -> a (1.0)\n");
  std::vector<std::string> names;
  for (int i = 0; i < 200; ++i) names.push_back(i % 2 ? "b" : "a");
  auto r = parse(g, symbols(g, names));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->probability, 0.5, 1e-15);
  EXPECT_EQ(r->best->tree.leaves(), symbols(g, names));
}

TEST(Parser, UnderflowingProbabilityKeepsItsLog) {
  const Grammar g = make_grammar("S -> a S (0.1) | a (0.9)\n");
  auto r = parse(g, symbols(g, std::vector<std::string>(400, "a")));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->log_probability, 399 * std::log(0.1) + std::log(0.9), 1e-8);
  ASSERT_TRUE(r->best);
  EXPECT_EQ(r->best->tree.leaves().size(), 400u);
}

TEST(Parser, SeveralStartSymbolsAreEquallyLikely) {
  const Grammar g = make_grammar("@start A B\nA -> x (1.0)\nB -> x (0.5) | y (0.5)\n");
  auto r = parse(g, symbols(g, {"x"}));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->probability, 0.5 * (1.0 + 0.5), 1e-15);
  EXPECT_NEAR(r->best->probability, 0.5, 1e-15);
}

// The core property: on many small random grammars, the chart's inside and Viterbi probabilities
// equal the brute-force sums and maxima over derivations, for every sentence up to length 4.
TEST(Parser, MatchesBruteForceOnRandomGrammars) {
  int checked_grammars = 0, checked_sentences = 0, with_cycles = 0;
  for (std::uint64_t seed = 1; seed <= 1000 && checked_grammars < 250; ++seed) {
    testing::RandomGrammarShape shape;
    shape.nonterminals = 2 + static_cast<int>(seed % 3);
    auto spec = testing::random_spec(seed, shape);
    if (!blocking_problems(spec).empty()) continue;
    auto built = Grammar::build(spec);
    ASSERT_TRUE(built.has_value());
    const Grammar& g = *built;
    Parser parser(g);
    BruteForce brute(g, 4, 70);
    const auto enumeration = brute.sentences();
    bool cyclic = false;
    for (const Rule& r : g.rules())
      if (r.rhs.size() == 1 && g.is_nonterminal(r.rhs[0])) cyclic = true;
    with_cycles += cyclic;
    ++checked_grammars;
    for (const auto& [w, total] : enumeration.total) {
      auto r = parser.parse(w);
      ASSERT_TRUE(r.has_value()) << r.error().message;
      EXPECT_NEAR(r->probability, total, 1e-9 + 1e-6 * total) << "seed " << seed << "\n"
                                                              << print_notation(spec);
      ASSERT_TRUE(r->best.has_value());
      EXPECT_NEAR(r->best->probability, enumeration.best.at(w), 1e-12 + 1e-9 * total);
      EXPECT_NEAR(tree_product(r->best->tree), r->best->probability, 1e-12 * r->best->probability + 1e-300);
      EXPECT_EQ(r->best->tree.leaves(), w);
      expect_well_formed(g, r->best->tree);
      ++checked_sentences;
    }
    // And a sentence brute force never produced has probability 0.
    std::vector<SymbolId> odd;
    for (SymbolId t : g.terminals()) odd.push_back(t);
    if (!odd.empty() && !enumeration.total.count(odd) && odd.size() <= 4) {
      auto r = parser.parse(odd);
      ASSERT_TRUE(r.has_value());
      EXPECT_EQ(r->probability, 0.0);
    }
  }
  EXPECT_GE(checked_grammars, 150);
  EXPECT_GE(checked_sentences, 500);
  EXPECT_GE(with_cycles, 10);
}

TEST(Parser, StepBudgetStopsCubicWorkWithAnError) {
  const Grammar g = make_grammar("S -> S S (0.4) | a (0.6)\n");
  ParseOptions options;
  options.max_steps = 100'000;
  auto r = parse(g, symbols(g, std::vector<std::string>(1000, "a")), options);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::limit_exceeded);
  EXPECT_NE(r.error().message.find("steps"), std::string::npos);
}

TEST(Parser, ChartBudgetIsAnError) {
  const Grammar g = make_grammar("S -> S S (0.4) | a (0.6)\n");
  ParseOptions options;
  options.max_items = 1000;
  auto r = parse(g, symbols(g, std::vector<std::string>(100, "a")), options);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::limit_exceeded);
}

// The length limit has one check: to_sequence and the parser refuse one terminal more with its error,
// before looking at a single name or symbol, and the limit itself is accepted.
TEST(Parser, SequenceLengthIsCheckedOnce) {
  const std::size_t limit = limits::kMaxSequenceLength;
  EXPECT_TRUE(check_sequence_length(0));
  EXPECT_TRUE(check_sequence_length(limit));
  const auto refused = check_sequence_length(limit + 1);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(refused.error().message, "the sequence has " + std::to_string(limit + 1) +
                                         " symbols; the limit is " + std::to_string(limit));
  ASSERT_EQ(refused.error().problems.size(), 1u);
  EXPECT_EQ(refused.error().problems[0].where, "/sequence");
  EXPECT_EQ(refused.error().problems[0].message, "too long");

  const Grammar g = make_grammar("S -> S a (0.5) | a (0.5)\n");
  auto named = to_sequence(g, std::vector<std::string>(limit + 1, "nope"));
  ASSERT_FALSE(named);
  EXPECT_EQ(named.error().message, refused.error().message);
  EXPECT_EQ(named.error().problems.size(), 1u);
  EXPECT_TRUE(to_sequence(g, std::vector<std::string>(limit, "a")));
  auto parsed = parse(g, std::vector<SymbolId>(limit + 1, *g.find("a")));
  ASSERT_FALSE(parsed);
  EXPECT_EQ(parsed.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(parsed.error().message, refused.error().message);
}

}  // namespace
}  // namespace mpseq::grammar
