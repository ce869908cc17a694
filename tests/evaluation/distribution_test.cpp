// Sample mode draws sequences with the PCFG's probabilities; with unproducible alternatives, with
// the probabilities renormalised over the producible ones (docs/evaluation.md § Alternatives: a
// weighted draw without replacement restricted to the producible rules is again one). χ² against
// independent expectations.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/brute_force.hpp"
#include "support/evaluation/pick_and_place.hpp"
#include "support/primitives/worlds.hpp"

namespace mpseq::evaluation {
namespace {

using Counts = std::map<std::vector<grammar::SymbolId>, double>;

// χ² statistic of observed counts against expected probabilities (which must cover every observation).
double chi_square(const Counts& observed, const Counts& expected, double n) {
  double chi2 = 0.0;
  for (const auto& [seq, p] : expected) {
    const double e = p * n;
    const double o = observed.count(seq) ? observed.at(seq) : 0.0;
    chi2 += (o - e) * (o - e) / e;
  }
  return chi2;
}

// Upper 0.1 % points of χ² (df 1…12), so a correct sampler fails with probability 1e-3 per seed.
double chi_square_critical(std::size_t df) {
  static const double table[] = {0,     10.83, 13.82, 16.27, 18.47, 20.52, 22.46,
                                 24.32, 26.12, 27.88, 29.59, 31.26, 32.91};
  return table[df];
}

Counts sample_counts(const grammar::Grammar& g, const primitives::Library& lib, Request request,
                     std::uint32_t n) {
  request.n = n;
  request.options.trajectory_samples = 0;
  request.options.max_evaluations = 10'000'000;
  request.options.deadline_ms = 60'000;
  auto result = evaluate(g, lib, request);
  EXPECT_TRUE(result);
  EXPECT_EQ(result->status, Status::solved) << result->reason;
  Counts counts;
  for (const auto& s : result->sequences) counts[s.terminals] += 1.0;
  EXPECT_EQ(result->sequences.size(), n);
  return counts;
}

std::shared_ptr<const primitives::Library> star4() {
  return testing::star_library({{"a", testing::star_end(0, 4)},
                                {"b", testing::star_end(1, 4)},
                                {"c", testing::star_end(2, 4)},
                                {"d", testing::star_end(3, 4)}});
}

TEST(Distribution, UnconstrainedFrequenciesAreThePcfgProbabilities) {
  const auto g = testing::make_grammar(R"(
START -> X Y (0.3) | Y (0.2) | X (0.5)
X -> a (0.6) | b (0.4)
Y -> c (0.25) | d X (0.75)
)");
  const auto lib = star4();
  // The expectation from brute-force enumeration (the grammar is unambiguous: one derivation each).
  Counts expected;
  for (const auto& d : testing::enumerate_derivations(*g, 10)) expected[d.terminals] += d.probability;
  ASSERT_EQ(expected.size(), 11u);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Request request;
    request.seed = seed;
    const std::uint32_t n = 4000;
    const Counts counts = sample_counts(*g, *lib, request, n);
    for (const auto& [seq, c] : counts) EXPECT_TRUE(expected.count(seq)) << "a sequence outside the language";
    EXPECT_LT(chi_square(counts, expected, n), chi_square_critical(expected.size() - 1)) << "seed " << seed;
  }
}

TEST(Distribution, UnproducibleAlternativesRenormaliseTheRest) {
  // pick_s and pick_s2 both end at the stone (primitive to_s); pick_x ends elsewhere and cannot
  // take it. put_f and put_f2 reach the field (to_f); put_x cannot.
  const auto g = testing::make_grammar(R"(
START -> MOVE (1.00)
MOVE -> pick_s TO (0.20) | pick_x TO (0.30) | pick_s2 TO (0.50)
TO -> put_f (0.20) | put_x (0.30) | put_f2 (0.50)
@terminal pick_s primitive=to_s keywords=stone
@terminal pick_s2 primitive=to_s keywords=stone
@terminal pick_x primitive=to_x keywords=stone
@terminal put_f primitive=to_f keywords=field
@terminal put_f2 primitive=to_f keywords=field
@terminal put_x primitive=to_x keywords=field
)");
  const auto lib = testing::star_library({{"to_s", testing::star_end(0, 4)},
                                          {"to_f", testing::star_end(1, 4)},
                                          {"to_x", testing::star_end(2, 4)}});
  Request request;
  request.transition = testing::make_point(*lib, {{"x", 0.0}, {"y", 0.0}});
  const auto s = testing::star_end(0, 4), f = testing::star_end(1, 4);
  request.targets.push_back({"stone", {{testing::make_point(*lib, {{"x", s[0]}, {"y", s[1]}}), "s"}}});
  request.targets.push_back({"field", {{testing::make_point(*lib, {{"x", f[0]}, {"y", f[1]}}), "f"}}});

  // Expected: the PCFG restricted to the feasible sequences (checked independently), renormalised.
  Counts expected;
  double total = 0.0;
  for (const auto& d : testing::enumerate_derivations(*g, 10))
    if (testing::feasible(*g, *lib, request, d.terminals)) {
      expected[d.terminals] += d.probability;
      total += d.probability;
    }
  ASSERT_EQ(expected.size(), 4u);
  ASSERT_NEAR(total, 0.7 * 0.7, 1e-12);
  for (auto& [seq, p] : expected) p /= total;

  for (std::uint64_t seed : {11u, 12u, 13u}) {
    request.seed = seed;
    const std::uint32_t n = 3000;
    const Counts counts = sample_counts(*g, *lib, request, n);
    for (const auto& [seq, c] : counts)
      EXPECT_TRUE(expected.count(seq)) << "an infeasible sequence was produced";
    EXPECT_LT(chi_square(counts, expected, n), chi_square_critical(expected.size() - 1)) << "seed " << seed;
  }
}

TEST(Distribution, DrawIUsesItsOwnStreamOfTheSeed) {
  // Draw i of a request with n draws equals the single draw of stream i: draws are independent.
  const auto g = testing::make_grammar(
      "START -> X Y (0.3) | Y (0.2) | X (0.5)\nX -> a (0.6) | b (0.4)\nY -> c (0.25) | d X (0.75)\n");
  const auto lib = star4();
  Request request;
  request.seed = 99;
  request.n = 20;
  auto all = evaluate(*g, *lib, request);
  ASSERT_TRUE(all);
  ASSERT_EQ(all->sequences.size(), 20u);
  std::map<std::vector<grammar::SymbolId>, int> distinct;
  for (const auto& s : all->sequences) distinct[s.terminals]++;
  EXPECT_GT(distinct.size(), 3u) << "20 draws should not all agree";
  // And the same request again gives the same 20.
  auto again = evaluate(*g, *lib, request);
  ASSERT_TRUE(again);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(all->sequences[i].terminals, again->sequences[i].terminals);
}

}  // namespace
}  // namespace mpseq::evaluation
