#include "engine/grammar/expression_parser.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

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

struct Stop {};  // abandons parsing once the problem is recorded

// Recursive descent; the nesting bound keeps the recursion (and type checking) shallow.
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  ParsedExpression run() {
    ParsedExpression out;
    try {
      if (text_.size() > limits::kMaxExpressionBytes)
        fail(0, "expression is longer than " + std::to_string(limits::kMaxExpressionBytes) + " bytes");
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
    if (expr_.nodes.size() >= limits::kMaxExpressionNodes)
      fail(node.offset, "expression has more than " + std::to_string(limits::kMaxExpressionNodes) + " parts");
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
      if (++p.depth_ > limits::kMaxExpressionNesting)
        p.fail(at, "expression is nested more than " + std::to_string(limits::kMaxExpressionNesting) +
                       " levels deep");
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

}  // namespace

ParsedExpression parse_expression(std::string_view text) {
  return Parser(text).run();
}

}  // namespace mpseq::grammar
