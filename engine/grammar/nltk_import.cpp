#include "engine/grammar/nltk_import.hpp"

#include <charconv>
#include <map>
#include <set>

#include "engine/grammar/limits.hpp"
#include "engine/grammar/names.hpp"
#include "engine/grammar/text_source.hpp"

namespace mpseq::grammar {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

struct Failure {};

class NltkReader {
 public:
  Expected<GrammarSpec> run(std::string_view text) {
    auto lines = split_source(text);
    if (!lines) return lines.take_error();
    for (const auto& line : *lines) {
      if (problems_.size() >= limits::kMaxProblems || limit_hit_) break;
      try {
        read_line(*lines, line);
      } catch (const Failure&) {
      }
    }
    if (problems_.empty()) check_symbols();
    if (!problems_.empty()) {
      std::string message = problems_.size() == 1
                                ? problems_.front().where + ": " + problems_.front().message
                                : "the NLTK grammar has " + std::to_string(problems_.size()) +
                                      " problems, the first at " + problems_.front().where + ": " +
                                      problems_.front().message;
      return Error{limit_hit_ ? ErrorCode::limit_exceeded : ErrorCode::invalid_input, std::move(message),
                   std::move(problems_)};
    }
    if (spec_.start.empty() && !spec_.rules.empty()) spec_.start = {spec_.rules.front().lhs};
    return std::move(spec_);
  }

 private:
  [[noreturn]] void fail(std::string where, std::string message) {
    problems_.push_back({std::move(where), std::move(message)});
    throw Failure{};
  }

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size() || text_[pos_] == '#';
  }
  std::string here() const { return located(pos_); }
  std::string located(std::size_t offset) const { return source_->location(*line_, offset); }
  std::string what() const {
    return pos_ >= text_.size() ? std::string("the end of the line") : "'" + character_at(text_, pos_) + "'";
  }

  std::string bare_name(std::string_view what_for) {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_name_char(text_[pos_]) &&
           !(text_[pos_] == '-' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '>'))
      ++pos_;
    if (pos_ == start)
      fail(here(), "expected " + std::string(what_for) + " here, found " + what() +
                       " (nonterminals use letters, digits, '_', '.' and '-')");
    std::string_view n = text_.substr(start, pos_ - start);
    if (n.size() > limits::kMaxNameBytes) fail(located(start), "name longer than 128 bytes");
    return std::string(n);
  }

  void read_line(const SourceText& source, const SourceLine& line) {
    source_ = &source;
    line_ = &line;
    text_ = line.text;
    pos_ = 0;
    if (at_end()) return;
    if (text_.compare(pos_, 6, "%start") == 0) {
      pos_ += 6;
      skip_space();
      if (!spec_.start.empty()) fail(here(), "%start is given twice");
      spec_.where_start = here();
      spec_.start.push_back(bare_name("a start symbol"));
      if (!at_end()) fail(here(), "unexpected " + what() + " after the start symbol");
      return;
    }
    const std::string lhs = bare_name("a nonterminal");
    skip_space();
    if (text_.compare(pos_, 2, "->") != 0) fail(here(), "expected '->' after '" + lhs + "', found " + what());
    pos_ += 2;
    for (;;) {
      skip_space();
      RuleSpec rule;
      rule.lhs = lhs;
      rule.where = here();
      bool has_p = false;
      while (!at_end() && text_[pos_] != '|') {
        const char c = text_[pos_];
        if (c == '[') {
          rule.where_p = here();
          const std::size_t close = text_.find(']', pos_);
          if (close == std::string_view::npos) fail(rule.where_p, "missing ']' after the probability");
          std::string_view body = text_.substr(pos_ + 1, close - pos_ - 1);
          while (!body.empty() && is_space(body.front())) body.remove_prefix(1);
          while (!body.empty() && is_space(body.back())) body.remove_suffix(1);
          auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), rule.p);
          if (body.empty() || ec != std::errc() || end != body.data() + body.size())
            fail(rule.where_p,
                 "'" + std::string(body) + "' is not a probability; write a number such as [0.25]");
          pos_ = close + 1;
          has_p = true;
          if (!at_end() && text_[pos_] != '|')
            fail(here(), "unexpected " + what() + " after the probability; separate alternatives with '|'");
          break;
        }
        if (c == '\'' || c == '"') {
          const std::string at = here();
          const std::size_t close = text_.find(c, pos_ + 1);
          if (close == std::string_view::npos)
            fail(at, std::string("unterminated quoted terminal (missing ") + c + ")");
          std::string_view word = text_.substr(pos_ + 1, close - pos_ - 1);
          if (auto defect = name_defect(word); !defect.empty())
            fail(at,
                 "terminal '" + std::string(word) + "' cannot be an mpseq symbol: it " + std::string(defect));
          note_symbol(std::string(word), true, at);
          rule.rhs.emplace_back(word);
          pos_ = close + 1;
        } else {
          const std::string at = here();
          std::string s = bare_name("a symbol");
          note_symbol(s, false, at);
          rule.rhs.push_back(std::move(s));
        }
        if (rule.rhs.size() > limits::kMaxRhsLength) {
          limit_hit_ = true;
          fail(rule.where,
               "right-hand side longer than " + std::to_string(limits::kMaxRhsLength) + " symbols");
        }
      }
      if (rule.rhs.empty())
        fail(rule.where, "empty alternative of '" + lhs + "'; mpseq rules need at least one symbol");
      if (!has_p)
        fail(here(), "alternative of '" + lhs + "' has no probability; write it as [0.5] after its symbols");
      if (spec_.rules.size() >= limits::kMaxRules) {
        limit_hit_ = true;
        fail(rule.where, "more than " + std::to_string(limits::kMaxRules) + " rules");
      }
      lhs_seen_.insert(lhs);
      spec_.rules.push_back(std::move(rule));
      if (at_end()) return;
      ++pos_;  // '|'
      if (at_end()) fail(here(), "nothing after '|'; an alternative must follow");
    }
  }

  void note_symbol(const std::string& s, bool quoted, const std::string& where) {
    auto& entry = quoted ? quoted_ : bare_;
    entry.try_emplace(s, where);
    if (quoted_.size() + bare_.size() > 2 * limits::kMaxSymbols) {
      limit_hit_ = true;
      fail(where, "more than " + std::to_string(limits::kMaxSymbols) + " distinct symbols");
    }
  }

  // NLTK's meaning, kept: bare symbols are nonterminals, quoted ones terminals.
  void check_symbols() {
    for (const auto& [s, where] : bare_)
      if (!lhs_seen_.count(s))
        problems_.push_back(
            {where, "'" + s + "' is a nonterminal (it is not quoted) but has no rules; quote it ('" + s +
                        "') if it is a terminal"});
    for (const auto& [s, where] : quoted_)
      if (lhs_seen_.count(s))
        problems_.push_back(
            {where, "terminal '" + s + "' has the same name as a nonterminal; mpseq needs them distinct"});
  }

  GrammarSpec spec_;
  std::vector<Problem> problems_;
  std::map<std::string, std::string> bare_, quoted_;
  std::set<std::string> lhs_seen_;
  const SourceText* source_ = nullptr;  // the line being read, and the text that names its places
  const SourceLine* line_ = nullptr;
  std::string_view text_;
  std::size_t pos_ = 0;
  bool limit_hit_ = false;
};

}  // namespace

Expected<GrammarSpec> import_nltk(std::string_view text) {
  return NltkReader().run(text);
}

bool looks_like_nltk(std::string_view text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    std::size_t i = 0;
    while (i < line.size() && is_space(line[i])) ++i;
    if (line.compare(i, 6, "%start") == 0) return true;
    for (; i < line.size() && line[i] != '#'; ++i)
      if (line[i] == '\'' || line[i] == '"' || line[i] == '[') return true;
    start = end + 1;
  }
  return false;
}

}  // namespace mpseq::grammar
