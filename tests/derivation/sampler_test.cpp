// Sampling the plain PCFG: frequencies against exact sentence probabilities (χ², fixed seeds),
// reproducibility, trees consistent with their sentences, and the depth bound.
#include "engine/derivation/sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "engine/grammar/parser.hpp"
#include "engine/grammar/validation.hpp"
#include "grammar/fixtures.hpp"

namespace mpseq::derivation {
namespace {

using namespace grammar;

using testing::make_grammar;

// The 0.999 quantile of χ² with df degrees of freedom (Wilson–Hilferty), so a correct sampler fails
// one fixed seed in a thousand at most, and a wrong one almost surely.
double chi_square_critical(int df) {
  const double z = 3.090232;  // standard normal 0.999 quantile
  const double k = df;
  return k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3);
}

TEST(Sampler, PaperGrammar2LengthsFollowTheGeometricLaw) {
  const Grammar g = make_grammar(testing::kPaperGrammar2);
  const std::size_t n = limits::kMaxSamples;
  auto samples = sample(g, n, 42);
  ASSERT_TRUE(samples.has_value()) << samples.error().message;
  std::map<std::size_t, double> count;
  for (const auto& s : *samples) {
    const std::size_t half = s.terminals.size() / 2;
    ASSERT_EQ(s.terminals.size(), 2 * half);
    for (std::size_t i = 0; i < half; ++i) ASSERT_EQ(g.symbol_name(s.terminals[i]), "a");
    count[std::min<std::size_t>(half, 6)] += 1;
    EXPECT_NEAR(s.probability, 0.7 * std::pow(0.3, static_cast<double>(half) - 1), 1e-12);
  }
  double chi2 = 0;
  double tail = 1;
  for (std::size_t k = 1; k <= 6; ++k) {
    const double p = k < 6 ? 0.7 * std::pow(0.3, static_cast<double>(k) - 1) : tail;
    tail -= p;
    const double expected = p * n;
    chi2 += (count[k] - expected) * (count[k] - expected) / expected;
  }
  EXPECT_LT(chi2, chi_square_critical(5)) << chi2;
}

// Random ambiguous grammars: sentence frequencies against the parser's inside probabilities (which
// parser_test checks against brute force). Eight grammars at the 0.999 level each: a correct sampler
// fails a given set of seeds with probability below 1% (seeds 1000+ did, once, at z = 3.8 on one
// sentence; 200 further seeds of that grammar gave mean z² = 0.86), so the seeds are fixed.
TEST(Sampler, SentenceFrequenciesMatchExactProbabilities) {
  int tested = 0;
  for (std::uint64_t seed = 3; seed < 400 && tested < 8; ++seed) {
    testing::RandomGrammarShape shape;
    shape.nonterminals = 3;
    shape.max_rhs = 2;
    shape.unary = false;
    auto spec = testing::random_spec(seed, shape);
    if (!validate(spec).empty()) continue;
    auto built = Grammar::build(spec);
    ASSERT_TRUE(built.has_value());
    const Grammar& g = *built;
    SampleOptions options;
    options.max_depth = 200;
    const std::size_t n = 10000;
    auto samples = sample(g, n, 2000 + seed, options);
    if (!samples) continue;  // a rare very deep derivation: not this test's subject
    std::map<std::vector<SymbolId>, double> count;
    for (const auto& s : *samples) count[s.terminals] += 1;
    Parser parser(g);
    double chi2 = 0, covered = 0, tail_count = n;
    int bins = 0;
    for (const auto& [w, c] : count) {
      auto r = parser.parse(w);
      ASSERT_TRUE(r.has_value());
      const double expected = r->probability * n;
      if (expected < 20) continue;
      chi2 += (c - expected) * (c - expected) / expected;
      covered += r->probability;
      tail_count -= c;
      ++bins;
    }
    if (bins < 3) continue;
    const double tail_expected = (1 - covered) * n;
    if (tail_expected > 5) {
      chi2 += (tail_count - tail_expected) * (tail_count - tail_expected) / tail_expected;
      ++bins;
    }
    EXPECT_LT(chi2, chi_square_critical(bins - 1)) << "seed " << seed << " bins " << bins << "\n"
                                                   << print_notation(spec);
    ++tested;
  }
  EXPECT_GE(tested, 5);
}

TEST(Sampler, ReproducibleAndIndependentOfN) {
  const Grammar g = make_grammar(testing::kPaperGrammar4);
  auto a = sample(g, 50, 7);
  auto b = sample(g, 50, 7);
  auto c = sample(g, 10, 7);
  auto d = sample(g, 50, 8);
  ASSERT_TRUE(a && b && c && d);
  bool differs = false;
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ((*a)[i].terminals, (*b)[i].terminals);
    if (i < 10) {
      EXPECT_EQ((*a)[i].terminals, (*c)[i].terminals);
    }
    differs = differs || (*a)[i].terminals != (*d)[i].terminals;
  }
  EXPECT_TRUE(differs);
  // Pinned: the generator and the draws are ours, so these are the same on every machine.
  std::vector<std::string> first;
  for (auto t : (*a)[0].terminals) first.push_back(g.symbol_name(t));
  // One uniform draw per expanded nonterminal, leftmost first: START, MOVE, TO, LEFT or RIGHT.
  Random r = Random::stream(7, 0);
  (void)r.uniform();
  const double u_move = r.uniform(), u_to = r.uniform();
  std::vector<std::string> expected{u_move < 0.4 ? "pick_near" : "pick_far", "close",
                                    u_to < 0.47 ? "place_left" : "place_right", "open", "home"};
  EXPECT_EQ(first, expected);
}

TEST(Sampler, TreesDeriveTheirSentenceWithTheReportedProbability) {
  const Grammar g = make_grammar(testing::kPaperGrammar4);
  auto samples = sample(g, 200, 3);
  ASSERT_TRUE(samples.has_value());
  for (const auto& s : *samples) {
    EXPECT_EQ(s.tree.leaves(), s.terminals);
    double product = 1;
    for (const auto& node : s.tree.nodes) {
      if (!node.rule) continue;
      product *= node.p;
      const Rule& rule = g.rule(*node.rule);
      ASSERT_EQ(rule.rhs.size(), node.children.size());
      for (std::size_t k = 0; k < rule.rhs.size(); ++k)
        EXPECT_EQ(s.tree.nodes[node.children[k]].symbol, rule.rhs[k]);
    }
    EXPECT_NEAR(product, s.probability, 1e-15);
    auto parsed = parse(g, s.terminals);
    ASSERT_TRUE(parsed.has_value());
    EXPECT_NEAR(parsed->probability, s.probability, 1e-15);  // grammar (4) is unambiguous
  }
}

TEST(Sampler, DepthBoundEndsInAClearError) {
  // Supercritical: most derivations never end.
  const Grammar g = make_grammar("S -> S S (0.9) | a (0.1)\n");
  SampleOptions options;
  options.max_depth = 30;
  auto samples = sample(g, 20, 1, options);
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().code, ErrorCode::budget_exhausted);
  EXPECT_NE(samples.error().message.find("deeper than max_depth = 30"), std::string::npos)
      << samples.error().message;
  // A wide tree is stopped by the node bound.
  options.max_depth = 10'000;
  options.max_nodes = 5000;
  auto wide = sample(g, 20, 1, options);
  ASSERT_FALSE(wide.has_value());
  EXPECT_EQ(wide.error().code, ErrorCode::budget_exhausted);
}

// n and max_depth have one check, check_sample: the ends of each range are accepted, one beyond is a
// problem at the member's pointer, and sample() refuses with exactly those problems.
TEST(Sampler, RangesOfNAndDepth) {
  const Grammar g = make_grammar(testing::kPaperGrammar2);
  SampleOptions options;
  for (std::size_t depth : {std::size_t{1}, limits::kMaxSampleDepth}) {
    options.max_depth = depth;
    EXPECT_TRUE(check_sample(1, options).empty());
    EXPECT_TRUE(check_sample(limits::kMaxSamples, options).empty());
  }
  const std::string n_range = "must be between 1 and " + std::to_string(limits::kMaxSamples);
  const std::string depth_range = "must be between 1 and " + std::to_string(limits::kMaxSampleDepth);
  for (std::size_t n : {std::size_t{0}, limits::kMaxSamples + 1}) {
    const auto problems = check_sample(n, {});
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].where, "/n");
    EXPECT_EQ(problems[0].message, n_range);
    auto refused = sample(g, n, 1);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::invalid_input);
    EXPECT_EQ(refused.error().message, "n " + n_range);
    ASSERT_EQ(refused.error().problems.size(), 1u);
    EXPECT_EQ(refused.error().problems[0].where, "/n");
  }
  for (std::size_t depth : {std::size_t{0}, limits::kMaxSampleDepth + 1}) {
    options.max_depth = depth;
    auto refused = sample(g, limits::kMaxSamples + 1, 1, options);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().message, "n " + n_range + "; max_depth " + depth_range);
    ASSERT_EQ(refused.error().problems.size(), 2u);
    EXPECT_EQ(refused.error().problems[1].where, "/max_depth");
    EXPECT_EQ(refused.error().problems[1].message, depth_range);
  }
}

TEST(Sampler, SeveralStartSymbolsAreDrawnUniformly) {
  const Grammar g = make_grammar("@start A B\nA -> x (1.0)\nB -> y (1.0)\n");
  auto samples = sample(g, 10000, 5);
  ASSERT_TRUE(samples.has_value());
  double x = 0;
  for (const auto& s : *samples) {
    x += g.symbol_name(s.terminals[0]) == "x";
    EXPECT_NEAR(s.probability, 0.5, 1e-15);
  }
  const double chi2 = 2 * (x - 5000) * (x - 5000) / 5000;
  EXPECT_LT(chi2, chi_square_critical(1));
}

}  // namespace
}  // namespace mpseq::derivation
