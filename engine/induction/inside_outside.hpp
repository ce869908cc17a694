#pragma once
// Inside–outside over a candidate grammar: the probability of each demonstration summed over all
// its derivations, and each rule's expected count — the E step of EM. The chart is CYK's over a
// binarised grammar: a rule A -> X1 … Xk becomes a chain of prefix symbols (X1 X2), ((X1 X2) X3), …
// shared between rules with the same prefix, so that a memorised demonstration costs one chain.
// Each symbol stores only spans whose length it can derive (its yield-length bounds), and a span is
// tried only when its first terminal can begin the symbol: the least general grammar's hundreds of
// alternatives cost what their length allows, not the cube of the sentence.
//
// Probabilities are long doubles: 200 terminals with rules of probability 1e-3 stay far above the
// underflow limit (1e-4951).
#include <cstdint>
#include <vector>

#include "engine/induction/candidate_grammar.hpp"

namespace mpseq::induction {

using Real = long double;

// A distinct demonstration and how often it was demonstrated.
struct WeightedSentence {
  std::vector<Symbol> terminals;
  double weight = 1.0;
};

// The compiled chart grammar of one candidate with its rule probabilities; built once per E step.
struct ChartGrammar {
  struct Binary {
    std::uint32_t parent, left, right;
    std::int32_t rule;  // a rule's flat index, or -1 for a prefix symbol (probability 1)
  };
  struct Unit {
    std::uint32_t parent, child;  // child may be a terminal symbol
    std::int32_t rule;
  };
  std::size_t terminal_count = 0;
  std::size_t nonterminal_count = 0;
  std::size_t symbol_count = 0;     // terminals, nonterminals, then prefix symbols
  std::vector<double> probability;  // per flat rule
  std::vector<Binary> binaries;
  std::vector<Unit> units;                            // children before parents
  std::vector<std::uint32_t> min_length, max_length;  // yield-length bounds per symbol
  std::vector<std::vector<std::uint64_t>> first;      // terminals a symbol can begin with (bitset)
  std::size_t max_sentence = 0;
  std::vector<std::vector<std::uint32_t>> binaries_by_length;  // binaries whose parent fits the length
};

// The flat index of rule k of nonterminal a is offset[a] + k.
std::vector<std::size_t> rule_offsets(const CandidateGrammar& grammar);

// Compiles `grammar` with `probability` (per flat rule) for sentences up to `max_sentence` terminals.
// The grammar must have no unit cycle.
ChartGrammar compile_chart(const CandidateGrammar& grammar, const std::vector<double>& probability,
                           std::size_t max_sentence);

// Reused between sentences and calls, so a search does not allocate per sentence.
struct ChartScratch {
  std::vector<Real> inside, outside;
  std::vector<std::size_t> offset;
};

struct ExpectedCounts {
  std::vector<double> rule;     // per flat rule, weighted by the sentences' weights
  double log_likelihood = 0.0;  // Σ weight · log P(sentence)
  std::size_t unparsed = 0;     // sentences of probability 0 (then log_likelihood is -inf)
  std::uint64_t work = 0;       // binary-node evaluations, for budgets and benchmarks
};

// The E step over all sentences. With want_counts false only the inside pass runs.
ExpectedCounts expected_counts(const ChartGrammar& chart, const std::vector<WeightedSentence>& sentences,
                               ChartScratch& scratch, bool want_counts = true);

}  // namespace mpseq::induction
