#pragma once
// The types of an expression's nodes, checked before a grammar is used.
#include <functional>
#include <optional>
#include <string>

#include "engine/grammar/expression.hpp"

namespace mpseq::grammar {

// Sets every node's type, given each reference's type (nothing, with the reason in `why`, for a
// reference that names no attribute or cannot be read there). Then evaluates the constant parts: one
// that overflows or divides by zero is refused here, before the grammar is ever used. Returns the
// first problem.
using ReferenceTypes = std::function<std::optional<ValueType>(const Reference&, std::string& why)>;
std::optional<ExpressionProblem> type_check(Expression& expression, const ReferenceTypes& types);

}  // namespace mpseq::grammar
