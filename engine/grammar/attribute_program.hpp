#pragma once
// User-defined attributes compiled for the single left-to-right pass (docs/attributes.md).
//
// A rule with n symbols on its right has a Frame: the values of its left-hand side (position 0) and
// of each right-hand symbol (positions 1..n), every nonterminal carrying all attributes declared on
// it. Evaluation walks the frame through fixed points in time:
//
//   enter       the left side's inherited values are known: conditions reading only them run here,
//               so a rule they reject is pruned before it expands
//   before(k)   child k's inherited attributes are assigned (from the left side's inherited values
//               and the children left of k), then the conditions that need nothing later run
//   after(k)    child k's synthesized values are copied in; conditions that now have all they read
//   exit        the left side's synthesized attributes are assigned, then the remaining conditions:
//               asserts whose failure backtracks
//
// check() refuses at load whatever this pass cannot do: reading a value before it is known,
// assigning what the rule does not own, unknown occurrences or attributes, type mismatches.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/grammar/derivation.hpp"
#include "engine/grammar/expression.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::grammar {

struct AttributeInfo {
  std::string name;
  AttributeDirection direction = AttributeDirection::inherited;
  ValueType type = ValueType::integer;
  std::optional<Value> initial;
};

// A location `offset` bytes into an expression that starts at `where`: "12:9" moves along the line;
// a JSON pointer stays as it is.
Location offset_location(const Location& where, std::size_t offset);

class AttributeProgram {
 public:
  struct Frame {
    RuleId rule = 0;
    std::uint32_t next = 0;    // right-hand symbols completed
    std::vector<Value> slots;  // position 0 (the left side), then 1..n
  };
  // ok, or why a rule cannot be produced here ("cond(A1.max_depth > 0) is false").
  struct Verdict {
    bool ok = true;
    std::string reason;
  };

  // Every problem of the spec's attributes, located; empty for a spec without user attributes.
  static std::vector<Problem> check(const GrammarSpec& spec);
  // Compiles a spec that check() accepts, for the symbol and rule ids of `grammar`.
  static std::shared_ptr<const AttributeProgram> compile(const GrammarSpec& spec, const Grammar& grammar);

  std::span<const AttributeInfo> attributes_of(SymbolId s) const { return attributes_[s]; }
  // The values a start symbol begins with: the initial values of its inherited attributes.
  std::vector<Value> root_values(SymbolId s) const;

  // A frame for `rule` given its left side's values (inherited ones known); runs the entry conditions.
  Verdict enter(RuleId rule, std::span<const Value> lhs, Frame& out) const;
  // Assigns the inherited attributes of the next child (Frame::next) and runs what is ready then.
  Verdict before_child(Frame& frame) const;
  // The values the next child's frame starts with (its inherited ones assigned).
  std::span<const Value> child_values(const Frame& frame) const;
  // The next child is done (its values for a nonterminal, empty for a terminal); runs the conditions
  // now ready and moves on.
  Verdict after_child(Frame& frame, std::span<const Value> child) const;
  // All children done: assigns the synthesized attributes of the left side, runs the last conditions.
  Verdict exit(Frame& frame) const;
  // The left side's values (for parse trees).
  std::span<const Value> node_values(const Frame& frame) const;

  // Evaluates a complete derivation (a parse) in the same left-to-right pass, setting the values of
  // every nonterminal node it gets to; fails with the first statement that does not hold, naming its
  // nonterminal.
  Verdict evaluate(const Grammar& grammar, Derivation& derivation) const;

  struct Statement {
    Expression expression;
    std::vector<std::uint32_t> slots;  // per reference: the frame slot it reads
    bool assigns = false;
    std::uint32_t target = 0;  // the slot written
    ValueType target_type = ValueType::integer;
    std::string text;  // as written, for reasons
  };
  struct CompiledRule {
    std::vector<std::uint32_t> offset;  // slot of each position's first attribute; offset[n+1] = size
    std::vector<Value> blank;           // a frame's slots before anything runs (initial values)
    std::vector<std::vector<Statement>>
        at;  // per time point: 0 enter, 2k-1 before(k), 2k after(k), 2n+1 exit
  };

 private:
  Verdict run(const CompiledRule& rule, std::size_t time, Frame& frame) const;

  std::vector<std::vector<AttributeInfo>> attributes_;  // per symbol
  std::vector<CompiledRule> rules_;
};

}  // namespace mpseq::grammar
