#pragma once
// The score the search maximises: the log posterior of a grammar given the demonstrations, up to
// a constant,
//
//   score(G) = w_L · log P(D | G, θ) − w_P · DL(G) + w_D · Σ_A log Dir(θ_A; α)
//
//   log P(D | G, θ)  Σ_d count_d · log inside(d): every derivation counted, as the parser does
//   DL(G)            Σ_rules [ −log Poisson(|rhs|; λ) + |rhs| · log |V| ]: the rule's length drawn
//                    from a Poisson, each symbol chosen among the |V| terminals and nonterminals
//   Dir(θ_A; α)      a symmetric Dirichlet on the rule probabilities of each nonterminal with
//                    several rules
//
// θ is re-estimated for every grammar scored: EM from the counts the operators carried along,
// `em_iterations` steps of inside–outside (MAP under the Dirichlet when α > 1, else maximum
// likelihood). The cheap score is the same formula with the carried counts as they are (one
// derivation per demonstration, as Bayesian model merging's Viterbi approximation): the search
// ranks candidates with it before it pays for EM.
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/induction/candidate_grammar.hpp"
#include "engine/induction/inside_outside.hpp"

namespace mpseq::induction {

struct ScoreOptions {
  double likelihood_weight = 1.0;  // w_L
  double prior_weight = 1.0;       // w_P, the description length's weight
  double dirichlet_weight = 1.0;   // w_D
  double dirichlet_alpha = 1.0;    // α
  double poisson_mean = 3.0;       // λ, the expected right-hand side length
  std::size_t em_iterations = 3;
  double prune_below = 1e-9;  // rules whose expected count falls below this are removed
};

struct Score {
  double total = -INFINITY;
  double log_likelihood = -INFINITY;
  double description_length = 0.0;
  double log_dirichlet = 0.0;
};

struct ScoredGrammar {
  CandidateGrammar grammar;         // counts refreshed by EM, unused rules pruned
  std::vector<double> probability;  // per flat rule (rule_offsets order)
  Score score;
};

// DL(G) in nats.
double description_length(const CandidateGrammar& grammar, const ScoreOptions& options);

// Probabilities from counts: MAP under Dirichlet(α) when α > 1, else relative frequencies.
std::vector<double> probabilities_from_counts(const CandidateGrammar& grammar, double alpha);

// The cheap score from the carried counts.
double count_score(const CandidateGrammar& grammar, const ScoreOptions& options);

// EM from the carried counts, then the score. `work` accumulates chart work.
ScoredGrammar score_with_em(CandidateGrammar grammar, const std::vector<WeightedSentence>& sentences,
                            std::size_t max_sentence, const ScoreOptions& options, ChartScratch& scratch,
                            std::uint64_t* work = nullptr);

}  // namespace mpseq::induction
