#pragma once
// What grammar induction learns from: demonstrated sequences of terminals (each with how often it
// was demonstrated) and the attributes the user declares for terminals (primitive, keywords), which
// the learned grammar keeps so that it sequences with targets at once.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::induction {

struct DemonstratedSequence {
  std::vector<std::string> terminals;
  std::uint64_t count = 1;
  std::string where;  // "3" (a line of the text form) or "/sequences/2" (JSON), for problems
};

struct SequenceCorpus {
  std::vector<DemonstratedSequence> sequences;
  std::map<std::string, grammar::TerminalAttributes> terminals;  // declared attributes only
  std::map<std::string, std::string> terminal_where;
};

// The limits a reader checks before it reads what they bound, each the only check of its limit
// (check_corpus and both readers call them): more than limits::kMaxSequences demonstrations, or a
// demonstration of more than limits::kMaxSequenceSymbols terminals, is limit_exceeded at `where`.
Expected<void> check_demonstration_count(std::size_t count, const std::string& where);
Expected<void> check_demonstration_length(std::size_t length, const std::string& where);

// What is wrong with a demonstration's count (it must be from 1 to limits::kMaxCount), or empty.
std::string count_defect(std::uint64_t count);

// Checks what every reader must: at least one demonstration, no empty one, valid terminal names,
// counts of at least 1, and the limits of limits.hpp. Every problem at its place.
Expected<void> check_corpus(const SequenceCorpus& corpus);

// The text form: one demonstration a line, terminals separated by blanks, '#' starts a comment,
// blank lines are skipped, and `@terminal NAME primitive=P keywords=K,…` lines as in the grammar
// notation declare terminal attributes. Problems name the line ("3:7").
Expected<SequenceCorpus> parse_sequences_text(std::string_view text);

}  // namespace mpseq::induction
