#pragma once
// Parsing an observed sequence of terminals with the PCFG: the inside probability (the sum over all
// derivations) and the most probable derivation (Viterbi), for every grammar the notation admits —
// unary rules and unary cycles (A -> B, B -> A), ambiguity, long right-hand sides, left recursion.
//
// The chart is Earley's (top-down prediction, so only useful items are built), filled bottom-up by
// span: at each end position j, the constituents ending at j are finished shortest span first.
// Rules have no empty right-hand side, so only unary rules can feed a span into itself; those are
// solved exactly per strongly connected component of the unary graph: inside = (I − U)⁻¹ β₀ and
// Viterbi by Bellman–Ford relaxation. Probabilities are kept as logs, so a 1000-symbol sentence
// whose probability underflows a double still has its exact log.
//
// Several start symbols are equally likely: P(w) = (1/|S|) Σ_S inside(S, w), and the Viterbi
// probability includes that factor.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/grammar/derivation.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/grammar/limits.hpp"

namespace mpseq::grammar {

struct ParseOptions {
  std::size_t max_items = 4'000'000;    // chart items and constituents (~200 MB); beyond, limit_exceeded
  std::size_t max_steps =
      50'000'000;  // item extensions, about a second (the cubic work of ambiguous grammars)
};

struct BestParse {
  double probability = 0.0;  // of the Viterbi derivation
  double log_probability = 0.0;
  Derivation tree;  // its leaves are the input
};

struct ParseResult {
  double probability = 0.0;            // inside probability of the whole sequence
  double log_probability = -INFINITY;  // -inf when the sequence is outside the language
  std::optional<BestParse> best;       // none when outside the language
  std::size_t chart_items = 0;         // work done, for benchmarks and limits
};

// Refuses a sequence of more than limits::kMaxSequenceLength terminals (limit_exceeded, at
// "/sequence"): the only place the length is checked. to_sequence and Parser::parse call it, and a
// reader calls it with the length before it reads the elements.
Expected<void> check_sequence_length(std::size_t length);

// The sequence as symbols (check_sequence_length first); every unknown name or nonterminal is a
// problem at "/sequence/<i>".
Expected<std::vector<SymbolId>> to_sequence(const Grammar& grammar, std::span<const std::string> names);

// A parser for one grammar: the tables it builds once (rule indexes, unary closure) are shared by
// every parse. Holds a reference: the grammar must outlive it. parse() is const and thread-safe.
class Parser {
 public:
  explicit Parser(const Grammar& grammar);
  Expected<ParseResult> parse(std::span<const SymbolId> sequence, const ParseOptions& options = {}) const;

  struct Tables;

 private:
  const Grammar* grammar_;
  std::shared_ptr<const Tables> tables_;
};

// Builds the tables and parses once.
Expected<ParseResult> parse(const Grammar& grammar, std::span<const SymbolId> sequence,
                            const ParseOptions& options = {});

}  // namespace mpseq::grammar
