#include "engine/grammar/expression.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace mpseq::grammar {
namespace {

using Op = ExpressionNode::Op;

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_word_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == '$';
}
bool is_word_char(char c) {
  return is_word_start(c) || is_digit(c) || c == '.';
}

const char* op_text(Op op) {
  switch (op) {
    case Op::negate:
      return "-";
    case Op::logical_not:
      return "not";
    case Op::add:
      return "+";
    case Op::subtract:
      return "-";
    case Op::multiply:
      return "*";
    case Op::divide:
      return "/";
    case Op::remainder:
      return "%";
    case Op::less:
      return "<";
    case Op::less_equal:
      return "<=";
    case Op::greater:
      return ">";
    case Op::greater_equal:
      return ">=";
    case Op::equal:
      return "==";
    case Op::not_equal:
      return "!=";
    case Op::logical_and:
      return "and";
    case Op::logical_or:
      return "or";
    case Op::min:
      return "min";
    case Op::max:
      return "max";
    case Op::abs:
      return "abs";
    case Op::if_then_else:
      return "if";
    default:
      return "?";
  }
}

struct Stop {};  // abandons parsing once the problem is recorded

// Recursive descent; the nesting bound keeps the recursion (and type checking) shallow.
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  ParsedExpression run() {
    ParsedExpression out;
    try {
      if (text_.size() > kMaxExpressionBytes)
        fail(0, "expression is longer than " + std::to_string(kMaxExpressionBytes) + " bytes");
      for (std::size_t i = 0; i < text_.size(); ++i) {
        const auto c = static_cast<unsigned char>(text_[i]);
        if (c >= 0x80 || (c < 0x20 && c != '\t') || c == '#' || c == '|' || c == '"' || c == '\\')
          fail(i,
               "unexpected character in an expression (expressions use ASCII letters, digits, "
               "'_', '.', '$', operators and parentheses)");
      }
      skip_space();
      if (pos_ >= text_.size()) fail(pos_, "empty expression");
      expr_.root = parse_or();
      skip_space();
      if (pos_ < text_.size())
        fail(pos_, "unexpected '" + std::string(1, text_[pos_]) + "' after the expression");
      out.expression = std::move(expr_);
    } catch (const Stop&) {
      out.problem = problem_;
    }
    return out;
  }

 private:
  [[noreturn]] void fail(std::size_t at, std::string message) {
    problem_ = ExpressionProblem{at, std::move(message)};
    throw Stop{};
  }

  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool at(std::string_view s) {
    skip_space();
    return text_.compare(pos_, s.size(), s) == 0;
  }
  // A keyword operator (and, or, not) as a whole word.
  bool at_word(std::string_view w) {
    if (!at(w)) return false;
    const std::size_t end = pos_ + w.size();
    return end >= text_.size() || !is_word_char(text_[end]);
  }

  std::uint32_t add(ExpressionNode node) {
    if (expr_.nodes.size() >= kMaxExpressionNodes)
      fail(node.offset, "expression has more than " + std::to_string(kMaxExpressionNodes) + " parts");
    node.start = node.args.size() == 2 && node.op != Op::min && node.op != Op::max
                     ? expr_.nodes[node.args[0]].start
                     : node.offset;
    expr_.nodes.push_back(std::move(node));
    return static_cast<std::uint32_t>(expr_.nodes.size() - 1);
  }
  std::uint32_t binary(Op op, std::size_t offset, std::uint32_t a, std::uint32_t b) {
    ExpressionNode n;
    n.op = op;
    n.offset = offset;
    n.args = {a, b};
    return add(std::move(n));
  }

  struct Nest {
    Parser& p;
    Nest(Parser& parser, std::size_t at) : p(parser) {
      if (++p.depth_ > kMaxExpressionNesting)
        p.fail(at,
               "expression is nested more than " + std::to_string(kMaxExpressionNesting) + " levels deep");
    }
    ~Nest() { --p.depth_; }
  };

  std::uint32_t parse_or() {
    std::uint32_t left = parse_and();
    while (at_word("or")) {
      const std::size_t at_op = pos_;
      pos_ += 2;
      left = binary(Op::logical_or, at_op, left, parse_and());
    }
    return left;
  }
  std::uint32_t parse_and() {
    std::uint32_t left = parse_not();
    while (at_word("and")) {
      const std::size_t at_op = pos_;
      pos_ += 3;
      left = binary(Op::logical_and, at_op, left, parse_not());
    }
    return left;
  }
  std::uint32_t parse_not() {
    if (at_word("not")) {
      const std::size_t at_op = pos_;
      Nest nest(*this, at_op);
      pos_ += 3;
      ExpressionNode n;
      n.op = Op::logical_not;
      n.offset = at_op;
      n.args = {parse_not()};
      return add(std::move(n));
    }
    return parse_comparison();
  }
  std::uint32_t parse_comparison() {
    std::uint32_t left = parse_sum();
    static constexpr std::pair<std::string_view, Op> kOps[] = {
        {"<=", Op::less_equal}, {">=", Op::greater_equal}, {"==", Op::equal},
        {"!=", Op::not_equal},  {"<", Op::less},           {">", Op::greater}};
    for (const auto& [text, op] : kOps) {
      if (!at(text)) continue;
      const std::size_t at_op = pos_;
      pos_ += text.size();
      left = binary(op, at_op, left, parse_sum());
      for (const auto& [again, unused] : kOps) {
        (void)unused;
        if (at(again)) fail(pos_, "comparisons do not chain; write 'a < b and b < c' instead of 'a < b < c'");
      }
      return left;
    }
    if (at("=")) fail(pos_, "'=' assigns; compare with '=='");
    if (at("!")) fail(pos_, "write 'not' for negation and '!=' for 'differs'");
    if (at("&&") || at("&")) fail(pos_, "write 'and' for both");
    return left;
  }
  std::uint32_t parse_sum() {
    std::uint32_t left = parse_product();
    for (;;) {
      Op op;
      if (at("+"))
        op = Op::add;
      else if (at("-"))
        op = Op::subtract;
      else
        return left;
      const std::size_t at_op = pos_++;
      left = binary(op, at_op, left, parse_product());
    }
  }
  std::uint32_t parse_product() {
    std::uint32_t left = parse_unary();
    for (;;) {
      Op op;
      if (at("*"))
        op = Op::multiply;
      else if (at("/"))
        op = Op::divide;
      else if (at("%"))
        op = Op::remainder;
      else
        return left;
      const std::size_t at_op = pos_++;
      if (at("*")) fail(pos_, "'**' is not an operator; there is no power (multiply instead)");
      left = binary(op, at_op, left, parse_unary());
    }
  }
  std::uint32_t parse_unary() {
    if (at("-")) {
      const std::size_t at_op = pos_++;
      Nest nest(*this, at_op);
      ExpressionNode n;
      n.op = Op::negate;
      n.offset = at_op;
      n.args = {parse_unary()};
      return add(std::move(n));
    }
    if (at("+")) fail(pos_, "unexpected '+'; a number needs no sign");
    return parse_primary();
  }

  std::uint32_t parse_number() {
    const std::size_t start = pos_;
    bool real = false;
    while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '.') {
      real = true;
      ++pos_;
      if (pos_ >= text_.size() || !is_digit(text_[pos_]))
        fail(pos_, "expected digits after the decimal point");
      while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      real = true;
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (pos_ >= text_.size() || !is_digit(text_[pos_])) fail(pos_, "expected digits in the exponent");
      while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
    }
    if (pos_ < text_.size() && is_word_char(text_[pos_]))
      fail(pos_, "unexpected '" + std::string(1, text_[pos_]) + "' in a number");
    const std::string_view digits = text_.substr(start, pos_ - start);
    ExpressionNode n;
    n.op = Op::literal;
    n.offset = start;
    if (real) {
      double v = 0;
      auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
      if (ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(v))
        fail(start, "number '" + std::string(digits) + "' is out of range");
      n.literal = Value::real(v);
    } else {
      std::int64_t v = 0;
      auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
      if (ec != std::errc() || end != digits.data() + digits.size())
        fail(start, "integer '" + std::string(digits) + "' is out of range (at most 9223372036854775807)");
      n.literal = Value::integer(v);
    }
    return add(std::move(n));
  }

  std::uint32_t parse_primary() {
    skip_space();
    if (pos_ >= text_.size()) fail(pos_, "expected a value at the end of the expression");
    const char c = text_[pos_];
    const std::size_t start = pos_;
    if (c == '(') {
      Nest nest(*this, start);
      ++pos_;
      std::uint32_t inner = parse_or();
      if (!at(")")) fail(pos_, "missing ')' to close the '(' at character " + std::to_string(start + 1));
      ++pos_;
      return inner;
    }
    if (is_digit(c)) return parse_number();
    if (c == '.') fail(pos_, "a number starts with a digit: write 0.5, not .5");
    if (!is_word_start(c)) fail(pos_, "expected a value, found '" + std::string(1, c) + "'");
    while (pos_ < text_.size() && is_word_char(text_[pos_])) ++pos_;
    const std::string_view word = text_.substr(start, pos_ - start);
    if (word == "true" || word == "false") {
      ExpressionNode n;
      n.op = Op::literal;
      n.offset = start;
      n.literal = Value::boolean(word == "true");
      return add(std::move(n));
    }
    if (word == "min" || word == "max" || word == "abs" || word == "if") {
      Nest nest(*this, start);
      if (!at("("))
        fail(pos_, "'" + std::string(word) + "' is a function: write " + std::string(word) + "(…)");
      ++pos_;
      ExpressionNode n;
      n.op = word == "min" ? Op::min : word == "max" ? Op::max : word == "abs" ? Op::abs : Op::if_then_else;
      n.offset = start;
      for (;;) {
        n.args.push_back(parse_or());
        if (at(",")) {
          ++pos_;
          continue;
        }
        if (at(")")) {
          ++pos_;
          break;
        }
        fail(pos_, "expected ',' or ')' in the arguments of " + std::string(word));
      }
      const std::size_t count = n.args.size();
      if (n.op == Op::abs && count != 1) fail(start, "abs takes one argument");
      if (n.op == Op::if_then_else && count != 3)
        fail(start, "if takes three arguments: if(condition, then, else)");
      if ((n.op == Op::min || n.op == Op::max) && count < 2)
        fail(start, std::string(word) + " takes two or more arguments");
      return add(std::move(n));
    }
    if (word == "and" || word == "or" || word == "not")
      fail(start, "expected a value before '" + std::string(word) + "'");
    const auto dot = word.rfind('.');
    if (dot == std::string_view::npos)
      fail(start, "'" + std::string(word) +
                      "' is not an attribute reference; write symbol.attribute, as in A.depth or $1.depth");
    if (dot == 0 || dot + 1 == word.size())
      fail(start, "'" + std::string(word) + "' is not an attribute reference; write symbol.attribute");
    const std::string_view attribute = word.substr(dot + 1);
    if (is_digit(attribute.front())) fail(start + dot + 1, "attribute names start with a letter or '_'");
    ExpressionNode n;
    n.op = Op::reference;
    n.offset = start;
    n.reference = static_cast<std::uint32_t>(expr_.references.size());
    expr_.references.push_back(
        Reference{std::string(word.substr(0, dot)), std::string(attribute), start, word.size()});
    return add(std::move(n));
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t depth_ = 0;
  Expression expr_;
  ExpressionProblem problem_;
};

bool numeric(ValueType t) {
  return t == ValueType::integer || t == ValueType::real;
}

class Checker {
 public:
  Checker(Expression& e, const ReferenceTypes& types) : e_(e), types_(types) {}

  std::optional<ExpressionProblem> run() {
    check(e_.root);
    return problem_;
  }

 private:
  void problem(std::size_t offset, std::string message) {
    if (!problem_) problem_ = ExpressionProblem{offset, std::move(message)};
  }
  ValueType check(std::uint32_t i) {
    auto& n = e_.nodes[i];
    std::vector<ValueType> a;
    for (auto arg : n.args) a.push_back(check(arg));
    auto need_numeric = [&](std::size_t k) {
      if (!numeric(a[k]))
        problem(e_.nodes[n.args[k]].start,
                std::string("'") + op_text(n.op) + "' needs a number here, not a bool");
    };
    auto need_bool = [&](std::size_t k) {
      if (a[k] != ValueType::boolean)
        problem(e_.nodes[n.args[k]].start, std::string("'") + op_text(n.op) + "' needs a bool here, not " +
                                               (a[k] == ValueType::integer ? "an int" : "a real"));
    };
    auto widest = [&]() {
      for (auto t : a)
        if (t == ValueType::real) return ValueType::real;
      return ValueType::integer;
    };
    switch (n.op) {
      case Op::literal:
        n.type = n.literal.type;
        break;
      case Op::reference: {
        std::string why;
        auto t = types_(e_.references[n.reference], why);
        n.type = t.value_or(ValueType::integer);
        if (!t) problem(n.offset, why);
        break;
      }
      case Op::negate:
      case Op::abs:
        need_numeric(0);
        n.type = widest();
        break;
      case Op::logical_not:
        need_bool(0);
        n.type = ValueType::boolean;
        break;
      case Op::add:
      case Op::subtract:
      case Op::multiply:
      case Op::divide:
      case Op::min:
      case Op::max:
        for (std::size_t k = 0; k < a.size(); ++k) need_numeric(k);
        n.type = widest();
        break;
      case Op::remainder:
        for (std::size_t k = 0; k < 2; ++k)
          if (a[k] != ValueType::integer) problem(e_.nodes[n.args[k]].start, "'%' needs ints on both sides");
        n.type = ValueType::integer;
        break;
      case Op::less:
      case Op::less_equal:
      case Op::greater:
      case Op::greater_equal:
        need_numeric(0);
        need_numeric(1);
        n.type = ValueType::boolean;
        break;
      case Op::equal:
      case Op::not_equal:
        if (numeric(a[0]) != numeric(a[1]))
          problem(n.offset, std::string("'") + op_text(n.op) + "' compares a bool with a number");
        n.type = ValueType::boolean;
        break;
      case Op::logical_and:
      case Op::logical_or:
        need_bool(0);
        need_bool(1);
        n.type = ValueType::boolean;
        break;
      case Op::if_then_else:
        need_bool(0);
        if (numeric(a[1]) && numeric(a[2]))
          n.type =
              (a[1] == ValueType::real || a[2] == ValueType::real) ? ValueType::real : ValueType::integer;
        else if (a[1] == ValueType::boolean && a[2] == ValueType::boolean)
          n.type = ValueType::boolean;
        else {
          problem(n.offset, "the two branches of 'if' have different types (a bool and a number)");
          n.type = a[1];
        }
        break;
    }
    return n.type;
  }

  Expression& e_;
  const ReferenceTypes& types_;
  std::optional<ExpressionProblem> problem_;
};

Error runtime(const ExpressionNode& n, const std::string& what) {
  return Error::invalid(what + " (at character " + std::to_string(n.offset + 1) + ")");
}

class Evaluator {
 public:
  Evaluator(const Expression& e, const ReferenceValues& values) : e_(e), values_(values) {}

  Expected<Value> eval(std::uint32_t i) {
    const auto& n = e_.nodes[i];
    switch (n.op) {
      case Op::literal:
        return n.literal;
      case Op::reference:
        return values_(n.reference);
      case Op::logical_and:
      case Op::logical_or: {
        auto a = eval(n.args[0]);
        if (!a) return a;
        if (n.op == Op::logical_and ? !a->b : a->b) return *a;  // short-circuit
        return eval(n.args[1]);
      }
      case Op::if_then_else: {
        auto c = eval(n.args[0]);
        if (!c) return c;
        auto v = eval(n.args[c->b ? 1 : 2]);
        if (v && n.type == ValueType::real) return Value::real(v->as_real());
        return v;
      }
      default:
        break;
    }
    std::vector<Value> a;
    a.reserve(n.args.size());
    for (auto arg : n.args) {
      auto v = eval(arg);
      if (!v) return v;
      a.push_back(*v);
    }
    return apply(n, a);
  }

 private:
  Expected<Value> real_result(const ExpressionNode& n, double r) {
    if (!std::isfinite(r))
      return runtime(n, std::string("'") + op_text(n.op) + "' gives a result that is not finite");
    return Value::real(r);
  }

  Expected<Value> apply(const ExpressionNode& n, const std::vector<Value>& a) {
    const bool ints = n.type == ValueType::integer;
    constexpr auto kMin = std::numeric_limits<std::int64_t>::min();
    auto overflow = [&] { return runtime(n, std::string("integer overflow in '") + op_text(n.op) + "'"); };
    switch (n.op) {
      case Op::negate:
        if (ints) {
          if (a[0].i == kMin) return overflow();
          return Value::integer(-a[0].i);
        }
        return real_result(n, -a[0].r);
      case Op::abs:
        if (ints) {
          if (a[0].i == kMin) return overflow();
          return Value::integer(a[0].i < 0 ? -a[0].i : a[0].i);
        }
        return real_result(n, std::fabs(a[0].r));
      case Op::logical_not:
        return Value::boolean(!a[0].b);
      case Op::add:
      case Op::subtract:
      case Op::multiply: {
        if (ints) {
          std::int64_t r = 0;
          const bool bad = n.op == Op::add        ? __builtin_add_overflow(a[0].i, a[1].i, &r)
                           : n.op == Op::subtract ? __builtin_sub_overflow(a[0].i, a[1].i, &r)
                                                  : __builtin_mul_overflow(a[0].i, a[1].i, &r);
          if (bad) return overflow();
          return Value::integer(r);
        }
        const double x = a[0].as_real(), y = a[1].as_real();
        return real_result(n, n.op == Op::add ? x + y : n.op == Op::subtract ? x - y : x * y);
      }
      case Op::divide:
      case Op::remainder:
        if (ints) {
          if (a[1].i == 0) return runtime(n, "division by zero");
          if (a[0].i == kMin && a[1].i == -1) {
            if (n.op == Op::remainder) return Value::integer(0);
            return overflow();
          }
          return Value::integer(n.op == Op::divide ? a[0].i / a[1].i : a[0].i % a[1].i);
        }
        if (a[1].as_real() == 0.0) return runtime(n, "division by zero");
        return real_result(n, a[0].as_real() / a[1].as_real());
      case Op::min:
      case Op::max: {
        Value best = a[0];
        for (std::size_t k = 1; k < a.size(); ++k) {
          const bool better =
              ints ? (n.op == Op::min ? a[k].i < best.i : a[k].i > best.i)
                   : (n.op == Op::min ? a[k].as_real() < best.as_real() : a[k].as_real() > best.as_real());
          if (better) best = a[k];
        }
        return ints ? best : Value::real(best.as_real());
      }
      case Op::less:
      case Op::less_equal:
      case Op::greater:
      case Op::greater_equal: {
        // Two ints compare exactly; a mixed pair as reals.
        const bool exact = a[0].type == ValueType::integer && a[1].type == ValueType::integer;
        auto cmp = [&](auto x, auto y) {
          switch (n.op) {
            case Op::less:
              return x < y;
            case Op::less_equal:
              return x <= y;
            case Op::greater:
              return x > y;
            default:
              return x >= y;
          }
        };
        return Value::boolean(exact ? cmp(a[0].i, a[1].i) : cmp(a[0].as_real(), a[1].as_real()));
      }
      case Op::equal:
      case Op::not_equal: {
        bool same;
        if (a[0].type == ValueType::boolean)
          same = a[0].b == a[1].b;
        else if (a[0].type == ValueType::integer && a[1].type == ValueType::integer)
          same = a[0].i == a[1].i;
        else
          same = a[0].as_real() == a[1].as_real();
        return Value::boolean(n.op == Op::equal ? same : !same);
      }
      default:
        return Error{ErrorCode::internal, "unknown operation", {}};
    }
  }

  const Expression& e_;
  const ReferenceValues& values_;
};

// Every maximal subtree without references is evaluated once at load, so `1 / 0` or
// `9223372036854775807 + 1` is refused before the grammar runs.
std::optional<ExpressionProblem> check_constants(const Expression& e) {
  std::vector<char> constant(e.nodes.size(), 1);
  // Children come before parents in the node list (they are added first).
  for (std::size_t i = 0; i < e.nodes.size(); ++i) {
    const auto& n = e.nodes[i];
    if (n.op == Op::reference) constant[i] = 0;
    for (auto arg : n.args) constant[i] = constant[i] && constant[arg];
  }
  const ReferenceValues none = [](std::uint32_t) { return Value{}; };
  std::vector<std::optional<Value>> value(e.nodes.size());
  for (std::size_t i = 0; i < e.nodes.size(); ++i) {
    const auto& n = e.nodes[i];
    if (constant[i]) {
      Evaluator ev(e, none);
      auto v = ev.eval(static_cast<std::uint32_t>(i));
      if (!v) return ExpressionProblem{n.offset, "this part always fails: " + v.error().message};
      value[i] = *v;
    } else if ((n.op == Op::divide || n.op == Op::remainder) && value[n.args[1]] &&
               value[n.args[1]]->as_real() == 0.0) {
      return ExpressionProblem{n.offset, "this part always fails: division by zero"};
    }
  }
  return std::nullopt;
}

}  // namespace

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
        if (!(is_digit(c) || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+')) return std::nullopt;
      if (text.front() == '+') return std::nullopt;
      double v = 0;
      auto [end, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || end != last || !std::isfinite(v)) return std::nullopt;
      return Value::real(v);
    }
  }
  return std::nullopt;
}

ParsedExpression parse_expression(std::string_view text) {
  return Parser(text).run();
}

std::optional<ExpressionProblem> type_check(Expression& expression, const ReferenceTypes& types) {
  if (auto p = Checker(expression, types).run()) return p;
  return check_constants(expression);
}

Expected<Value> evaluate(const Expression& expression, const ReferenceValues& value_of) {
  return Evaluator(expression, value_of).eval(expression.root);
}

}  // namespace mpseq::grammar
