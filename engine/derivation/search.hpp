#pragma once
// The search over derivations (the paper's §II-C), once for every caller: a top-down, left-to-right
// pass that threads attribute values through the tree, where a nonterminal's rules are tried in a
// weighted random order without replacement and a dead end backtracks to the most recent choice with
// rules left (chronological backtracking), or, for most_probable/top_k, a best-first search by
// derivation probability. What a terminal does is the Scheme's: the sequence evaluation runs the
// movement-primitive scheme (10) there (evaluation/sequence_scheme.hpp); the PCFG sampler with user
// attributes runs nothing (derivation/sampler.cpp). User attributes (grammar::AttributeProgram) are
// checked here, for both.
//
// A partial derivation is a scheme state, the frames of the open nonterminals and the symbols still to
// evaluate (a persistent list of cells in an arena), so both searches run on an explicit stack or heap:
// no recursion, however deep the derivation. The events of a derivation (enter a rule, run a terminal,
// exit a rule) are a backward-linked chain in another arena; backtracking truncates both arenas.
//
// A Scheme provides:
//   using State = ...;  // threaded left to right through the terminals, copied into every event
//   using Step = ...;   // what a terminal run keeps for the result
//   bool spend();       // a rule choice is about to be tried; false stops the search
//   TerminalVerdict run(SymbolId terminal, State& state, Step& step, const Place& place);
//   bool accept(const State& state, const Place& place);  // a complete derivation
//   void attribute_failed(SymbolId symbol, const std::string& reason, const Place& place);
//   void depth_cut(SymbolId nonterminal, const Place& place);
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/random.hpp"
#include "engine/derivation/weighted_draw.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/grammar.hpp"

namespace mpseq::derivation {

// The symbol path of a failure, from the root to the failing symbol, spelt out only when called: it
// stays callable as long as the search that made it.
using SymbolPath = std::function<std::vector<std::string>()>;

// How rule choices consume the random stream (sample mode).
enum class Draw {
  // One uniform per rule choice, rules of probability 0 left out: a grammar whose conditions never
  // fail draws exactly the sentences of the plain PCFG sampler.
  every_choice,
  // A uniform only where rules with weight are left to choose between; rules of probability 0 take
  // part, after every rule with weight.
  between_alternatives,
};

struct SearchOptions {
  std::size_t max_depth = 64;  // nonterminal levels (the root is level 1); deeper is cut
  std::size_t max_nodes = std::numeric_limits<std::size_t>::max();  // nodes of one tree; more stops
  Draw draw = Draw::between_alternatives;
};

struct SearchStats {
  std::uint64_t backtracks = 0;   // dead ends abandoned for the next alternative
  std::uint64_t derivations = 0;  // complete derivations offered to Scheme::accept
  std::uint32_t deepest = 0;      // deepest tree level reached
};

enum class TerminalVerdict { ok, failed, stopped };

// The symbol path of every node ever entered, append-only (backtracking never erases it), so an
// explanation can keep a path as a cell index and spell it out once at the end: spelling it out at
// each failure would cost the depth every time, quadratic in the length of a recursion.
struct PathCell {
  grammar::SymbolId symbol;
  std::uint32_t parent;
};

inline constexpr std::uint32_t kNoIndex = 0xffffffffu;

// Where in a derivation a terminal runs, a check fails or a derivation completes.
struct Place {
  std::uint32_t steps = 0;                         // terminals run before
  std::optional<grammar::SymbolId> last_terminal;  // the last of them
  const grammar::Grammar* grammar = nullptr;
  const std::vector<PathCell>* cells = nullptr;
  std::uint32_t cell = kNoIndex;  // the enclosing node's path cell
  grammar::SymbolId leaf = 0;     // the symbol at hand

  SymbolPath path() const {
    return [grammar = grammar, cells = cells, cell = cell, leaf = leaf] {
      std::vector<std::string> names{grammar->symbol_name(leaf)};
      for (std::uint32_t c = cell; c != kNoIndex; c = (*cells)[c].parent)
        names.push_back(grammar->symbol_name((*cells)[c].symbol));
      std::reverse(names.begin(), names.end());
      return names;
    };
  }
};

template <class Scheme>
class Search {
 public:
  using State = typename Scheme::State;
  using Step = typename Scheme::Step;
  enum class Outcome { found, exhausted, stopped };

  struct Event {
    enum class Kind : std::uint8_t { enter, terminal, exit };
    Kind kind;
    std::uint32_t prev;
    std::uint32_t node;  // enter/terminal: the parent's enter event; exit: the node closed
    grammar::SymbolId symbol;
    grammar::RuleId rule;
    std::uint32_t step;                    // terminal: index into steps_
    State state;                           // enter/terminal: in; exit: out
    std::vector<grammar::Value> values{};  // exit: the node's user attribute values
    std::uint32_t path_cell = kNoIndex;    // enter: this node's cell in path_cells_
  };
  struct StepRecord {
    Step step;
    State out;
  };
  // A partial derivation; complete when nothing is left to evaluate (cont == kNoIndex).
  struct Partial {
    State state;
    std::vector<grammar::AttributeProgram::Frame> frames;  // the open nonterminals', root first
    std::uint32_t cont = kNoIndex;
    std::uint32_t last = kNoIndex;
    std::uint32_t steps = 0;
    std::optional<grammar::SymbolId> last_terminal;
    grammar::SymbolId root = 0;
    std::size_t nodes = 1;  // of its tree
    double logp = 0.0;
  };

  // One search serves many calls (its arenas are reused); a call's `roots` are tried in their order,
  // and the log probability of its derivations starts at `log_start`.
  Search(const grammar::Grammar& grammar, const SearchOptions& options, Scheme& scheme)
      : grammar_(grammar), program_(grammar.attributes()), options_(options), scheme_(scheme) {}

  // The first accepted derivation in the weighted random order drawn from `rng` (sample mode). `out`
  // and its events stay valid until the next call.
  Outcome first(Random& rng, std::span<const grammar::SymbolId> roots, const State& initial, Partial& out,
                double log_start = 0.0) {
    reset();
    auto& choices = choices_;
    choices.clear();
    {
      Choice root;
      root.base = initial_partial(initial, log_start);
      root.left.assign(roots.begin(), roots.end());
      root.root = true;
      choices.push_back(std::move(root));
    }
    Partial cur;
    if (try_next(choices.back(), rng, cur) != Next::tried) return Outcome::exhausted;
    for (;;) {
      const Advance a = advance(cur);
      if (a == Advance::stopped) return Outcome::stopped;
      if (a == Advance::complete) {
        out = std::move(cur);
        return Outcome::found;
      }
      if (a == Advance::choice) {
        Choice choice;
        for (grammar::RuleId r : grammar_.rules_of(cells_[cur.cont].symbol)) {
          if (options_.draw == Draw::every_choice && !(grammar_.rule(r).p > 0.0)) continue;
          if (program_) {
            grammar::AttributeProgram::Frame frame;
            if (!enter(cur, r, frame)) continue;  // pruned before any draw
            choice.frames.push_back(std::move(frame));
          }
          choice.left.push_back(r);
        }
        choice.base = std::move(cur);
        choice.cells_mark = cells_.size();
        choice.events_mark = events_.size();
        choice.steps_mark = steps_.size();
        choices.push_back(std::move(choice));
        const Next next = try_next(choices.back(), rng, cur);
        if (next == Next::stopped) return Outcome::stopped;
        if (next == Next::tried) continue;
        choices.pop_back();
      }
      // A dead end: resume the most recent choice that has alternatives left.
      ++stats_.backtracks;
      for (;;) {
        if (choices.empty()) return Outcome::exhausted;
        const Next next = try_next(choices.back(), rng, cur);
        if (next == Next::stopped) return Outcome::stopped;
        if (next == Next::tried) break;
        choices.pop_back();
      }
    }
  }

  // The k most probable accepted derivations with distinct terminal sequences, best first.
  Outcome best(std::size_t k, std::span<const grammar::SymbolId> roots, const State& initial,
               std::vector<Partial>& out) {
    reset();
    struct Entry {
      double logp;
      std::uint64_t seq;
      Partial partial;
    };
    // Highest probability first; among equals the one queued first, so the order is reproducible.
    auto lower = [](const Entry& a, const Entry& b) {
      return a.logp < b.logp || (a.logp == b.logp && a.seq > b.seq);
    };
    std::vector<Entry> heap;
    std::uint64_t seq = 0;
    auto push = [&](Partial p) {
      const double logp = p.logp;
      heap.push_back(Entry{logp, seq++, std::move(p)});
      std::push_heap(heap.begin(), heap.end(), lower);
    };
    const Partial root = initial_partial(initial, 0.0);
    for (grammar::SymbolId s : roots) push(start(root, s));
    std::set<std::vector<grammar::SymbolId>> seen;
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), lower);
      Partial p = std::move(heap.back().partial);
      heap.pop_back();
      const Advance a = advance(p);
      if (a == Advance::stopped) return Outcome::stopped;
      if (a == Advance::failed) {
        ++stats_.backtracks;
        continue;
      }
      if (a == Advance::complete) {
        // Probabilities only fall as a derivation grows, so the first complete one popped is the best
        // of all that remain; the first derivation of a terminal sequence is its most probable.
        if (seen.insert(terminals(p)).second) {
          out.push_back(std::move(p));
          if (out.size() >= k) return Outcome::found;
        }
        continue;
      }
      for (grammar::RuleId r : grammar_.rules_of(cells_[p.cont].symbol)) {
        if (!scheme_.spend()) return Outcome::stopped;
        grammar::AttributeProgram::Frame frame;
        if (program_ && !enter(p, r, frame)) continue;
        if (!fits(p, r)) return Outcome::stopped;
        push(expand(p, r, std::move(frame)));
      }
    }
    return Outcome::exhausted;
  }

  // True when the depth bound cut some derivation (so "nothing found" is not a proof).
  bool depth_cut() const { return depth_cut_; }
  // True when a derivation would have grown beyond max_nodes (the search stopped there).
  bool size_cut() const { return size_cut_; }
  const SearchStats& stats() const { return stats_; }
  const grammar::Grammar& grammar() const { return grammar_; }
  // Drops the symbol paths of earlier calls, for a caller that keeps no Place::path() between calls.
  void forget_paths() { path_cells_.clear(); }

  // The events of a derivation, root first, as indices for event().
  std::vector<std::uint32_t> chain(const Partial& p) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t e = p.last; e != kNoIndex; e = events_[e].prev) out.push_back(e);
    std::reverse(out.begin(), out.end());
    return out;
  }
  const Event& event(std::uint32_t index) const { return events_[index]; }
  const StepRecord& step(const Event& terminal) const { return steps_[terminal.step]; }
  std::size_t event_count() const { return events_.size(); }

  // The terminals of a partial derivation, left to right.
  std::vector<grammar::SymbolId> terminals(const Partial& p) const {
    std::vector<grammar::SymbolId> out;
    for (std::uint32_t e = p.last; e != kNoIndex; e = events_[e].prev)
      if (events_[e].kind == Event::Kind::terminal) out.push_back(events_[e].symbol);
    std::reverse(out.begin(), out.end());
    return out;
  }

 private:
  struct Cell {
    grammar::SymbolId symbol;
    std::uint32_t node;  // enter event of the enclosing nonterminal (the closed one, for exits)
    std::uint32_t depth;
    std::uint32_t next;
    bool exit;  // marks the end of `node`'s right-hand side
  };
  struct Choice {
    Partial base;  // at the nonterminal, its cell still at the head of base.cont
    std::vector<grammar::RuleId> left;
    std::vector<grammar::AttributeProgram::Frame> frames;  // per rule left, entered (user attributes)
    bool root = false;
    std::size_t cells_mark = 0, events_mark = 0, steps_mark = 0;
  };
  enum class Advance { choice, failed, complete, stopped };
  enum class Next { tried, empty, stopped };

  void reset() {
    cells_.clear();
    events_.clear();
    steps_.clear();  // path_cells_ stay: an explanation may still read paths of earlier draws
  }

  static Partial initial_partial(const State& initial, double log_start) {
    Partial p;
    p.state = initial;
    p.logp = log_start;
    return p;
  }

  Place place(const Partial& p, std::uint32_t node, grammar::SymbolId leaf) const {
    const std::uint32_t cell = node == kNoIndex ? kNoIndex : events_[node].path_cell;
    return Place{p.steps, p.last_terminal, &grammar_, &path_cells_, cell, leaf};
  }

  bool attribute_check(const grammar::AttributeProgram::Verdict& verdict, grammar::SymbolId symbol,
                       const Partial& p, std::uint32_t node) {
    if (verdict.ok) return true;
    scheme_.attribute_failed(symbol, verdict.reason, place(p, node, symbol));
    return false;
  }

  // User attributes: whether `rule` may expand the nonterminal at the head of p.cont (its entry
  // conditions, on the inherited values), and the frame it starts with.
  bool enter(const Partial& p, grammar::RuleId rule, grammar::AttributeProgram::Frame& frame) {
    const Cell& c = cells_[p.cont];
    const auto verdict = p.frames.empty()
                             ? program_->enter(rule, program_->root_values(c.symbol), frame)
                             : program_->enter(rule, program_->child_values(p.frames.back()), frame);
    return attribute_check(verdict, c.symbol, p, c.node);
  }

  bool fits(const Partial& p, grammar::RuleId rule) {
    if (p.nodes + grammar_.rule(rule).rhs.size() <= options_.max_nodes) return true;
    size_cut_ = true;
    return false;
  }

  Advance advance(Partial& p) {
    for (;;) {
      if (p.cont == kNoIndex) {
        ++stats_.derivations;
        return scheme_.accept(p.state, place(p, kNoIndex, p.root)) ? Advance::complete : Advance::failed;
      }
      const Cell c = cells_[p.cont];
      stats_.deepest = std::max(stats_.deepest, c.depth);
      if (c.exit) {
        std::vector<grammar::Value> values;
        if (program_) {
          auto& frames = p.frames;
          if (!attribute_check(program_->exit(frames.back()), c.symbol, p, events_[c.node].node))
            return Advance::failed;
          const auto own = program_->node_values(frames.back());
          values.assign(own.begin(), own.end());
          frames.pop_back();
          const std::uint32_t parent = events_[c.node].node;
          if (!frames.empty() && !attribute_check(program_->after_child(frames.back(), values),
                                                  events_[parent].symbol, p, events_[parent].node))
            return Advance::failed;
        }
        events_.push_back(
            Event{Event::Kind::exit, p.last, c.node, c.symbol, 0, 0, p.state, std::move(values)});
        p.last = static_cast<std::uint32_t>(events_.size() - 1);
        p.cont = c.next;
        continue;
      }
      // User attributes: the parent assigns this child's inherited values before it starts.
      if (program_ && !p.frames.empty() &&
          !attribute_check(program_->before_child(p.frames.back()), events_[c.node].symbol, p,
                           events_[c.node].node))
        return Advance::failed;
      if (grammar_.is_nonterminal(c.symbol)) {
        if (c.depth > options_.max_depth) {
          depth_cut_ = true;
          scheme_.depth_cut(c.symbol, place(p, c.node, c.symbol));
          return Advance::failed;
        }
        return Advance::choice;
      }
      State next = p.state;
      Step step{};
      const TerminalVerdict verdict = scheme_.run(c.symbol, next, step, place(p, c.node, c.symbol));
      if (verdict == TerminalVerdict::stopped) return Advance::stopped;
      if (verdict == TerminalVerdict::failed) return Advance::failed;
      steps_.push_back(StepRecord{std::move(step), next});
      events_.push_back(Event{Event::Kind::terminal,
                              p.last,
                              c.node,
                              c.symbol,
                              0,
                              static_cast<std::uint32_t>(steps_.size() - 1),
                              std::move(p.state),
                              {}});
      p.state = std::move(next);
      if (program_ && !p.frames.empty() &&
          !attribute_check(program_->after_child(p.frames.back(), {}), events_[c.node].symbol, p,
                           events_[c.node].node))
        return Advance::failed;
      p.last = static_cast<std::uint32_t>(events_.size() - 1);
      p.cont = c.next;
      ++p.steps;
      p.last_terminal = c.symbol;
    }
  }

  Partial expand(const Partial& base, grammar::RuleId rule_id, grammar::AttributeProgram::Frame frame) {
    const Cell c = cells_[base.cont];
    const grammar::Rule& rule = grammar_.rule(rule_id);
    Partial child;
    child.state = base.state;
    if (program_) {
      child.frames.reserve(base.frames.size() + 1);  // one allocation, not a copy and a regrowth
      child.frames.insert(child.frames.end(), base.frames.begin(), base.frames.end());
      child.frames.push_back(std::move(frame));
    }
    child.steps = base.steps;
    child.last_terminal = base.last_terminal;
    child.root = base.root;
    child.nodes = base.nodes;
    child.logp = base.logp;
    events_.push_back(Event{Event::Kind::enter, base.last, c.node, c.symbol, rule_id, 0, base.state, {}});
    const auto e = static_cast<std::uint32_t>(events_.size() - 1);
    path_cells_.push_back(PathCell{c.symbol, c.node == kNoIndex ? kNoIndex : events_[c.node].path_cell});
    events_[e].path_cell = static_cast<std::uint32_t>(path_cells_.size() - 1);
    cells_.push_back(Cell{c.symbol, e, c.depth, c.next, true});
    auto cont = static_cast<std::uint32_t>(cells_.size() - 1);
    for (auto it = rule.rhs.rbegin(); it != rule.rhs.rend(); ++it) {
      cells_.push_back(Cell{*it, e, c.depth + 1, cont, false});
      cont = static_cast<std::uint32_t>(cells_.size() - 1);
    }
    child.cont = cont;
    child.last = e;
    child.nodes += rule.rhs.size();
    child.logp += std::log(rule.p);
    return child;
  }

  Partial start(const Partial& root, grammar::SymbolId symbol) {
    Partial p = root;
    p.root = symbol;
    cells_.push_back(Cell{symbol, kNoIndex, 1, kNoIndex, false});
    p.cont = static_cast<std::uint32_t>(cells_.size() - 1);
    return p;
  }

  Next try_next(Choice& choice, Random& rng, Partial& out) {
    if (choice.left.empty()) return Next::empty;
    // Everything made after the choice belongs to the abandoned alternative.
    cells_.erase(cells_.begin() + static_cast<std::ptrdiff_t>(choice.cells_mark), cells_.end());
    events_.erase(events_.begin() + static_cast<std::ptrdiff_t>(choice.events_mark), events_.end());
    steps_.erase(steps_.begin() + static_cast<std::ptrdiff_t>(choice.steps_mark), steps_.end());
    if (choice.root) {
      const grammar::SymbolId s = choice.left.front();
      choice.left.erase(choice.left.begin());
      out = start(choice.base, s);
      return Next::tried;
    }
    if (!scheme_.spend()) return Next::stopped;
    // Draw without replacement, each draw proportional to p among the rules left (§II-C).
    std::size_t pick = 0;
    if (options_.draw == Draw::every_choice || choice.left.size() > 1)
      if (total_weight(grammar_, choice.left) > 0.0)
        pick = weighted_pick(grammar_, choice.left, rng.uniform());
    const grammar::RuleId rule = choice.left[pick];
    grammar::AttributeProgram::Frame frame;
    if (program_) {
      frame = std::move(choice.frames[pick]);
      choice.frames.erase(choice.frames.begin() + static_cast<std::ptrdiff_t>(pick));
    }
    choice.left.erase(choice.left.begin() + static_cast<std::ptrdiff_t>(pick));
    if (!fits(choice.base, rule)) return Next::stopped;
    out = expand(choice.base, rule, std::move(frame));
    return Next::tried;
  }

  const grammar::Grammar& grammar_;
  const grammar::AttributeProgram* program_;  // null for a plain grammar
  SearchOptions options_;
  Scheme& scheme_;
  SearchStats stats_;
  bool depth_cut_ = false;
  bool size_cut_ = false;
  std::vector<Cell> cells_;
  std::vector<Event> events_;
  std::vector<StepRecord> steps_;
  std::vector<PathCell> path_cells_;
  std::vector<Choice> choices_;  // first()'s, kept for their storage
};

}  // namespace mpseq::derivation
