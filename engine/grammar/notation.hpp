#pragma once
// The text notation: the paper's rule lines verbatim, plus three directives.
//
//   # a comment runs from '#' to the end of the line
//   @name tictactoe
//   @start START                         one or more start symbols (default: START when it has
//                                        rules, else the first rule's left-hand side)
//   START -> MOVE (1.00)
//   MOVE -> pick_near TO (0.40) | pick_far TO (0.60)      ('→' works as well as '->')
//   TO -> LEFT home (0.47)
//       | RIGHT home (0.53)              a line starting with '|' continues the line above
//   @terminal pick_far primitive=pick_far keywords=stone
//   @terminal place_left keywords=field          primitive defaults to the terminal's own name
//
// A nonterminal may have several rule lines; its alternatives are all its rules, in the order
// written. Every alternative ends with its probability in parentheses. Symbols, primitives and
// keywords are names (names.hpp). Limits (limits.hpp): 8 MiB, 64 KiB a line, 65 536 symbols,
// 100 000 rules, 1 024 symbols on a right-hand side, 128 bytes a name; the input must be UTF-8.
#include <string>
#include <string_view>

#include "engine/core/expected.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::grammar {

// Reads the notation; fails with every syntax problem at its line:column. The result still needs
// validation (probabilities, reachability…): Grammar::build / validate do that.
Expected<GrammarSpec> parse_notation(std::string_view text);

// The canonical text of a spec: parse_notation(print_notation(s)) == s, and printing that again
// gives the same text. Directives first, then the rules (consecutive rules of one nonterminal on
// one line, or one alternative a line when that line would exceed 100 characters), then
// the terminal attributes.
std::string print_notation(const GrammarSpec& spec);

// A probability as the canonical text writes it: the shortest decimal that reads back to the same
// double, with at least two decimals in fixed notation (0.40, 1.00, 0.125, 1e-07).
std::string format_probability(double p);

}  // namespace mpseq::grammar
