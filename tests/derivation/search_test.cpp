// The search over derivations with a scheme of its own, no primitives: what a terminal does and which
// derivations are accepted come from the scheme, the order and the backtracking from the search.
#include "engine/derivation/search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "tests/support/grammar/grammar_from_text.hpp"

namespace mpseq::derivation {
namespace {

// Terminal x always fails; a complete derivation needs at least one b; every call is logged.
struct NeedsB {
  struct State {
    int bs = 0;
  };
  struct Step {
    std::string name;
  };
  explicit NeedsB(const grammar::Grammar& grammar) : g(grammar) {}

  const grammar::Grammar& g;
  std::size_t spend_left = 1'000'000;
  std::vector<std::string> ran;
  std::vector<std::vector<std::string>> failed_paths;
  std::vector<std::string> cut;

  bool spend() { return spend_left-- > 0; }
  TerminalVerdict run(grammar::SymbolId t, State& state, Step& step, const Place& place) {
    ran.push_back(g.symbol_name(t));
    if (g.symbol_name(t) == "x") {
      failed_paths.push_back(place.path()());
      return TerminalVerdict::failed;
    }
    step.name = g.symbol_name(t);
    state.bs += g.symbol_name(t) == "b";
    return TerminalVerdict::ok;
  }
  bool accept(const State& state, const Place&) { return state.bs > 0; }
  void attribute_failed(grammar::SymbolId, const std::string&, const Place&) {}
  void depth_cut(grammar::SymbolId s, const Place&) { cut.push_back(g.symbol_name(s)); }
};

std::string words(const grammar::Grammar& g, const std::vector<grammar::SymbolId>& terminals) {
  std::string out;
  for (auto t : terminals) out += g.symbol_name(t);
  return out;
}

const char* kTwo = "S -> A A (1.0)\nA -> a (0.5) | b (0.3) | x (0.2)\n";

TEST(DerivationSearch, FirstSkipsFailingTerminalsAndUnacceptedDerivations) {
  auto g = testing::make_grammar(kTwo);
  const std::vector<grammar::SymbolId> roots{*g->find("S")};
  std::map<std::string, int> seen;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    NeedsB scheme(*g);
    Search<NeedsB> search(*g, SearchOptions{}, scheme);
    Random rng = Random::stream(seed, 0);
    Search<NeedsB>::Partial found;
    ASSERT_EQ(search.first(rng, roots, {}, found), Search<NeedsB>::Outcome::found);
    const std::string w = words(*g, search.terminals(found));
    ++seen[w];
    EXPECT_NE(w.find('b'), std::string::npos) << w;
    EXPECT_EQ(w.find('x'), std::string::npos) << w;
    const std::map<char, double> p{{'a', 0.5}, {'b', 0.3}};
    EXPECT_DOUBLE_EQ(std::exp(found.logp), p.at(w[0]) * p.at(w[1])) << w;
    for (const auto& path : scheme.failed_paths) EXPECT_EQ(path, (std::vector<std::string>{"S", "A", "x"}));
  }
  // Exactly the accepted sentences, each drawn: ab, ba, bb.
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_TRUE(seen.count("ab") && seen.count("ba") && seen.count("bb"));
}

TEST(DerivationSearch, BestGivesTheAcceptedSequencesMostProbableFirst) {
  auto g = testing::make_grammar(kTwo);
  const std::vector<grammar::SymbolId> roots{*g->find("S")};
  NeedsB scheme(*g);
  Search<NeedsB> search(*g, SearchOptions{}, scheme);
  std::vector<Search<NeedsB>::Partial> found;
  ASSERT_EQ(search.best(5, roots, {}, found), Search<NeedsB>::Outcome::exhausted);  // only three exist
  // Brute force: every pair of A's, kept when it has a b and no x, by probability.
  const std::map<char, double> p{{'a', 0.5}, {'b', 0.3}, {'x', 0.2}};
  std::vector<std::pair<double, std::string>> expected;
  for (char l : {'a', 'b', 'x'})
    for (char r : {'a', 'b', 'x'}) {
      const std::string w{l, r};
      if (w.find('b') != std::string::npos && w.find('x') == std::string::npos)
        expected.emplace_back(p.at(l) * p.at(r), w);
    }
  std::stable_sort(expected.begin(), expected.end(), [](auto& a, auto& b) { return a.first > b.first; });
  ASSERT_EQ(found.size(), expected.size());
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_DOUBLE_EQ(std::exp(found[i].logp), expected[i].first);
    if (i > 0) {
      EXPECT_GE(found[i - 1].logp, found[i].logp);
    }
  }
  std::vector<std::string> got, want;
  for (std::size_t i = 0; i < found.size(); ++i) {
    got.push_back(words(*g, search.terminals(found[i])));
    want.push_back(expected[i].second);
  }
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
}

TEST(DerivationSearch, TheSchemesBudgetStopsTheSearch) {
  auto g = testing::make_grammar(kTwo);
  const std::vector<grammar::SymbolId> roots{*g->find("S")};
  NeedsB scheme(*g);
  scheme.spend_left = 2;  // S and the first A: the second A's choice is refused
  Search<NeedsB> search(*g, SearchOptions{}, scheme);
  Random rng(1);
  Search<NeedsB>::Partial found;
  EXPECT_EQ(search.first(rng, roots, {}, found), Search<NeedsB>::Outcome::stopped);
  EXPECT_EQ(scheme.ran.size(), 1u);  // the first A's terminal
}

TEST(DerivationSearch, TheDepthBoundCutsAndSaysSo) {
  // Five s's need five levels of S; three are allowed.
  auto g = testing::make_grammar("S -> s S (0.9) | s (0.1)\n");
  const std::vector<grammar::SymbolId> roots{*g->find("S")};
  NeedsB scheme(*g);
  SearchOptions options;
  options.max_depth = 3;
  Search<NeedsB> search(*g, options, scheme);
  Random rng(3);
  Search<NeedsB>::Partial found;
  // No b anywhere: nothing is accepted, and the cut makes it unproven.
  EXPECT_EQ(search.first(rng, roots, {}, found), Search<NeedsB>::Outcome::exhausted);
  EXPECT_TRUE(search.depth_cut());
  ASSERT_FALSE(scheme.cut.empty());
  EXPECT_EQ(scheme.cut.front(), "S");
  EXPECT_EQ(search.stats().deepest, 4u);  // the cut S's children
}

TEST(DerivationSearch, TheNodeBoundStopsAWideTree) {
  auto g = testing::make_grammar("S -> A A A A (1.0)\nA -> b b b (1.0)\n");
  const std::vector<grammar::SymbolId> roots{*g->find("S")};
  NeedsB scheme(*g);
  SearchOptions options;
  options.max_nodes = 10;  // S, four A's, then three more per A: 17
  Search<NeedsB> search(*g, options, scheme);
  Random rng(3);
  Search<NeedsB>::Partial found;
  EXPECT_EQ(search.first(rng, roots, {}, found), Search<NeedsB>::Outcome::stopped);
  EXPECT_TRUE(search.size_cut());
  options.max_nodes = 17;
  Search<NeedsB> roomy(*g, options, scheme);
  EXPECT_EQ(roomy.first(rng, roots, {}, found), Search<NeedsB>::Outcome::found);
  EXPECT_EQ(words(*g, roomy.terminals(found)), "bbbbbbbbbbbb");
}

}  // namespace
}  // namespace mpseq::derivation
