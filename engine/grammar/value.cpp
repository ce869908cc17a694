#include "engine/grammar/value.hpp"

#include <charconv>
#include <cmath>

namespace mpseq::grammar {

const char* to_string(ValueType type) {
  switch (type) {
    case ValueType::integer:
      return "int";
    case ValueType::real:
      return "real";
    case ValueType::boolean:
      return "bool";
  }
  return "int";
}

std::optional<ValueType> value_type_named(std::string_view name) {
  if (name == "int") return ValueType::integer;
  if (name == "real") return ValueType::real;
  if (name == "bool") return ValueType::boolean;
  return std::nullopt;
}

bool Value::operator==(const Value& o) const {
  if (type != o.type) return false;
  switch (type) {
    case ValueType::integer:
      return i == o.i;
    case ValueType::real:
      return r == o.r || (std::isnan(r) && std::isnan(o.r));
    case ValueType::boolean:
      return b == o.b;
  }
  return false;
}

std::string format_value(const Value& v) {
  switch (v.type) {
    case ValueType::integer:
      return std::to_string(v.i);
    case ValueType::boolean:
      return v.b ? "true" : "false";
    case ValueType::real: {
      char buffer[64];
      auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v.r);
      std::string s = ec == std::errc() ? std::string(buffer, end) : "nan";
      if (s.find_first_of(".en") == std::string::npos) s += ".0";
      return s;
    }
  }
  return "";
}

std::optional<Value> parse_value(std::string_view text, ValueType type) {
  if (text.empty()) return std::nullopt;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  switch (type) {
    case ValueType::boolean:
      if (text == "true") return Value::boolean(true);
      if (text == "false") return Value::boolean(false);
      return std::nullopt;
    case ValueType::integer: {
      std::int64_t v = 0;
      auto [end, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || end != last) return std::nullopt;
      return Value::integer(v);
    }
    case ValueType::real: {
      // Digits only (no "inf", "nan" or hex), as a real literal in an expression.
      for (char c : text)
        if (!((c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+'))
          return std::nullopt;
      if (text.front() == '+') return std::nullopt;
      double v = 0;
      auto [end, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || end != last || !std::isfinite(v)) return std::nullopt;
      return Value::real(v);
    }
  }
  return std::nullopt;
}

}  // namespace mpseq::grammar
