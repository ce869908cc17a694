#pragma once
// The expression language of user-defined attributes (docs/attributes.md): integer, real and boolean
// values; + - * / %, comparisons, and/or/not, min/max/abs/if, literals and attribute references
// such as A2.depth or $1.n. No loops, no calls out, no I/O: an expression is a tree of at most
// limits::kMaxExpressionNodes nodes evaluated once, so its time is bounded by its size. Integer arithmetic is
// checked (overflow and division by zero are errors, never undefined behaviour); real results must
// be finite.
//
// This file holds the expression tree; expression_parser.hpp reads it from text, type_check.hpp types
// it, constant_folding.hpp refuses constant parts that always fail, expression_evaluator.hpp runs it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grammar/limits.hpp"
#include "engine/grammar/value.hpp"

namespace mpseq::grammar {

// An attribute reference: `occurrence.attribute`, split at the last '.'.
struct Reference {
  std::string occurrence;  // "A", "A2", "$0"
  std::string attribute;   // "depth"
  std::size_t offset = 0;  // in the expression text
  std::size_t length = 0;
};

struct ExpressionNode {
  enum class Op : std::uint8_t {
    literal,
    reference,
    negate,
    logical_not,
    add,
    subtract,
    multiply,
    divide,
    remainder,
    less,
    less_equal,
    greater,
    greater_equal,
    equal,
    not_equal,
    logical_and,
    logical_or,
    min,
    max,
    abs,
    if_then_else,
  };
  Op op = Op::literal;
  Value literal;                        // literal
  std::uint32_t reference = 0;          // reference: index into Expression::references
  std::vector<std::uint32_t> args;      // operands, left to right
  std::size_t offset = 0;               // where the operator (or the operand) is in the text
  std::size_t start = 0;                // where the whole subexpression starts
  ValueType type = ValueType::integer;  // set by type_check
};

struct Expression {
  std::vector<ExpressionNode> nodes;
  std::uint32_t root = 0;
  std::vector<Reference> references;  // in the order they appear
};

// A problem within an expression's text, at a byte offset (expressions are ASCII).
struct ExpressionProblem {
  std::size_t offset = 0;
  std::string message;
};

// The operator as the notation spells it ("+", "and", "min"); "?" for literals and references.
const char* operator_text(ExpressionNode::Op op);

}  // namespace mpseq::grammar
