#pragma once
// Sentences of the plain PCFG (no attributes), drawn top-down: each nonterminal picks one of its
// rules with the rule's probability. Reproducible on every machine: sample i of a call with seed s
// draws from Random::stream(s, i) only, so it does not depend on n or on the other samples.
// Several start symbols are equally likely.
//
// With user attributes (grammar/attribute_program.hpp) a sample is the search over derivations
// (derivation/search.hpp) with nothing to do at a terminal: a rule whose entry conditions fail is left
// out of the draw (pruned), and a later failure (an assert on synthesized values, a run-time error,
// the depth bound) backtracks to the most recent rule choice with alternatives left and draws again
// among those, in proportion to their probabilities, as the evaluation's sample mode does. Every draw
// still comes from the sample's own stream, so samples stay reproducible from the seed. A grammar
// whose conditions never fail samples exactly the sentences of its plain PCFG.
#include <cstdint>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/random.hpp"
#include "engine/derivation/limits.hpp"
#include "engine/grammar/derivation.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::derivation {

struct SampleOptions {
  std::size_t max_depth = 64;          // nonterminal levels from the root; deeper is an error
  std::size_t max_nodes = 1'000'000;   // nodes of one tree, so a wide tree cannot exhaust memory
  std::size_t max_attempts = 100'000;  // with user attributes: rule choices tried for one sample
};

struct Sample {
  std::vector<grammar::SymbolId> terminals;
  double probability = 1.0;      // of this derivation: the product of its rules' probabilities
  double log_probability = 0.0;  // the same as a log, exact where the product underflows
  grammar::Derivation tree;
};

// One sentence. Fails with budget_exhausted, naming the bound, when the derivation grows deeper
// than max_depth or larger than max_nodes. With user attributes: unsolvable, with the last reason,
// when no derivation satisfies the conditions; budget_exhausted when the depth bound cut some or
// max_attempts choices were tried.
Expected<Sample> sample_one(const grammar::Grammar& grammar, Random& random,
                            const SampleOptions& options = {});

// Every problem of a call's n (1 to limits::kMaxSamples) and options.max_depth (1 to
// limits::kMaxSampleDepth), at "/n" and "/max_depth": the only place these ranges are checked.
// sample() refuses a call with any; a reader of a request checks what it read with it.
std::vector<Problem> check_sample(std::size_t n, const SampleOptions& options);

// n sentences; sample i uses Random::stream(seed, i). Fails with invalid_input and check_sample's
// problems, or on the first sample that hits a bound.
Expected<std::vector<Sample>> sample(const grammar::Grammar& grammar, std::size_t n, std::uint64_t seed,
                                     const SampleOptions& options = {});

}  // namespace mpseq::derivation
