#pragma once
// Rule probabilities as a learned grammar writes them: four decimals per rule, which the text
// notation prints exactly and whose sum the validator checks (grammar::kProbabilityTolerance).
#include <vector>

namespace mpseq::induction {

// The probabilities of one nonterminal's rules rounded to four decimals, none below 1e-4 (a rule
// the data supports stays possible), the largest absorbing the rounding so that they sum to 1.
// A single rule gets exactly 1. Assumes at most 10 000 rules, each p >= 0 and Σ p = 1.
std::vector<double> rounded(const std::vector<double>& p);

}  // namespace mpseq::induction
