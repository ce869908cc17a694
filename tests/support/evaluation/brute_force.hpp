#pragma once
// Independent references for the evaluation: every derivation of a small grammar enumerated
// outright, and scheme (10) re-run straight-line over a given terminal sequence.
#include <cstddef>
#include <vector>

#include "engine/evaluation/request.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::testing {

struct Derivation {
  std::vector<grammar::SymbolId> terminals;
  double probability = 1.0;
};

// Every derivation from the start symbols in which no nonterminal sits deeper than max_depth (the
// start symbol at depth 1), up to `limit` of them.
std::vector<Derivation> enumerate_derivations(const grammar::Grammar& grammar, unsigned max_depth,
                                              std::size_t limit = 200000);

// Whether the terminal sequence satisfies every assert of scheme (10) and the start asserts.
bool feasible(const grammar::Grammar& grammar, const primitives::Library& library,
              const evaluation::Request& request, const std::vector<grammar::SymbolId>& terminals);

}  // namespace mpseq::testing
