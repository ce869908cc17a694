#include "engine/grammar/notation.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <unordered_set>

#include "engine/grammar/limits.hpp"
#include "engine/grammar/names.hpp"
#include "engine/grammar/text_source.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::grammar {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

constexpr std::string_view kUnicodeArrow = "\xE2\x86\x92";  // →

// One line of notation, read left to right; every failure becomes a located problem.
class LineReader {
 public:
  LineReader(const SourceText& source, const SourceLine& line)
      : source_(source), line_(line), text_(line.text) {
    // Comments: nothing in the notation is quoted, so '#' always starts one.
    if (auto hash = text_.find('#'); hash != std::string_view::npos) text_ = text_.substr(0, hash);
  }

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  std::size_t pos() const { return pos_; }
  std::string where(std::size_t at) const { return source_.location(line_, at); }
  std::string where() const { return where(pos_); }
  std::string what_is_here() const {
    return pos_ >= text_.size() ? std::string("the end of the line") : "'" + character_at(text_, pos_) + "'";
  }
  void advance(std::size_t n = 1) { pos_ += n; }
  void seek(std::size_t at) { pos_ = at; }
  // Everything left on the line, without trailing space.
  std::string_view rest() {
    std::string_view r = text_.substr(std::min(pos_, text_.size()));
    while (!r.empty() && is_space(r.back())) r.remove_suffix(1);
    pos_ = text_.size();
    return r;
  }
  // A run of name characters and '$' (an attribute target such as A2.depth or $1.n).
  std::string_view target() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && (is_name_char(text_[pos_]) || text_[pos_] == '$') &&
           !(text_[pos_] == '-' && peek_at(pos_ + 1) == '>'))
      ++pos_;
    return text_.substr(start, pos_ - start);
  }
  bool at(std::string_view s) const { return text_.compare(pos_, s.size(), s) == 0; }
  char peek_next() const { return peek_at(pos_ + 1); }

  bool arrow_here() const {
    return text_.compare(pos_, 2, "->") == 0 || text_.compare(pos_, kUnicodeArrow.size(), kUnicodeArrow) == 0;
  }
  void skip_arrow() { pos_ += text_.compare(pos_, 2, "->") == 0 ? 2 : kUnicodeArrow.size(); }

  // A run of name characters, stopping before "->".
  std::string_view name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_name_char(text_[pos_]) &&
           !(text_[pos_] == '-' && peek_at(pos_ + 1) == '>'))
      ++pos_;
    return text_.substr(start, pos_ - start);
  }
  // A run of anything but spaces (for directive arguments).
  std::string_view word() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  std::string_view rest_until(char c) {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != c) ++pos_;
    return text_.substr(start, pos_ - start);
  }

 private:
  char peek_at(std::size_t i) const { return i < text_.size() ? text_[i] : '\0'; }
  const SourceText& source_;
  const SourceLine& line_;
  std::string_view text_;
  std::size_t pos_ = 0;
};

struct Failure {};  // abandons the rest of a line once its problem is recorded

class NotationParser {
 public:
  Expected<GrammarSpec> run(std::string_view text) {
    auto lines = split_source(text);
    if (!lines) return lines.take_error();
    for (const auto& line : *lines) {
      if (problems_.size() >= limits::kMaxProblems || limit_hit_) break;
      try {
        read_line(*lines, line);
      } catch (const Failure&) {
        // The statements under a rule line that failed are not read: they would only repeat it.
        skip_statements_ = continuation_allowed_ || in_rule_line_;
        continuation_allowed_ = false;
      }
    }
    if (!problems_.empty()) {
      std::string message = problems_.size() == 1
                                ? problems_.front().where + ": " + problems_.front().message
                                : "the grammar text has " + std::to_string(problems_.size()) +
                                      " problems, the first at " + problems_.front().where + ": " +
                                      problems_.front().message;
      return Error{limit_hit_ ? ErrorCode::limit_exceeded : ErrorCode::invalid_input, std::move(message),
                   std::move(problems_)};
    }
    if (!start_declared_) spec_.start = effective_start(spec_);
    return std::move(spec_);
  }

 private:
  [[noreturn]] void fail(std::string where, std::string message) {
    problems_.push_back(Problem{std::move(where), std::move(message)});
    throw Failure{};
  }
  void note(std::string where, std::string message) {
    problems_.push_back(Problem{std::move(where), std::move(message)});
  }

  std::string checked_name(LineReader& in, std::string_view what) {
    const std::size_t at = in.pos();
    std::string_view n = in.name();
    if (n.empty())
      fail(in.where(), "expected " + std::string(what) + " here, found " + in.what_is_here() +
                           " (names use letters, digits, '_', '.' and '-')");
    if (n.size() > limits::kMaxNameBytes)
      fail(in.where(at),
           std::string(what) + " is longer than " + std::to_string(limits::kMaxNameBytes) + " bytes");
    intern(n, in.where(at));
    return std::string(n);
  }

  void intern(std::string_view symbol, const std::string& where) {
    if (symbols_.size() >= limits::kMaxSymbols && !symbols_.count(std::string(symbol))) {
      limit_hit_ = true;
      fail(where, "more than " + std::to_string(limits::kMaxSymbols) + " distinct symbols");
    }
    symbols_.insert(std::string(symbol));
  }

  void read_line(const SourceText& source, const SourceLine& line) {
    LineReader in(source, line);
    in_rule_line_ = false;
    if (in.at_end()) return;  // blank or comment only: a continuation may still follow
    if (in.peek() == '@') {
      continuation_allowed_ = false;
      skip_statements_ = false;
      read_directive(in);
      return;
    }
    if (read_statement(in)) return;
    in_rule_line_ = true;
    skip_statements_ = false;
    if (in.peek() == '|') {
      if (!continuation_allowed_)
        fail(in.where(), "a line starting with '|' continues the rule line above it, but there is none");
      in.advance();
      read_alternatives(in, current_lhs_);
      return;
    }
    continuation_allowed_ = false;
    std::string lhs = checked_name(in, "a nonterminal");
    in.skip_space();
    if (!in.arrow_here())
      fail(in.where(), "expected '->' after '" + lhs + "', found " + in.what_is_here() +
                           "; a rule line reads 'A -> b C (0.5) | d (0.5)'");
    in.skip_arrow();
    current_lhs_ = lhs;
    read_alternatives(in, lhs);
    continuation_allowed_ = true;
  }

  // An attribute statement under a rule line: `cond(EXPR)` or `TARGET = EXPR` (attribute_program.hpp
  // checks them). False, with the reader where it was, when the line is something else.
  bool read_statement(LineReader& in) {
    const std::size_t start = in.pos();
    const std::string where = in.where();
    bool condition = false;
    if (in.at("cond")) {
      in.advance(4);
      in.skip_space();
      condition = in.peek() == '(';
    }
    std::string target;
    if (!condition) {
      in.seek(start);
      target = std::string(in.target());
      in.skip_space();
      if (target.empty() || in.peek() != '=' || in.peek_next() == '=') {
        in.seek(start);
        return false;
      }
      in.advance();
    }
    if (skip_statements_) return true;
    if (!continuation_allowed_ || spec_.rules.empty())
      fail(where, std::string(condition ? "a condition" : "an attribute assignment") +
                      " belongs to the rule line above it, but there is none");
    RuleSpec& rule = spec_.rules.back();
    if (condition) {
      const std::size_t open = in.pos();
      in.advance();
      in.skip_space();
      const std::string body_where = in.where();
      std::string_view body = in.rest();
      if (body.empty() || body.back() != ')')
        fail(in.where(open),
             "a condition reads 'cond(EXPRESSION)'; the ')' at the end of the line is missing");
      body.remove_suffix(1);
      while (!body.empty() && is_space(body.back())) body.remove_suffix(1);
      if (body.empty()) fail(body_where, "empty condition; write one such as cond(A.n > 0)");
      if (rule.conditions.size() >= limits::kMaxStatements) fail(where, "too many conditions on one rule");
      rule.conditions.push_back(AttributeCondition{std::string(body), body_where});
      return true;
    }
    in.skip_space();
    const std::string expression_where = in.where();
    std::string_view expression = in.rest();
    if (expression.empty()) fail(expression_where, "nothing after '='; an expression must follow");
    if (rule.assignments.size() >= limits::kMaxStatements) fail(where, "too many assignments on one rule");
    rule.assignments.push_back(
        AttributeAssignment{std::move(target), std::string(expression), where, expression_where});
    return true;
  }

  void read_alternatives(LineReader& in, const std::string& lhs) {
    for (;;) {
      in.skip_space();
      RuleSpec rule;
      rule.lhs = lhs;
      rule.where = in.where();
      bool has_p = false;
      while (!in.at_end() && in.peek() != '|') {
        if (in.peek() == '(') {
          rule.where_p = in.where();
          in.advance();
          std::string_view body = in.rest_until(')');
          if (in.peek() != ')') fail(rule.where_p, "missing ')' after the probability");
          in.advance();
          rule.p = read_probability(body, rule.where_p);
          has_p = true;
          if (!in.at_end() && in.peek() != '|')
            fail(in.where(), "unexpected " + in.what_is_here() +
                                 " after the probability; separate alternatives with '|'");
          break;
        }
        if (in.arrow_here())
          fail(in.where(), "a second '->' on one line; write each nonterminal's rules on its own line");
        if (!is_name_char(in.peek()))
          fail(in.where(), "unexpected " + in.what_is_here() +
                               " in a right-hand side; symbols use letters, digits, '_', '.' and '-'");
        rule.rhs.push_back(checked_name(in, "a symbol"));
        if (rule.rhs.size() > limits::kMaxRhsLength) {
          limit_hit_ = true;
          fail(rule.where,
               "right-hand side longer than " + std::to_string(limits::kMaxRhsLength) + " symbols");
        }
      }
      if (rule.rhs.empty())
        fail(rule.where, has_p ? "alternative of '" + lhs +
                                     "' has a probability but no symbols; every rule needs at least one"
                               : "empty alternative of '" + lhs +
                                     "'; every rule needs at least one symbol and a probability");
      if (!has_p)
        fail(in.where(), "alternative of '" + lhs +
                             "' has no probability; write it after its symbols, as in 'a b (0.5)'");
      if (spec_.rules.size() >= limits::kMaxRules) {
        limit_hit_ = true;
        fail(rule.where, "more than " + std::to_string(limits::kMaxRules) + " rules");
      }
      spec_.rules.push_back(std::move(rule));
      if (in.at_end()) return;
      in.advance();  // past '|'
      if (in.at_end()) fail(in.where(), "nothing after '|'; an alternative must follow");
    }
  }

  double read_probability(std::string_view body, const std::string& where) {
    while (!body.empty() && is_space(body.front())) body.remove_prefix(1);
    while (!body.empty() && is_space(body.back())) body.remove_suffix(1);
    double p = 0.0;
    const char* first = body.data();
    const char* last = body.data() + body.size();
    if (!body.empty() && body.front() == '+') ++first;
    auto [end, ec] = std::from_chars(first, last, p);
    if (body.empty() || ec == std::errc::invalid_argument || end != last)
      fail(where, "'" + std::string(body) + "' is not a probability; write a number such as (0.25)");
    if (ec == std::errc::result_out_of_range)
      fail(where, "probability '" + std::string(body) + "' is out of range");
    return p;
  }

  void read_directive(LineReader& in) {
    const std::string where = in.where();
    std::string_view directive = in.word();
    if (directive == "@name") return read_name(in, where);
    if (directive == "@start") return read_start(in, where);
    if (directive == "@terminal") return read_terminal(in);
    if (directive == "@attribute") return read_attribute(in, where);
    fail(where,
         "unknown directive '" + std::string(directive) + "'; known: @name, @start, @terminal, @attribute");
  }

  // @name NAME
  void read_name(LineReader& in, const std::string& where) {
    if (name_where_.size()) fail(where, "the name is declared twice (first at " + name_where_ + ")");
    name_where_ = where;
    in.skip_space();
    const std::string at = in.where();
    std::string_view name = in.word();
    if (name.empty()) fail(at, "@name needs a name, as in '@name tictactoe'");
    if (auto defect = name_defect(name); !defect.empty())
      fail(at, "grammar name '" + std::string(name) + "' " + std::string(defect));
    if (!in.at_end()) fail(in.where(), "@name takes one name; found more after it");
    spec_.name = std::string(name);
  }

  // @start SYMBOL ...
  void read_start(LineReader& in, const std::string& where) {
    if (start_declared_)
      fail(where, "the start symbols are declared twice (first at " + spec_.where_start + ")");
    start_declared_ = true;
    in.skip_space();
    spec_.where_start = in.where();
    std::set<std::string> seen;
    while (!in.at_end()) {
      const std::string at = in.where();
      std::string s = checked_name(in, "a start symbol");
      if (!seen.insert(s).second)
        note(at, "start symbol '" + s + "' is listed twice");
      else
        spec_.start.push_back(s);
      if (spec_.start.size() > limits::kMaxStartSymbols) {
        limit_hit_ = true;
        fail(at, "more than " + std::to_string(limits::kMaxStartSymbols) + " start symbols");
      }
      if (!in.at_end() && !is_name_char(in.peek()))
        fail(in.where(), "unexpected " + in.what_is_here() + " in @start; separate symbols with spaces");
    }
    if (spec_.start.empty()) fail(where, "@start needs at least one symbol, as in '@start START'");
  }

  // @terminal NAME primitive=P keywords=a,b
  void read_terminal(LineReader& in) {
    in.skip_space();
    const std::string at = in.where();
    std::string name = checked_name(in, "a terminal");
    if (spec_.terminals.count(name))
      fail(at,
           "attributes of '" + name + "' are declared twice (first at " + spec_.terminal_where[name] + ")");
    TerminalAttributes attributes{name, {}};
    bool has_primitive = false, has_keywords = false;
    while (!in.at_end()) {
      const std::string key_at = in.where();
      std::string_view item = in.word();
      auto eq = item.find('=');
      std::string_view key = item.substr(0, eq);
      std::string_view value = eq == std::string_view::npos ? std::string_view() : item.substr(eq + 1);
      if (eq == std::string_view::npos)
        fail(key_at, "expected 'primitive=NAME' or 'keywords=a,b' after the terminal, found '" +
                         std::string(item) + "'");
      if (key == "primitive") {
        if (has_primitive) fail(key_at, "primitive is given twice");
        has_primitive = true;
        if (auto defect = name_defect(value); !defect.empty())
          fail(key_at, "primitive name '" + std::string(value) + "' " + std::string(defect));
        attributes.primitive = std::string(value);
      } else if (key == "keywords") {
        if (has_keywords) fail(key_at, "keywords are given twice");
        has_keywords = true;
        if (value.empty()) fail(key_at, "empty keyword list; leave 'keywords=' out when there are none");
        std::size_t from = 0;
        for (;;) {
          auto comma = value.find(',', from);
          std::string_view k =
              value.substr(from, comma == std::string_view::npos ? value.npos : comma - from);
          if (auto defect = name_defect(k); !defect.empty())
            fail(key_at, "keyword '" + std::string(k) + "' " + std::string(defect) +
                             " (separate keywords with commas, no spaces)");
          attributes.keywords.emplace_back(k);
          if (attributes.keywords.size() > limits::kMaxKeywords) {
            limit_hit_ = true;
            fail(key_at, "more than " + std::to_string(limits::kMaxKeywords) + " keywords");
          }
          if (comma == std::string_view::npos) break;
          from = comma + 1;
        }
      } else {
        fail(key_at, "unknown terminal attribute '" + std::string(key) + "'; known: primitive, keywords");
      }
    }
    spec_.terminals[name] = std::move(attributes);
    spec_.terminal_where[name] = at;
  }

  // @attribute SYMBOL inherited|synthesized TYPE NAME [= VALUE]
  void read_attribute(LineReader& in, const std::string& where) {
    AttributeDeclaration d;
    d.where = where;
    in.skip_space();
    d.symbol = checked_name(in, "a nonterminal");
    in.skip_space();
    const std::string direction_at = in.where();
    std::string_view direction = in.word();
    if (direction == "inherited")
      d.direction = AttributeDirection::inherited;
    else if (direction == "synthesized")
      d.direction = AttributeDirection::synthesized;
    else
      fail(direction_at, "expected 'inherited' or 'synthesized', found '" + std::string(direction) +
                             "'; a declaration reads '@attribute A inherited int max_depth = 3'");
    in.skip_space();
    const std::string type_at = in.where();
    std::string_view type = in.word();
    auto t = value_type_named(type);
    if (!t) fail(type_at, "expected a type (int, real or bool), found '" + std::string(type) + "'");
    d.type = *t;
    in.skip_space();
    const std::string name_at = in.where();
    std::string_view name = in.name();
    if (name.empty() || name.find('.') != std::string_view::npos ||
        name.find('-') != std::string_view::npos || (name.front() >= '0' && name.front() <= '9') ||
        name.size() > 64)
      fail(name_at, "expected an attribute name (letters, digits and '_', starting with a letter or '_')");
    d.name = std::string(name);
    if (!in.at_end()) {
      if (in.peek() != '=') fail(in.where(), "expected '= VALUE' or the end of the line after the name");
      in.advance();
      in.skip_space();
      const std::string value_at = in.where();
      std::string_view value = in.word();
      auto v = parse_value(value, d.type);
      if (!v)
        fail(value_at, "'" + std::string(value) + "' is not " +
                           (d.type == ValueType::integer ? "an int" : std::string("a ") + to_string(d.type)) +
                           " value");
      d.initial = *v;
      if (!in.at_end()) fail(in.where(), "unexpected text after the initial value");
    }
    if (spec_.attributes.size() >= limits::kMaxDeclarations) {
      limit_hit_ = true;
      fail(where, "more than " + std::to_string(limits::kMaxDeclarations) + " attribute declarations");
    }
    spec_.attributes.push_back(std::move(d));
  }

  GrammarSpec spec_;
  std::vector<Problem> problems_;
  std::unordered_set<std::string> symbols_;
  std::string current_lhs_;
  std::string name_where_;
  bool continuation_allowed_ = false;
  bool in_rule_line_ = false;
  bool skip_statements_ = false;
  bool start_declared_ = false;
  bool limit_hit_ = false;
};

std::string shortest(double p) {
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, p);
  return ec == std::errc() ? std::string(buffer, end) : std::string("nan");
}

}  // namespace

Expected<GrammarSpec> parse_notation(std::string_view text) {
  return NotationParser().run(text);
}

std::string format_probability(double p) {
  if (std::isnan(p)) return "nan";
  if (std::isinf(p)) return p > 0 ? "inf" : "-inf";
  std::string s = shortest(p);
  if (s.find_first_of("eE") != std::string::npos) return s;
  auto dot = s.find('.');
  if (dot == std::string::npos) {
    s += ".00";
  } else if (s.size() - dot - 1 < 2) {
    s.append(2 - (s.size() - dot - 1), '0');
  }
  return s;
}

std::string print_notation(const GrammarSpec& spec) {
  std::string out;
  if (!spec.name.empty()) out += "@name " + spec.name + "\n";
  GrammarSpec without_start;
  without_start.rules = spec.rules;
  if (!spec.start.empty() && spec.start != effective_start(without_start)) {
    out += "@start";
    for (const auto& s : spec.start) out += " " + s;
    out += "\n";
  }
  for (const auto& d : spec.attributes) {
    out += "@attribute " + d.symbol + " " + to_string(d.direction) + " " + to_string(d.type) + " " + d.name;
    if (d.initial) out += " = " + format_value(*d.initial);
    out += "\n";
  }
  if (!out.empty()) out += "\n";

  auto alternative = [](const RuleSpec& r) {
    std::string a;
    for (const auto& s : r.rhs) a += s + " ";
    return a + "(" + format_probability(r.p) + ")";
  };
  for (std::size_t i = 0; i < spec.rules.size();) {
    std::size_t j = i;
    while (j < spec.rules.size() && spec.rules[j].lhs == spec.rules[i].lhs) ++j;
    const std::string& lhs = spec.rules[i].lhs;
    bool statements = false;
    for (std::size_t k = i; k < j; ++k)
      statements = statements || !spec.rules[k].assignments.empty() || !spec.rules[k].conditions.empty();
    if (statements) {
      // Statements belong to the rule line above them: one rule a line.
      for (std::size_t k = i; k < j; ++k) {
        out += lhs + " -> " + alternative(spec.rules[k]) + "\n";
        for (const auto& a : spec.rules[k].assignments) out += "  " + a.target + " = " + a.expression + "\n";
        for (const auto& c : spec.rules[k].conditions) out += "  cond(" + c.expression + ")\n";
      }
      i = j;
      continue;
    }
    std::string line = lhs + " ->";
    for (std::size_t k = i; k < j; ++k) line += (k == i ? " " : " | ") + alternative(spec.rules[k]);
    if (line.size() <= 100) {
      out += line + "\n";
    } else {
      out += lhs + " -> " + alternative(spec.rules[i]) + "\n";
      const std::string indent(lhs.size() + 1, ' ');
      for (std::size_t k = i + 1; k < j; ++k) out += indent + "| " + alternative(spec.rules[k]) + "\n";
    }
    i = j;
  }

  if (!spec.terminals.empty()) out += "\n";
  for (const auto& [name, attributes] : spec.terminals) {
    out += "@terminal " + name;
    if (attributes.primitive != name) out += " primitive=" + attributes.primitive;
    if (!attributes.keywords.empty()) {
      out += " keywords=";
      for (std::size_t k = 0; k < attributes.keywords.size(); ++k)
        out += (k ? "," : "") + attributes.keywords[k];
    }
    out += "\n";
  }
  return out;
}

}  // namespace mpseq::grammar
