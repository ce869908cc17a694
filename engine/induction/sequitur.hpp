#pragma once
// SEQUITUR (Nevill-Manning & Witten, "Identifying hierarchical structure in sequences: a
// linear-time algorithm", JAIR 7, 1997) as a third baseline for grammar induction (issue 17). It
// reads a sequence left to right and keeps two properties of its grammar after every symbol:
//
//   digram uniqueness  no pair of adjacent symbols occurs twice (without overlapping) anywhere in
//                      the grammar: a repeated pair becomes a rule, or the rule it already is
//   rule utility       every rule is used at least twice: a rule used once is written out again
//
// The demonstrations form one sequence, each followed by a separator symbol of its own (d1 $1 d2
// $2 …). A separator occurs once, so no repeated digram and hence no rule contains one; the
// top-level sequence is cut at the separators into one body per demonstration, and the rules are
// shared by all of them. (This is the same as running SEQUITUR per demonstration over shared rules
// with digram uniqueness checked across the other demonstrations' bodies too.)
//
// SEQUITUR reads each distinct demonstration once (a demonstration repeated verbatim would only become
// one more rule); its count goes into the probability instead.
//
// As a PCFG: START -> body(d) for each distinct demonstration d, with d's relative frequency, and
// each SEQUITUR rule a nonterminal R1, R2… with its one alternative (p = 1). The language is exactly
// the demonstrations: SEQUITUR compresses, it does not generalise.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grammar/grammar.hpp"
#include "engine/induction/candidate_grammar.hpp"
#include "engine/induction/sequence_corpus.hpp"

namespace mpseq::induction {

// SEQUITUR's grammar over terminals 0, 1, … (Symbol >= 0) and rules (nonterminal_symbol(k) is
// rules[k]), numbered in the order a breadth-first walk from the sequences meets them.
struct SequiturGrammar {
  std::vector<std::vector<Symbol>> sequences;  // the top-level body of each input sequence
  std::vector<std::vector<Symbol>> rules;
};

// Runs SEQUITUR over the sequences (each non-empty, terminals >= 0), one after another.
SequiturGrammar sequitur_grammar(const std::vector<std::vector<Symbol>>& sequences);

// The PCFG above from the distinct demonstrations of the corpus (in order of first appearance, their
// counts added). Validates without findings and keeps the declared terminal attributes.
// Precondition: check_corpus(corpus) succeeds.
grammar::GrammarSpec sequitur(const SequenceCorpus& corpus, const std::string& name = "sequitur");

}  // namespace mpseq::induction
