#pragma once
// The search over derivations behind every mode. A partial derivation is an attribute state plus
// the symbols still to evaluate (a persistent list in an arena), so both the depth-first search of
// sample mode (the paper's weighted random order with backtracking into the next result of an
// earlier nonterminal) and the best-first search of most_probable/top_k run on an explicit stack or
// heap: no recursion, however deep the derivation.
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/core/random.hpp"
#include "engine/evaluation/attribute_state.hpp"
#include "engine/evaluation/budget.hpp"
#include "engine/evaluation/explanation.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/evaluation/result.hpp"
#include "engine/evaluation/terminal_scheme.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::evaluation {

// What the search reads, fixed for one request.
struct SearchModel {
  const grammar::Grammar& grammar;
  const primitives::Library& library;
  const Request& request;
  primitives::ReachOptions reach;
  std::vector<TerminalModel> terminals;  // per symbol (empty primitive for nonterminals)
  std::vector<grammar::SymbolId> roots;  // start symbols, tried in this order
  primitives::AdaptationCache* adaptations = nullptr;  // Control::adaptations
};

class Search {
 public:
  enum class Outcome { found, exhausted, stopped };

  Search(const SearchModel& model, Budget& budget, Explanation& explanation, Stats& stats);

  // The first producible derivation in the weighted random order drawn from `rng` (sample mode).
  Outcome first(Random& rng, Sequence& out);
  // The k most probable producible derivations with distinct terminal sequences, best first.
  Outcome best(std::size_t k, std::vector<Sequence>& out);

  // True when the recursion bound cut some derivation (so "nothing found" is not a proof).
  bool depth_cut() const { return depth_cut_; }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  struct Cell {
    grammar::SymbolId symbol;
    std::uint32_t node;  // enter event of the enclosing nonterminal (the closed one, for exits)
    std::uint32_t depth;
    std::uint32_t next;
    bool exit;  // marks the end of `node`'s right-hand side
  };
  struct Event {
    enum class Kind : std::uint8_t { enter, terminal, exit };
    Kind kind;
    std::uint32_t prev;
    std::uint32_t node;  // enter/terminal: the parent's enter event; exit: the node closed
    grammar::SymbolId symbol;
    grammar::RuleId rule;
    std::uint32_t step;    // terminal: index into steps_
    AttributeState state;  // enter/terminal: in; exit: out
    std::vector<grammar::Value> values{};  // exit: the node's user attribute values
    std::uint32_t path_cell = kNone;        // enter: this node's cell in path_cells_
  };
  // The symbol path of every node ever entered, append-only (backtracking never erases it), so an
  // explanation can keep a path as a cell index and spell it out once at the end: spelling it out at
  // each failure would cost the depth every time, quadratic in the length of a recursion.
  struct PathCell {
    grammar::SymbolId symbol;
    std::uint32_t parent;
  };
  struct StepRecord {
    TerminalRun run;
    AttributeState out;
  };
  struct Partial {
    AttributeState state;
    std::uint32_t cont = kNone;
    std::uint32_t last = kNone;
    std::uint32_t steps = 0;
    std::optional<grammar::SymbolId> last_terminal;
    double logp = 0.0;
  };
  struct Choice {
    Partial base;  // at the nonterminal, its cell still at the head of base.cont
    std::vector<grammar::RuleId> left;
    bool root = false;
    std::size_t cells_mark = 0, events_mark = 0, steps_mark = 0;
  };
  enum class Advance { choice, failed, complete, stopped };
  enum class Next { tried, empty, stopped };

  void reset();
  Advance advance(Partial& p);
  // User attributes: whether `rule` may expand the nonterminal at the head of base.cont (its entry
  // conditions, on the inherited values), and the frame it starts with.
  bool enter(const Partial& base, grammar::RuleId rule, grammar::AttributeProgram::Frame* frame);
  void prune(const Partial& base, std::vector<grammar::RuleId>& rules);
  bool attribute_check(const grammar::AttributeProgram::Verdict& verdict, grammar::SymbolId symbol,
                       const Partial& p, std::uint32_t node);
  Partial expand(const Partial& base, grammar::RuleId rule);
  Partial start(const Partial& root, grammar::SymbolId symbol);
  Next try_next(Choice& choice, Random& rng, Partial& out);
  // The path from the root to `leaf` under the node entered by event `node`, as a closure that stays
  // valid until the search is destroyed (Explanation calls it after the search).
  SymbolPath path(std::uint32_t node, grammar::SymbolId leaf) const;
  std::vector<grammar::SymbolId> terminals_of(const Partial& p) const;
  Sequence extract(const Partial& p) const;

  const SearchModel& model_;
  const grammar::AttributeProgram* program_;  // null for a plain grammar
  Budget& budget_;
  Explanation& explanation_;
  Stats& stats_;
  bool keep_conditioned_ = true;  // best-first holds many partials: rebuild steps from recipes instead
  bool depth_cut_ = false;
  std::vector<Cell> cells_;
  std::vector<Event> events_;
  std::vector<StepRecord> steps_;
  std::vector<PathCell> path_cells_;
};

}  // namespace mpseq::evaluation
