#include "engine/derivation/weighted_draw.hpp"

#include <algorithm>

namespace mpseq::derivation {

double total_weight(const grammar::Grammar& grammar, std::span<const grammar::RuleId> rules) {
  double total = 0.0;
  for (grammar::RuleId r : rules) total += std::max(0.0, grammar.rule(r).p);
  return total;
}

std::size_t weighted_pick(const grammar::Grammar& grammar, std::span<const grammar::RuleId> rules, double u) {
  const double target = u * total_weight(grammar, rules);
  double cumulative = 0.0;
  std::size_t last = 0;
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const double p = grammar.rule(rules[i]).p;
    if (!(p > 0.0)) continue;
    last = i;
    cumulative += p;
    if (target < cumulative) return i;
  }
  return last;
}

}  // namespace mpseq::derivation
