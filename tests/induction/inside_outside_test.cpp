// The induction's chart against two independent computations: the project's Earley parser for
// the inside probability, and finite differences of log P for the expected rule counts
// (E[r] = p_r · ∂ log P / ∂ p_r).
#include <cmath>

#include "engine/induction/inside_outside.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

// N0 -> N0 N0 | N1 N2 N3 | N1 | a b c   (ambiguous, unit rules, a long right-hand side)
// N1 -> a | N4        N4 -> N2 a
// N2 -> b | c         N3 -> c N0 | c
CandidateGrammar awkward() {
  const Symbol a = 0, b = 1, c = 2;
  const auto n = [](std::size_t k) { return nonterminal_symbol(k); };
  CandidateGrammar g;
  g.terminal_count = 3;
  g.rules = {{{{n(0), n(0)}, 0}, {{n(1), n(2), n(3)}, 0}, {{n(1)}, 0}, {{a, b, c}, 0}},
             {{{a}, 0}, {{n(4)}, 0}},
             {{{b}, 0}, {{c}, 0}},
             {{{c, n(0)}, 0}, {{c}, 0}},
             {{{n(2), a}, 0}}};
  return g;
}

const std::vector<double> kProbability = {0.2, 0.3, 0.4, 0.1, 0.7, 0.3, 0.6, 0.4, 0.25, 0.75, 1.0};
const std::vector<std::string> kTerminals = {"a", "b", "c"};

std::vector<WeightedSentence> sentences_of(const std::vector<std::string>& lines) {
  std::vector<WeightedSentence> out;
  for (const auto& line : lines) {
    WeightedSentence s;
    for (const auto& w : words(line)) s.terminals.push_back(static_cast<Symbol>(w[0] - 'a'));
    s.weight = 1.0 + static_cast<double>(out.size());
    out.push_back(s);
  }
  return out;
}

const std::vector<std::string> kSentences = {
    "a", "a b c", "a a", "b a b c", "a b c a b c", "a c c a", "b a a b c c a b c", "a b c c a b c"};

TEST(InsideOutside, InsideEqualsTheEarleyParsersInsideProbability) {
  const auto g = awkward();
  ASSERT_FALSE(has_unit_cycle(g));
  const auto truth = build(exact_spec(g, kProbability, kTerminals));
  ASSERT_TRUE(truth);
  const auto chart = compile_chart(g, kProbability, 12);
  ChartScratch scratch;
  std::size_t in_language = 0;
  for (const auto& line : kSentences) {
    const auto one = sentences_of({line});
    const auto counts = expected_counts(chart, one, scratch, false);
    const double expected = probability(*truth, words(line));
    if (expected == 0.0) {
      EXPECT_EQ(counts.unparsed, 1u) << line;
      continue;
    }
    ++in_language;
    EXPECT_NEAR(counts.log_likelihood, std::log(expected), 1e-9) << line;
  }
  EXPECT_GE(in_language, 6u);
}

TEST(InsideOutside, ExpectedCountsAreTheDerivativesOfTheLogLikelihood) {
  const auto g = awkward();
  auto sentences = sentences_of(kSentences);
  ChartScratch scratch;
  const auto parsed = [&](const std::vector<double>& p) {
    auto counts = expected_counts(compile_chart(g, p, 12), sentences, scratch, true);
    return counts;
  };
  // Only sentences in the language: drop the others so log P is finite.
  std::vector<WeightedSentence> kept;
  for (const auto& s : sentences)
    if (expected_counts(compile_chart(g, kProbability, 12), {s}, scratch, false).unparsed == 0)
      kept.push_back(s);
  sentences = kept;
  ASSERT_GE(sentences.size(), 6u);
  const auto counts = parsed(kProbability);
  for (std::size_t r = 0; r < kProbability.size(); ++r) {
    const double h = 1e-6;
    auto up = kProbability, down = kProbability;
    up[r] *= std::exp(h);
    down[r] *= std::exp(-h);
    const double derivative = (parsed(up).log_likelihood - parsed(down).log_likelihood) / (2 * h);
    EXPECT_NEAR(counts.rule[r], derivative, 1e-5 * std::max(1.0, std::abs(derivative))) << "rule " << r;
  }
}

TEST(InsideOutside, TheChartOfALongSentenceDoesNotUnderflow) {
  // 200 terminals of probability ~1e-3 each: 1e-600, below a double's range, exact in the chart.
  CandidateGrammar g;
  g.terminal_count = 1;
  g.rules = {{{{0, nonterminal_symbol(0)}, 0}, {{0}, 0}}};
  const std::vector<double> p = {0.001, 0.999};
  WeightedSentence s{std::vector<Symbol>(200, 0), 1.0};
  ChartScratch scratch;
  const auto counts = expected_counts(compile_chart(g, p, 200), {s}, scratch, true);
  EXPECT_EQ(counts.unparsed, 0u);
  EXPECT_NEAR(counts.log_likelihood, 199 * std::log(0.001) + std::log(0.999), 1e-6);
  EXPECT_NEAR(counts.rule[0], 199.0, 1e-9);
  EXPECT_NEAR(counts.rule[1], 1.0, 1e-9);
}

}  // namespace
}  // namespace mpseq::induction::testing
