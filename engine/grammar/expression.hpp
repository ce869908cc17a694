#pragma once
// The expression language of user-defined attributes (docs/attributes.md): integer, real and boolean
// values; + - * / %, comparisons, and/or/not, min/max/abs/if, literals and attribute references
// such as A2.depth or $1.n. No loops, no calls out, no I/O: an expression is a tree of at most
// kMaxExpressionNodes nodes evaluated once, so its time is bounded by its size. Integer arithmetic is
// checked (overflow and division by zero are errors, never undefined behaviour); real results must
// be finite.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"

namespace mpseq::grammar {

inline constexpr std::size_t kMaxExpressionBytes = 1024;
inline constexpr std::size_t kMaxExpressionNodes = 256;
inline constexpr std::size_t kMaxExpressionNesting = 32;  // parentheses and operators within each other

enum class ValueType : std::uint8_t { integer, real, boolean };

// "int", "real", "bool": the names the notation and JSON use.
const char* to_string(ValueType type);
std::optional<ValueType> value_type_named(std::string_view name);

struct Value {
  ValueType type = ValueType::integer;
  std::int64_t i = 0;
  double r = 0.0;
  bool b = false;

  static Value integer(std::int64_t v) { return Value{ValueType::integer, v, 0.0, false}; }
  static Value real(double v) { return Value{ValueType::real, 0, v, false}; }
  static Value boolean(bool v) { return Value{ValueType::boolean, 0, 0.0, v}; }
  double as_real() const { return type == ValueType::integer ? static_cast<double>(i) : r; }
  bool operator==(const Value& o) const;
};

// A value as the notation writes it: 3, -2, 0.5, 1e+30, true. Reals always show a '.' or an
// exponent so they read back as reals.
std::string format_value(const Value& v);

// A literal of the given type ("3", "-2.5", "true"); ints are accepted where a real is wanted.
std::optional<Value> parse_value(std::string_view text, ValueType type);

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

// Parses; a syntax error or a limit is an ExpressionProblem at its offset.
struct ParsedExpression {
  std::optional<Expression> expression;
  ExpressionProblem problem;  // when !expression
};
ParsedExpression parse_expression(std::string_view text);

// Sets every node's type, given each reference's type (nothing, with the reason in `why`, for a
// reference that names no attribute or cannot be read there). Then evaluates the constant parts: one
// that overflows or divides by zero is refused here, before the grammar is ever used. Returns the
// first problem.
using ReferenceTypes = std::function<std::optional<ValueType>(const Reference&, std::string& why)>;
std::optional<ExpressionProblem> type_check(Expression& expression, const ReferenceTypes& types);

// Evaluates a type-checked expression. References read their values through `value_of` (by index
// into Expression::references). Errors (division by zero, overflow, a non-finite real) name the
// operation and its offset.
using ReferenceValues = std::function<Value(std::uint32_t reference)>;
Expected<Value> evaluate(const Expression& expression, const ReferenceValues& value_of);

}  // namespace mpseq::grammar
