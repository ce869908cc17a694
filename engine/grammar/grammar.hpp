#pragma once
// The PCFG model (docs/api.md § Grammars). A GrammarSpec is what a user wrote, in order, with the
// places it came from; a Grammar is the immutable, indexed form built from a valid spec and
// shared read-only between threads.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/grammar/value.hpp"

namespace mpseq::grammar {

using SymbolId = std::uint32_t;
using RuleId = std::uint32_t;

// Where a piece of a spec came from: "12:5" for text, "/rules/3" for JSON, or empty.
using Location = std::string;

struct TerminalAttributes {
  std::string primitive;              // the library primitive this terminal runs
  std::vector<std::string> keywords;  // target keys it consumes, in order (scheme (10))
  bool operator==(const TerminalAttributes&) const = default;
};

// User-defined attributes (docs/attributes.md, the paper's eq. (3)), as written: declarations on
// nonterminals, and on each rule assignments `A2.max_depth = A1.max_depth - 1` and conditions
// `cond(A1.max_depth > 0)`. Expressions are kept as their text; attribute_program.hpp checks and
// compiles them.
enum class AttributeDirection { inherited, synthesized };
const char* to_string(AttributeDirection direction);

struct AttributeDeclaration {
  std::string symbol;  // a nonterminal
  std::string name;
  AttributeDirection direction = AttributeDirection::inherited;
  ValueType type = ValueType::integer;
  std::optional<Value> initial;  // used wherever no rule assigns it (and at the start symbol)
  Location where;
  bool operator==(const AttributeDeclaration& o) const {
    return symbol == o.symbol && name == o.name && direction == o.direction && type == o.type &&
           initial == o.initial;
  }
};

struct AttributeAssignment {
  std::string target;      // "A2.max_depth", "$1.n"
  std::string expression;  // "A1.max_depth - 1"
  Location where;          // of the target
  Location where_expression;
  bool operator==(const AttributeAssignment& o) const {
    return target == o.target && expression == o.expression;
  }
};

struct AttributeCondition {
  std::string expression;  // "A1.max_depth > 0"
  Location where;          // of the expression
  bool operator==(const AttributeCondition& o) const { return expression == o.expression; }
};

struct RuleSpec {
  std::string lhs;
  std::vector<std::string> rhs;
  double p = 1.0;
  Location where;                                  // of the rule as a whole
  Location where_p;                                // of its probability
  std::vector<AttributeAssignment> assignments{};  // user attributes, in the order written
  std::vector<AttributeCondition> conditions{};
  bool operator==(const RuleSpec& o) const {
    return lhs == o.lhs && rhs == o.rhs && p == o.p && assignments == o.assignments &&
           conditions == o.conditions;
  }
};

struct GrammarSpec {
  std::string name;
  std::vector<std::string> start;                       // empty: the notation's default applies
  std::vector<RuleSpec> rules;                          // in the order written
  std::map<std::string, TerminalAttributes> terminals;  // only those with explicit attributes
  std::map<std::string, Location> terminal_where;
  Location where_start;
  std::vector<AttributeDeclaration> attributes{};  // user attributes, in the order declared
  bool operator==(const GrammarSpec& o) const {
    return name == o.name && start == o.start && rules == o.rules && terminals == o.terminals &&
           attributes == o.attributes;
  }
  // True when the spec declares or uses any user attribute (a plain PCFG otherwise).
  bool has_user_attributes() const;
};

class AttributeProgram;

struct Rule {
  RuleId id = 0;
  SymbolId lhs = 0;
  std::vector<SymbolId> rhs;
  double p = 1.0;
  std::uint32_t alternative = 0;  // index among the rules of lhs, as written
};

class Grammar {
 public:
  // Builds the indexed form. Fails with every problem of validate() that makes the grammar unusable.
  static Expected<Grammar> build(GrammarSpec spec);

  const std::string& name() const { return spec_.name; }
  const GrammarSpec& spec() const { return spec_; }

  std::size_t symbol_count() const { return names_.size(); }
  const std::string& symbol_name(SymbolId s) const { return names_[s]; }
  std::optional<SymbolId> find(std::string_view name) const;
  bool is_nonterminal(SymbolId s) const { return !rules_of_[s].empty(); }
  bool is_terminal(SymbolId s) const { return rules_of_[s].empty(); }

  std::span<const SymbolId> start() const { return start_; }
  std::span<const Rule> rules() const { return rules_; }
  const Rule& rule(RuleId r) const { return rules_[r]; }
  std::span<const RuleId> rules_of(SymbolId s) const { return rules_of_[s]; }

  // Attributes of a terminal; a terminal without an entry runs the primitive of its own name.
  const TerminalAttributes& terminal(SymbolId s) const { return terminal_attributes_[s]; }
  std::vector<SymbolId> terminals() const;
  std::vector<SymbolId> nonterminals() const;

  // The compiled user attributes; null for a plain PCFG (then every path works as without them).
  const AttributeProgram* attributes() const { return attributes_.get(); }

 private:
  GrammarSpec spec_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, SymbolId> ids_;
  std::vector<SymbolId> start_;
  std::vector<Rule> rules_;
  std::vector<std::vector<RuleId>> rules_of_;
  std::vector<TerminalAttributes> terminal_attributes_;
  std::shared_ptr<const AttributeProgram> attributes_;
};

}  // namespace mpseq::grammar
