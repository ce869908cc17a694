#pragma once
// The search's grammar as a person reads it: preterminals and other single-rule helpers that add
// no structure are written out where they are used, nonterminals get names (START, a choice among
// terminals after their common prefix, else N1, N2… in the order the start meets them), and
// probabilities are rounded to four decimals that sum to exactly what the notation accepts.
#include <string>
#include <vector>

#include "engine/grammar/grammar.hpp"
#include "engine/induction/score.hpp"
#include "engine/induction/sequence_corpus.hpp"

namespace mpseq::induction {

grammar::GrammarSpec to_grammar_spec(const ScoredGrammar& scored, const std::vector<std::string>& terminals,
                                     const SequenceCorpus& corpus, const std::string& name);

}  // namespace mpseq::induction
