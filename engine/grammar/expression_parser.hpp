#pragma once
// Reads an expression of user-defined attributes (docs/attributes.md) from its text: recursive
// descent within the limits of expression.hpp.
#include <optional>
#include <string_view>

#include "engine/grammar/expression.hpp"

namespace mpseq::grammar {

// Parses; a syntax error or a limit is an ExpressionProblem at its offset.
struct ParsedExpression {
  std::optional<Expression> expression;
  ExpressionProblem problem;  // when !expression
};
ParsedExpression parse_expression(std::string_view text);

}  // namespace mpseq::grammar
