#pragma once
// Errors the engine reports: a code for machines, a sentence for people, and every located problem.
#include <string>
#include <utility>
#include <vector>

namespace mpseq {

// One problem at one place. `where` is "line:column" for the text notation, an RFC 6901 JSON
// pointer for JSON input ("/rules/3/p"), or empty when the problem has no place.
struct Problem {
  std::string where;
  std::string message;
};

enum class ErrorCode {
  invalid_input,    // the caller sent something well-formed but invalid or inconsistent
  malformed,        // the caller sent something that does not parse at all (JSON syntax)
  not_found,        // a named thing does not exist
  limit_exceeded,   // input larger or deeper than the documented limits
  unsolvable,       // a well-formed question without an answer
  budget_exhausted, // a bound (depth, evaluations, deadline) stopped the work
  cancelled,
  unavailable,      // a service the work depends on (the database) is down for now: retry later
  internal,
};

struct Error {
  ErrorCode code = ErrorCode::invalid_input;
  std::string message;
  std::vector<Problem> problems;

  static Error invalid(std::string message, std::vector<Problem> problems = {}) {
    return Error{ErrorCode::invalid_input, std::move(message), std::move(problems)};
  }
  static Error at(std::string where, std::string message) {
    std::string summary = where.empty() ? message : where + ": " + message;
    return Error{ErrorCode::invalid_input, std::move(summary), {Problem{std::move(where), std::move(message)}}};
  }
};

const char* to_string(ErrorCode code);

}  // namespace mpseq
