#pragma once
// Import of NLTK's PCFG notation (nltk.PCFG.fromstring), in which many grammars already exist:
//
//   %start S                        optional; else the first rule's left-hand side
//   S -> NP VP [1.0]
//   NP -> Det N [0.5] | 'John' [0.5]      terminals quoted ('…' or "…"), nonterminals bare
//
// Terminals become symbols of the same name (they must be valid names, names.hpp); every bare
// symbol must have rules, as it does in NLTK. The same limits as the text notation apply.
#include <string_view>

#include "engine/core/expected.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::grammar {

Expected<GrammarSpec> import_nltk(std::string_view text);

// True when the text uses NLTK's marks (quotes, [p], %start) outside comments: the mpseq
// notation never does, so the two are told apart by content.
bool looks_like_nltk(std::string_view text);

}  // namespace mpseq::grammar
