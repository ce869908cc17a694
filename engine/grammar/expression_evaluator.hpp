#pragma once
// Runs a type-checked expression on the values of the attributes it reads.
#include <cstdint>
#include <functional>

#include "engine/core/expected.hpp"
#include "engine/grammar/expression.hpp"

namespace mpseq::grammar {

// Evaluates a type-checked expression. References read their values through `value_of` (by index
// into Expression::references). Errors (division by zero, overflow, a non-finite real) name the
// operation and its offset.
using ReferenceValues = std::function<Value(std::uint32_t reference)>;
Expected<Value> evaluate(const Expression& expression, const ReferenceValues& value_of);

// The value of the subexpression at `node` (constant_folding.hpp evaluates the constant parts).
Expected<Value> evaluate_node(const Expression& expression, std::uint32_t node,
                              const ReferenceValues& value_of);

}  // namespace mpseq::grammar
