#pragma once
// The grammar the induction search works on: terminals by index, nonterminals by index (0 is the
// start symbol), and each rule with its expected count in the demonstrations — the sufficient
// statistic the operators carry along and EM refines. Values, cheap to copy: the search keeps many.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mpseq::induction {

// >= 0: a terminal's index; < 0: nonterminal -(n + 1).
using Symbol = std::int32_t;
inline bool is_nonterminal(Symbol s) {
  return s < 0;
}
inline Symbol nonterminal_symbol(std::size_t n) {
  return -static_cast<Symbol>(n) - 1;
}
inline std::size_t nonterminal_index(Symbol s) {
  return static_cast<std::size_t>(-(s + 1));
}

struct CandidateRule {
  std::vector<Symbol> rhs;
  double count = 0.0;  // expected uses of the rule over all demonstrations (their counts included)
  bool operator==(const CandidateRule& o) const { return rhs == o.rhs; }
};

struct CandidateGrammar {
  std::size_t terminal_count = 0;
  std::vector<std::vector<CandidateRule>> rules;  // rules[n]: the alternatives of nonterminal n

  std::size_t nonterminal_count() const { return rules.size(); }
  std::size_t rule_count() const;
  // Σ |rhs| over all rules.
  std::size_t size() const;
  bool operator==(const CandidateGrammar& o) const { return rules == o.rules; }
};

// The canonical form every operator leaves behind: identical alternatives joined (counts added),
// self-rules A -> A dropped, nonterminals without rules or unreachable from the start removed, and
// the rest numbered in the order a breadth-first walk from the start meets them, with each one's
// alternatives sorted. Two grammars that differ only in naming and rule order become equal.
void canonicalize(CandidateGrammar& grammar);

// A 64-bit hash of the canonical form, for the search's set of grammars already seen.
std::uint64_t fingerprint(const CandidateGrammar& grammar);

// Whether unit rules (A -> B) form a cycle: the chart needs them acyclic, and a grammar with one
// derives some sentences in infinitely many ways.
bool has_unit_cycle(const CandidateGrammar& grammar);

// Occurrences of each nonterminal on right-hand sides (rule-weighted, not count-weighted).
std::vector<std::size_t> uses(const CandidateGrammar& grammar);

// Which terminal can follow which in some sentence of the grammar: adjacent[a * T + b]. Exact for a
// grammar whose nonterminals all derive something (the operators keep that true): a pair is
// adjacent when some right-hand side has X Y next to each other with a among the last terminals
// of X and b among the first of Y.
std::vector<bool> adjacent_terminals(const CandidateGrammar& grammar);

}  // namespace mpseq::induction
