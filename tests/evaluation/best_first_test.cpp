// most_probable and top_k against brute force: every derivation of small grammars enumerated,
// each terminal sequence checked by an independent straight-line run of scheme (10).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "engine/core/random.hpp"
#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/brute_force.hpp"
#include "support/evaluation/pick_and_place.hpp"
#include "support/primitives/worlds.hpp"

namespace mpseq::evaluation {
namespace {

// A random grammar over nonterminals S, A, B and star terminals t0..t3, each nonterminal with a
// terminal-only alternative so every one derives a finite sentence.
std::string random_grammar(std::uint64_t seed) {
  Random rng(seed);
  const char* nts[] = {"S", "A", "B"};
  const char* syms[] = {"A", "B", "t0", "t1", "t2", "t3"};
  std::string text = "@start S\n";
  for (const char* nt : nts) {
    const int alts = 2 + static_cast<int>(rng.below(2));
    std::vector<double> w;
    for (int i = 0; i < alts; ++i) w.push_back(0.2 + rng.uniform());
    double total = 0;
    for (double x : w) total += x;
    text += std::string(nt) + " ->";
    double left = 1.0;
    for (int i = 0; i < alts; ++i) {
      // Probabilities with two decimals, the last one taking up the rest, so they sum to 1.
      double p = i + 1 == alts ? left : std::max(0.05, std::round(100.0 * w[i] / total) / 100.0);
      p = std::round(p * 100.0) / 100.0;
      left -= p;
      std::string rhs;
      const int len = 1 + static_cast<int>(rng.below(3));
      for (int j = 0; j < len; ++j)
        rhs += std::string(" ") + (i == 0 ? syms[2 + rng.below(4)] : syms[rng.below(6)]);
      char buf[32];
      std::snprintf(buf, sizeof buf, " (%.2f)", p);
      text += (i ? " |" : "") + rhs + buf;
    }
    text += "\n";
  }
  text += "@terminal t0 keywords=k\n";
  return text;
}

struct Expectation {
  std::vector<std::pair<std::vector<grammar::SymbolId>, double>> ranked;  // by best derivation, descending
};

Expectation brute_force(const grammar::Grammar& g, const primitives::Library& lib, const Request& r,
                        unsigned depth) {
  const std::size_t limit = 100000;
  const auto all = testing::enumerate_derivations(g, depth, limit);
  EXPECT_LT(all.size(), limit) << "the enumeration was cut short";
  std::map<std::vector<grammar::SymbolId>, double> best;  // the best derivation of each sequence
  for (const auto& d : all) best[d.terminals] = std::max(best[d.terminals], d.probability);
  for (auto it = best.begin(); it != best.end();)
    it = testing::feasible(g, lib, r, it->first) ? std::next(it) : best.erase(it);
  Expectation e;
  e.ranked.assign(best.begin(), best.end());
  std::stable_sort(e.ranked.begin(), e.ranked.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return e;
}

class BestFirst : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(BestFirst, MatchesBruteForce) {
  const std::string text = random_grammar(GetParam());
  std::shared_ptr<const grammar::Grammar> g;
  try {
    g = testing::make_grammar(text);
  } catch (const std::exception& e) {
    GTEST_SKIP() << "generated grammar rejected: " << e.what();
  }
  const auto lib = testing::star_library({{"t0", testing::star_end(0, 4)},
                                          {"t1", testing::star_end(1, 4)},
                                          {"t2", testing::star_end(2, 4)},
                                          {"t3", testing::star_end(3, 4)}});
  Request r;
  r.transition = testing::make_point(*lib, {{"x", 0.0}, {"y", 0.0}});
  // Two t0 targets, both at t0's end: a t0 right after another t0 starts on the point (reachable),
  // a third t0 finds none left; and a via-point at t2's end must be passed by someone.
  const auto e0 = testing::star_end(0, 4), e2 = testing::star_end(2, 4);
  const auto k = testing::make_point(*lib, {{"x", e0[0]}, {"y", e0[1]}});
  r.targets.push_back({"k", {{k, "first"}, {k, "second"}}});
  r.viapoints.push_back({testing::make_point(*lib, {{"x", e2[0]}, {"y", e2[1]}}), "v"});
  const unsigned depth = 4;
  r.options.max_depth = depth;
  r.options.trajectory_samples = 0;
  r.options.max_evaluations = 1'000'000;
  r.options.deadline_ms = 60'000;

  const Expectation expected = brute_force(*g, *lib, r, depth);

  r.mode = Mode::most_probable;
  auto best = evaluate(*g, *lib, r);
  ASSERT_TRUE(best);
  if (expected.ranked.empty()) {
    EXPECT_NE(best->status, Status::solved) << text;
    EXPECT_TRUE(best->sequences.empty());
    return;
  }
  ASSERT_EQ(best->status, Status::solved) << text << best->reason;
  ASSERT_EQ(best->sequences.size(), 1u);
  EXPECT_NEAR(best->sequences[0].probability, expected.ranked[0].second, 1e-12) << text;
  EXPECT_TRUE(testing::feasible(*g, *lib, r, best->sequences[0].terminals));

  r.mode = Mode::top_k;
  r.k = 5;
  auto top = evaluate(*g, *lib, r);
  ASSERT_TRUE(top);
  ASSERT_EQ(top->status, Status::solved);
  const std::size_t want = std::min<std::size_t>(5, expected.ranked.size());
  ASSERT_EQ(top->sequences.size(), want) << text;
  std::map<std::vector<grammar::SymbolId>, double> reference(expected.ranked.begin(), expected.ranked.end());
  for (std::size_t i = 0; i < want; ++i) {
    const auto& seq = top->sequences[i];
    EXPECT_NEAR(seq.probability, expected.ranked[i].second, 1e-12) << "rank " << i << "\n" << text;
    ASSERT_TRUE(reference.count(seq.terminals)) << "an infeasible sequence at rank " << i;
    EXPECT_NEAR(reference.at(seq.terminals), seq.probability, 1e-12) << "not its best derivation";
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(top->sequences[j].terminals, seq.terminals) << "duplicate";
  }
}

INSTANTIATE_TEST_SUITE_P(RandomGrammars, BestFirst, ::testing::Range<std::uint64_t>(1, 31));

TEST(BestFirstScene, MostProbableOfThePickAndPlaceTaskWithTwoFeasibleMoves) {
  // A stone only pick_near reaches and a field both places reach? No: fields are disjoint, so give
  // two field targets... instead use a near stone and a field reached by place_right only: the one
  // feasible sequence is the most probable, and top_k finds exactly that one.
  const auto g = testing::make_grammar(testing::kPickAndPlaceGrammar);
  const auto lib = testing::pick_and_place_library();
  Request r = testing::pick_and_place_request(*lib, 0.45, 0.30, 0.50, -0.30);
  r.mode = Mode::top_k;
  r.k = 3;
  auto result = evaluate(*g, *lib, r);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, Status::solved);
  ASSERT_EQ(result->sequences.size(), 1u);
  EXPECT_DOUBLE_EQ(result->sequences[0].probability, 0.40 * 0.53);
  ASSERT_EQ(result->sequences[0].steps.size(), 5u);
  EXPECT_EQ(result->sequences[0].steps[0].trajectory.phase.size(), 50u) << "rebuilt steps carry trajectories";
}

}  // namespace
}  // namespace mpseq::evaluation
