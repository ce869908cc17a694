#include "engine/induction/score.hpp"

#include <cmath>

namespace mpseq::induction {

namespace {

double log_poisson(double k, double lambda) {
  return k * std::log(lambda) - lambda - std::lgamma(k + 1.0);
}

double log_dirichlet(const CandidateGrammar& grammar, const std::vector<double>& probability, double alpha) {
  const auto offsets = rule_offsets(grammar);
  double sum = 0.0;
  for (std::size_t a = 0; a < grammar.rules.size(); ++a) {
    const auto k = static_cast<double>(grammar.rules[a].size());
    if (k < 2) continue;
    sum += std::lgamma(k * alpha) - k * std::lgamma(alpha);
    if (alpha != 1.0)
      for (std::size_t r = offsets[a]; r < offsets[a + 1]; ++r)
        sum += (alpha - 1.0) * std::log(std::max(probability[r], 1e-300));
  }
  return sum;
}

}  // namespace

double description_length(const CandidateGrammar& grammar, const ScoreOptions& options) {
  const double log_v = std::log(static_cast<double>(grammar.terminal_count + grammar.rules.size()));
  double dl = 0.0;
  for (const auto& alternatives : grammar.rules)
    for (const auto& rule : alternatives) {
      const auto length = static_cast<double>(rule.rhs.size());
      dl += -log_poisson(length, options.poisson_mean) + length * log_v;
    }
  return dl;
}

std::vector<double> probabilities_from_counts(const CandidateGrammar& grammar, double alpha) {
  std::vector<double> p;
  p.reserve(grammar.rule_count());
  const double extra = alpha > 1.0 ? alpha - 1.0 : 0.0;
  for (const auto& alternatives : grammar.rules) {
    double total = 0.0;
    for (const auto& rule : alternatives) total += rule.count + extra;
    for (const auto& rule : alternatives)
      p.push_back(total > 0.0 ? (rule.count + extra) / total
                              : 1.0 / static_cast<double>(alternatives.size()));
  }
  return p;
}

double count_score(const CandidateGrammar& grammar, const ScoreOptions& options) {
  const auto p = probabilities_from_counts(grammar, options.dirichlet_alpha);
  double ll = 0.0;
  std::size_t r = 0;
  for (const auto& alternatives : grammar.rules)
    for (const auto& rule : alternatives) {
      if (rule.count > 0.0) ll += rule.count * std::log(std::max(p[r], 1e-300));
      ++r;
    }
  return options.likelihood_weight * ll - options.prior_weight * description_length(grammar, options) +
         options.dirichlet_weight * log_dirichlet(grammar, p, options.dirichlet_alpha);
}

ScoredGrammar score_with_em(CandidateGrammar grammar, const std::vector<WeightedSentence>& sentences,
                            std::size_t max_sentence, const ScoreOptions& options, ChartScratch& scratch,
                            std::uint64_t* work) {
  ScoredGrammar out;
  auto probability = probabilities_from_counts(grammar, options.dirichlet_alpha);
  ExpectedCounts counts;
  for (std::size_t iteration = 0;; ++iteration) {
    const bool last = iteration >= options.em_iterations;
    const auto chart = compile_chart(grammar, probability, max_sentence);
    counts = expected_counts(chart, sentences, scratch, !last);
    if (work) *work += counts.work;
    if (counts.unparsed > 0 || last) break;
    // M step: the expected counts become the rules' counts; rules no derivation uses go.
    std::size_t r = 0;
    bool pruned = false;
    for (auto& alternatives : grammar.rules) {
      for (auto& rule : alternatives) rule.count = counts.rule[r++];
      const auto before = alternatives.size();
      std::erase_if(alternatives,
                    [&](const CandidateRule& rule) { return rule.count < options.prune_below; });
      pruned = pruned || alternatives.size() != before;
    }
    if (pruned) canonicalize(grammar);
    probability = probabilities_from_counts(grammar, options.dirichlet_alpha);
  }
  out.score.log_likelihood = counts.unparsed > 0 ? -INFINITY : counts.log_likelihood;
  out.score.description_length = description_length(grammar, options);
  out.score.log_dirichlet = log_dirichlet(grammar, probability, options.dirichlet_alpha);
  out.score.total = counts.unparsed > 0 ? -INFINITY
                                        : options.likelihood_weight * out.score.log_likelihood -
                                              options.prior_weight * out.score.description_length +
                                              options.dirichlet_weight * out.score.log_dirichlet;
  out.grammar = std::move(grammar);
  out.probability = std::move(probability);
  return out;
}

}  // namespace mpseq::induction
