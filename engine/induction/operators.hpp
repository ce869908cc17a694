#pragma once
// The operators that connect the space of grammars (Stolcke & Omohundro's model merging, with the
// split of Talton et al. and the inverse of chunking), each a pure function from a grammar to a new
// canonical one. Counts follow the demonstrations' derivations through every operator, so a new
// grammar's counts are a valid start for EM.
//
//   chunk(G, s)    a repeated substring s (length >= 2) of right-hand sides becomes a new
//                  nonterminal C -> s, replacing every non-overlapping occurrence, left to right
//   inline(G, C)   the inverse: a nonterminal with one rule is replaced by its right-hand side
//   merge(G, A, B) A and B become one nonterminal with the union of their rules; this is what
//                  generalises (A -> a | b from two demonstrations, recursion from repetitions)
//   split(G, A, m) the inverse: the uses of A selected by m go to a copy of A with all its rules,
//                  its counts divided in proportion; EM then lets the copies' rules diverge
#include <cstdint>
#include <vector>

#include "engine/induction/candidate_grammar.hpp"
#include "engine/induction/sequence_corpus.hpp"

namespace mpseq::induction {

// The least general grammar: the start symbol has one alternative per distinct demonstration
// (counted as often as it was demonstrated), written over preterminals, one per terminal (P_t -> t),
// so that merging preterminals generalises over terminals. `terminals` receives the terminal names
// in order of first appearance, which is their index.
CandidateGrammar least_general_grammar(const SequenceCorpus& corpus, std::vector<std::string>& terminals);

struct ChunkCandidate {
  std::vector<Symbol> symbols;
  std::size_t occurrences = 0;  // non-overlapping, over all right-hand sides
};

// Substrings of length 2 … max_length occurring at least twice, in a deterministic order (by
// occurrences, then longer first, then symbols).
std::vector<ChunkCandidate> chunk_candidates(const CandidateGrammar& grammar, std::size_t max_length);
// Nonterminals other than the start with exactly one rule.
std::vector<std::size_t> inline_candidates(const CandidateGrammar& grammar);
// Nonterminals used at least twice.
std::vector<std::size_t> split_candidates(const CandidateGrammar& grammar);

CandidateGrammar chunk(const CandidateGrammar& grammar, const std::vector<Symbol>& symbols);
CandidateGrammar inline_nonterminal(const CandidateGrammar& grammar, std::size_t nonterminal);
// a != b; the merged nonterminal keeps the smaller index (so the start stays the start).
CandidateGrammar merge(const CandidateGrammar& grammar, std::size_t a, std::size_t b);
// selected[k] says whether the k-th use of `nonterminal` (in rule order, left to right) goes to the
// copy; at least one use must stay and one go.
CandidateGrammar split(const CandidateGrammar& grammar, std::size_t nonterminal,
                       const std::vector<bool>& selected);

}  // namespace mpseq::induction
