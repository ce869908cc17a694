#include "engine/induction/sequence_corpus.hpp"

#include <set>

#include "engine/grammar/limits.hpp"
#include "engine/grammar/names.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/text_source.hpp"
#include "engine/induction/limits.hpp"

namespace mpseq::induction {

namespace {

void add(std::vector<Problem>& problems, std::string where, std::string message) {
  if (problems.size() < grammar::limits::kMaxProblems)
    problems.push_back({std::move(where), std::move(message)});
}

Error problems_error(std::vector<Problem> problems) {
  const auto& first = problems.front();
  std::string message = (first.where.empty() ? "" : first.where + ": ") + first.message;
  if (problems.size() > 1) message += " (and " + std::to_string(problems.size() - 1) + " more problems)";
  return Error::invalid(std::move(message), std::move(problems));
}

// The problem as the corpus's error, the place leading the sentence.
Error limit_error(const std::string& where, std::string message) {
  return Error{ErrorCode::limit_exceeded,
               (where.empty() ? "" : where + ": ") + message,
               {Problem{where, std::move(message)}}};
}

}  // namespace

Expected<void> check_demonstration_count(std::size_t count, const std::string& where) {
  if (count <= limits::kMaxSequences) return {};
  return limit_error(where, "more than " + std::to_string(limits::kMaxSequences) + " demonstrations");
}

Expected<void> check_demonstration_length(std::size_t length, const std::string& where) {
  if (length <= limits::kMaxSequenceSymbols) return {};
  return limit_error(where, "a demonstration of " + std::to_string(length) + " terminals; at most " +
                                std::to_string(limits::kMaxSequenceSymbols) + " are learned from");
}

std::string count_defect(std::uint64_t count) {
  if (count >= 1 && count <= limits::kMaxCount) return {};
  return "must be an integer from 1 to " + std::to_string(limits::kMaxCount);
}

Expected<void> check_corpus(const SequenceCorpus& corpus) {
  std::vector<Problem> problems;
  if (corpus.sequences.empty()) {
    add(problems, "", "no demonstrations: give at least one sequence of terminals");
    return problems_error(std::move(problems));
  }
  if (auto count = check_demonstration_count(corpus.sequences.size(), ""); !count) return count.error();
  std::size_t total = 0;
  std::set<std::string_view> terminals;
  std::set<std::vector<std::string>> distinct;
  for (const auto& s : corpus.sequences) {
    if (s.terminals.empty()) add(problems, s.where, "an empty demonstration: give at least one terminal");
    if (auto length = check_demonstration_length(s.terminals.size(), s.where); !length) return length.error();
    if (auto defect = count_defect(s.count); !defect.empty()) add(problems, s.where, "count " + defect);
    total += s.terminals.size();
    for (const auto& t : s.terminals) {
      if (auto defect = grammar::name_defect(t); !defect.empty())
        add(problems, s.where, "terminal '" + t.substr(0, 64) + "' " + std::string(defect));
      else
        terminals.insert(t);
    }
    distinct.insert(s.terminals);
  }
  if (total > limits::kMaxTotalSymbols)
    return Error{ErrorCode::limit_exceeded,
                 "more than " + std::to_string(limits::kMaxTotalSymbols) + " terminals in all",
                 {Problem{"", "at most " + std::to_string(limits::kMaxTotalSymbols) + " terminals in all"}}};
  if (distinct.size() > limits::kMaxDistinctSequences)
    return Error{ErrorCode::limit_exceeded,
                 std::to_string(distinct.size()) + " distinct demonstrations; at most " +
                     std::to_string(limits::kMaxDistinctSequences),
                 {Problem{"", "at most " + std::to_string(limits::kMaxDistinctSequences) +
                                  " distinct demonstrations"}}};
  if (terminals.size() > limits::kMaxTerminals)
    return Error{ErrorCode::limit_exceeded,
                 std::to_string(terminals.size()) + " distinct terminals; at most " +
                     std::to_string(limits::kMaxTerminals),
                 {Problem{"", "at most " + std::to_string(limits::kMaxTerminals) + " distinct terminals"}}};
  if (!problems.empty()) return problems_error(std::move(problems));
  return {};
}

Expected<SequenceCorpus> parse_sequences_text(std::string_view text) {
  auto lines = grammar::split_source(text);
  if (!lines) return lines.take_error();
  SequenceCorpus corpus;
  std::vector<Problem> problems;
  // The @terminal lines go to the notation's own reader at their own line numbers, so its problems
  // point at the right place; every other line is blank to it.
  std::string directives;
  bool any_directive = false;
  for (const auto& line : *lines) {
    std::string_view content = line.text;
    if (auto hash = content.find('#'); hash != std::string_view::npos) content = content.substr(0, hash);
    const auto first = content.find_first_not_of(" \t");
    if (first != std::string_view::npos && content[first] == '@') {
      any_directive = true;
      directives.append(content);
      directives += '\n';
      if (!content.substr(first).starts_with("@terminal"))
        add(problems, lines->location(line, first),
            "only '@terminal' directives belong in a demonstrations file");
      continue;
    }
    directives += '\n';
    if (first == std::string_view::npos) continue;
    DemonstratedSequence sequence;
    sequence.where = std::to_string(line.number);
    if (auto count = check_demonstration_count(corpus.sequences.size() + 1, sequence.where); !count)
      return count.error();
    std::size_t at = first;
    while (at < content.size()) {
      const auto end = std::min(content.find_first_of(" \t", at), content.size());
      std::string_view word = content.substr(at, end - at);
      if (auto defect = grammar::name_defect(word); !defect.empty()) {
        // The text's table names the place in at most two blocks of counting, wherever it lies on
        // the line; only the problems that are reported get one.
        if (problems.size() < grammar::limits::kMaxProblems)
          add(problems, lines->location(line, at),
              "terminal '" + std::string(word.substr(0, 64)) + "' " + std::string(defect));
      } else if (sequence.terminals.size() < limits::kMaxSequenceSymbols + 1)
        sequence.terminals.emplace_back(word);
      at = content.find_first_not_of(" \t", end);
      if (at == std::string_view::npos) break;
    }
    corpus.sequences.push_back(std::move(sequence));
  }
  if (any_directive && problems.empty()) {
    auto spec = grammar::parse_notation(directives);
    if (!spec) return spec.take_error();
    corpus.terminals = spec->terminals;
    corpus.terminal_where = spec->terminal_where;
  }
  if (!problems.empty()) return problems_error(std::move(problems));
  if (auto checked = check_corpus(corpus); !checked) return checked.error();
  return corpus;
}

}  // namespace mpseq::induction
