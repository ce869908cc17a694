#pragma once
// The draw among a nonterminal's rules, shared by every search over derivations: for a uniform u in
// [0, 1), the first rule whose cumulative probability exceeds u times the total, or the last rule with
// weight when rounding leaves u beyond; rules with p <= 0 are never drawn while one with weight is left.
#include <cstddef>
#include <span>

#include "engine/grammar/grammar.hpp"

namespace mpseq::derivation {

// The position of the drawn rule in `rules` (0 when no rule has weight).
std::size_t weighted_pick(const grammar::Grammar& grammar, std::span<const grammar::RuleId> rules, double u);

// The rules' total weight (rules with p <= 0 count nothing).
double total_weight(const grammar::Grammar& grammar, std::span<const grammar::RuleId> rules);

}  // namespace mpseq::derivation
