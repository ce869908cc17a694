#pragma once
// The two learners that bracket grammar induction (issue 17), for comparing what it learns:
//
//   memorise(D)  the least general grammar: START has one alternative per distinct demonstration,
//                its probability the demonstration's relative frequency. Parses exactly the
//                demonstrations (precision 1, recall 0 on anything new).
//   bigram(D)    a first-order Markov chain over terminals written as a right-linear PCFG: the most
//                general of the usual baselines, it accepts every sequence made of demonstrated
//                transitions (a^n b^m for any n, m once a->a, a->b and b->b were seen).
//
// Both return a plain PCFG that validates without findings and keeps the corpus's declared terminal
// attributes, like induce(). Probabilities are rounded as the induction writes them (rounding.hpp).
// Precondition: check_corpus(corpus) succeeds (at least one non-empty demonstration, valid names).
#include <set>
#include <string>

#include "engine/grammar/grammar.hpp"
#include "engine/induction/sequence_corpus.hpp"

namespace mpseq::induction {

// START -> d (count(d) / Σ counts) for each distinct demonstration d, in order of first appearance.
grammar::GrammarSpec memorise(const SequenceCorpus& corpus, const std::string& name = "memorised");

// The chain's state is the terminal just emitted: AT_t derives the rest of a sequence from (and
// including) an occurrence of t. START -> AT_t with P(first = t); AT_t -> t AT_u with P(u | t) and
// AT_t -> t (the end transition) with P(end | t), all maximum-likelihood frequencies over the
// demonstrations weighted by their counts. A sequence is in the language iff its first terminal
// begins, its last ends, and every adjacent pair follows, in some demonstration.
grammar::GrammarSpec bigram(const SequenceCorpus& corpus, const std::string& name = "bigram");

// A name for a new nonterminal: `base` when it is a valid symbol name not in `taken`, else base_2,
// base_3… (`base` shortened to fit the notation's name limit); the name chosen joins `taken`. Used
// by the baselines and sequitur.cpp so that no nonterminal takes a terminal's name.
std::string fresh_name(const std::string& base, std::set<std::string>& taken);

}  // namespace mpseq::induction
