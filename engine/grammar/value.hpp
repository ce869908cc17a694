#pragma once
// The values of user-defined attributes (docs/attributes.md): integer, real and boolean, their type
// names and their text as the notation writes and reads it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mpseq::grammar {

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

}  // namespace mpseq::grammar
