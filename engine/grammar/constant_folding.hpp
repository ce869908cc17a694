#pragma once
// Every maximal subtree of an expression without references is evaluated once, at load, so `1 / 0`
// or `9223372036854775807 + 1` is refused before the grammar runs.
#include <optional>

#include "engine/grammar/expression.hpp"

namespace mpseq::grammar {

// The first constant part that always fails (or a division by a constant zero), if any.
std::optional<ExpressionProblem> check_constants(const Expression& expression);

}  // namespace mpseq::grammar
