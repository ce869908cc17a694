#pragma once
// Rule probabilities as a learned grammar writes them: four decimals per rule (more for a
// nonterminal with over 100 rules), which the text notation prints exactly and whose sum the
// validator checks (grammar::kProbabilityTolerance).
#include <vector>

namespace mpseq::induction {

// The probabilities of one nonterminal's rules as whole units of 10^-d, d = 4 or as many more as
// give every rule at least one unit with 100 units per rule to spare; the units are handed out by
// largest remainder, so they sum to exactly 10^d, and none is zero (a rule the data supports stays
// possible). A single rule gets exactly 1. p >= 0; they are normalised first.
std::vector<double> rounded(const std::vector<double>& p);

}  // namespace mpseq::induction
