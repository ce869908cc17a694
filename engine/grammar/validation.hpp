#pragma once
// Validation of a grammar spec (docs/api.md § Grammars): every problem in one pass, each at the place
// the spec came from (line:column for text, a JSON pointer for JSON), in words a person understands.
// The library check is separate: evaluation::check_compatibility(grammar, library).
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::grammar {

// How far a problem goes. Blocking problems make a grammar unusable (Grammar::build refuses it);
// advisory ones (an unreachable nonterminal, attributes on a symbol no rule uses, a duplicated rule)
// leave it usable but are almost always mistakes, so validate() reports them and a grammar is only
// called valid without any.
enum class Severity { blocking, advisory };

struct Finding {
  Problem problem;
  Severity severity = Severity::blocking;
};

inline constexpr double kProbabilityTolerance = 1e-6;

// Every finding, in a stable order: rules as written, then per nonterminal, then start symbols,
// then reachability and productivity.
std::vector<Finding> find_problems(const GrammarSpec& spec);

// All problems (blocking and advisory), as validate reports them.
std::vector<Problem> validate(const GrammarSpec& spec);

// Only the blocking ones.
std::vector<Problem> blocking_problems(const GrammarSpec& spec);

// The sentence that sums up a grammar's problems: "the grammar has a problem: <its message>", or
// "the grammar has N problems". Grammar::build's refusal and the validate operation say it alike.
std::string problems_summary(const std::vector<Problem>& problems);

// The start symbols a spec means: its explicit list, or else START when START has rules, or else the
// first rule's left-hand side (empty when there are no rules).
std::vector<std::string> effective_start(const GrammarSpec& spec);

}  // namespace mpseq::grammar
