// The operators that connect grammars: what each does to rules and counts, that chunk/inline and
// split/merge undo each other, and the canonical form they leave.
#include "engine/induction/operators.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

Symbol nt(std::size_t k) {
  return nonterminal_symbol(k);
}

CandidateGrammar lgg(const std::vector<std::string>& lines, std::vector<std::string>& terminals) {
  return least_general_grammar(corpus_of(lines), terminals);
}

TEST(Operators, TheLeastGeneralGrammarHasOneAlternativePerDistinctDemonstration) {
  std::vector<std::string> terminals;
  auto corpus = corpus_of({"a b c", "a b c", "b c"});
  corpus.sequences[2].count = 5;
  const auto g = least_general_grammar(corpus, terminals);
  EXPECT_EQ(terminals, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(g.rules[0].size(), 2u);  // "a b c" twice is one alternative
  double start = 0.0;
  for (const auto& r : g.rules[0]) start += r.count;
  EXPECT_DOUBLE_EQ(start, 7.0);
  // One preterminal per terminal, counted by its occurrences: b and c occur 2 + 5 times.
  ASSERT_EQ(g.rules.size(), 4u);
  for (std::size_t a = 1; a < 4; ++a) {
    ASSERT_EQ(g.rules[a].size(), 1u);
    EXPECT_EQ(g.rules[a][0].rhs.size(), 1u);
    EXPECT_FALSE(is_nonterminal(g.rules[a][0].rhs[0]));
  }
  const auto spec_ok = induce(corpus, InductionOptions{.max_proposals = 1});
  ASSERT_TRUE(spec_ok);
  const auto learned = build(spec_ok->grammar);
  // With no search at all, the grammar is the demonstrations, at their frequencies.
  EXPECT_NEAR(probability(*learned, words("a b c")), 2.0 / 7.0, 1e-4);
  EXPECT_NEAR(probability(*learned, words("b c")), 5.0 / 7.0, 1e-4);
  EXPECT_FALSE(accepts(*learned, words("a b")));
}

TEST(Operators, ChunkReplacesEveryNonOverlappingOccurrenceAndCountsThem) {
  std::vector<std::string> terminals;
  const auto g = lgg({"a b a b a", "b a b"}, terminals);
  const auto candidates = chunk_candidates(g, 5);
  ASSERT_FALSE(candidates.empty());
  // "a b" occurs twice in the first (non-overlapping) and once in the second: 3.
  const auto ab = std::find_if(candidates.begin(), candidates.end(), [&](const ChunkCandidate& c) {
    return c.symbols.size() == 2 && g.rules[nonterminal_index(c.symbols[0])][0].rhs[0] == 0;
  });
  ASSERT_NE(ab, candidates.end());
  EXPECT_EQ(ab->occurrences, 3u);
  const auto chunked = chunk(g, ab->symbols);
  EXPECT_EQ(chunked.nonterminal_count(), g.nonterminal_count() + 1);
  EXPECT_LT(chunked.size(), g.size() + 2);
  // The new nonterminal's count is the number of replaced occurrences (each demonstration once).
  double chunk_count = -1;
  for (const auto& alternatives : chunked.rules)
    if (alternatives.size() == 1 && alternatives[0].rhs.size() == 2 && is_nonterminal(alternatives[0].rhs[0]))
      chunk_count = alternatives[0].count;
  EXPECT_DOUBLE_EQ(chunk_count, 3.0);
}

TEST(Operators, InlineUndoesChunk) {
  std::vector<std::string> terminals;
  const auto g = lgg({"a b c a b", "c a b"}, terminals);
  for (const auto& c : chunk_candidates(g, 3)) {
    const auto chunked = chunk(g, c.symbols);
    bool undone = false;
    for (auto k : inline_candidates(chunked)) undone = undone || inline_nonterminal(chunked, k) == g;
    EXPECT_TRUE(undone) << "chunk of " << c.symbols.size() << " symbols";
  }
}

TEST(Operators, MergeUnitesRulesDropsSelfRulesAndSplitUndoesIt) {
  // N0 -> N1 N2 ; N1 -> a ; N2 -> b
  CandidateGrammar g;
  g.terminal_count = 2;
  g.rules = {{{{nt(1), nt(2)}, 4}}, {{{0}, 4}}, {{{1}, 4}}};
  canonicalize(g);
  const auto merged = merge(g, 1, 2);
  ASSERT_EQ(merged.nonterminal_count(), 2u);
  ASSERT_EQ(merged.rules[1].size(), 2u);  // N1 -> a | b
  EXPECT_EQ(merged.rules[0][0].rhs, (std::vector<Symbol>{nt(1), nt(1)}));
  // Splitting the two uses apart gives both copies both rules; EM then prunes the unused ones.
  const auto split_back = split(merged, 1, {false, true});
  ASSERT_EQ(split_back.nonterminal_count(), 3u);
  EXPECT_EQ(split_back.rules[1].size(), 2u);
  EXPECT_EQ(split_back.rules[2].size(), 2u);
  const std::vector<WeightedSentence> demo = {{{0, 1}, 4.0}};
  ChartScratch scratch;
  const auto scored = score_with_em(split_back, demo, 2, ScoreOptions{}, scratch);
  EXPECT_EQ(scored.grammar, g) << "EM should prune each copy back to the rule its use needs";
  // A merge that turns A -> B into A -> A drops that self-rule.
  CandidateGrammar unit;
  unit.terminal_count = 1;
  unit.rules = {{{{nt(1)}, 1}, {{0, 0}, 1}}, {{{0}, 1}}};
  const auto joined = merge(unit, 0, 1);
  ASSERT_EQ(joined.nonterminal_count(), 1u);
  for (const auto& r : joined.rules[0]) EXPECT_NE(r.rhs, std::vector<Symbol>{nt(0)});
}

TEST(Operators, CanonicalFormIsIdempotentAndIgnoresNamingAndOrder) {
  CandidateGrammar x, y;
  x.terminal_count = y.terminal_count = 2;
  x.rules = {{{{nt(1), nt(2)}, 1}, {{0}, 1}}, {{{0}, 1}}, {{{1}, 1}}};
  y.rules = {{{{0}, 1}, {{nt(2), nt(1)}, 1}}, {{{1}, 1}}, {{{0}, 1}}};  // N1 and N2 swapped, rules reordered
  canonicalize(x);
  canonicalize(y);
  EXPECT_EQ(x, y);
  EXPECT_EQ(fingerprint(x), fingerprint(y));
  auto again = x;
  canonicalize(again);
  EXPECT_EQ(again, x);
}

TEST(Operators, UnitCyclesAreFound) {
  CandidateGrammar g;
  g.terminal_count = 1;
  g.rules = {{{{nt(1)}, 1}}, {{{nt(2)}, 1}, {{0}, 1}}, {{{nt(1)}, 1}}};
  EXPECT_TRUE(has_unit_cycle(g));
  g.rules[2] = {{{0, 0}, 1}};
  EXPECT_FALSE(has_unit_cycle(g));
}

TEST(Operators, AdjacentTerminalsAreExactlyTheNeighboursInSampledSentences) {
  // N0 -> c N1 ; N1 -> a b | a N1 b: c a, a a, a b, b b are neighbours; b a and a c never.
  const Symbol a = 0, b = 1, c = 2;
  CandidateGrammar g;
  g.terminal_count = 3;
  g.rules = {{{{c, nt(1)}, 1}}, {{{a, b}, 1}, {{a, nt(1), b}, 1}}};
  const std::vector<std::string> terminals = {"a", "b", "c"};
  const auto built = build(exact_spec(g, {1.0, 0.6, 0.4}, terminals));
  ASSERT_TRUE(built);
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& s : sample_sentences(*built, 2000, 3))
    for (std::size_t k = 0; k + 1 < s.size(); ++k) seen.insert({s[k], s[k + 1]});
  std::set<std::pair<std::string, std::string>> adjacent;
  const auto table = adjacent_terminals(g);
  for (std::size_t x = 0; x < 3; ++x)
    for (std::size_t y = 0; y < 3; ++y)
      if (table[x * 3 + y]) adjacent.insert({terminals[x], terminals[y]});
  EXPECT_EQ(adjacent, seen);
  EXPECT_EQ(adjacent.size(), 4u);
  EXPECT_FALSE(adjacent.count({"b", "a"}));
}

}  // namespace
}  // namespace mpseq::induction::testing
