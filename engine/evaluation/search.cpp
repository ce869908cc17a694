#include "engine/evaluation/search.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace mpseq::evaluation {

Search::Search(const SearchModel& model, Budget& budget, Explanation& explanation, Stats& stats)
    : model_(model),
      program_(model.grammar.attributes()),
      budget_(budget),
      explanation_(explanation),
      stats_(stats) {}

bool Search::attribute_check(const grammar::AttributeProgram::Verdict& verdict, grammar::SymbolId symbol,
                             const Partial& p, std::uint32_t node) {
  if (verdict.ok) return true;
  explanation_.attribute_failed(symbol, verdict.reason, p.steps, path(node, symbol));
  return false;
}

bool Search::enter(const Partial& base, grammar::RuleId rule, grammar::AttributeProgram::Frame* frame) {
  const Cell& c = cells_[base.cont];
  grammar::AttributeProgram::Frame local;
  grammar::AttributeProgram::Frame& out = frame ? *frame : local;
  const auto& frames = base.state.frames;
  grammar::AttributeProgram::Verdict verdict;
  if (frames.empty()) {
    const auto root = program_->root_values(c.symbol);
    verdict = program_->enter(rule, root, out);
  } else {
    verdict = program_->enter(rule, program_->child_values(frames.back()), out);
  }
  return attribute_check(verdict, c.symbol, base, c.node);
}

// A rule whose entry conditions fail is pruned before it expands (and before any draw).
void Search::prune(const Partial& base, std::vector<grammar::RuleId>& rules) {
  if (!program_) return;
  rules.erase(std::remove_if(rules.begin(), rules.end(), [&](grammar::RuleId r) { return !enter(base, r, nullptr); }),
              rules.end());
}

void Search::reset() {
  cells_.clear();
  events_.clear();
  steps_.clear();  // path_cells_ stay: the explanation may still read paths of earlier draws
}

SymbolPath Search::path(std::uint32_t node, grammar::SymbolId leaf) const {
  const std::uint32_t cell = node == kNone ? kNone : events_[node].path_cell;
  return [this, cell, leaf] {
    std::vector<std::string> names{model_.grammar.symbol_name(leaf)};
    for (std::uint32_t c = cell; c != kNone; c = path_cells_[c].parent)
      names.push_back(model_.grammar.symbol_name(path_cells_[c].symbol));
    std::reverse(names.begin(), names.end());
    return names;
  };
}

Search::Advance Search::advance(Partial& p) {
  const auto& grammar = model_.grammar;
  const auto& request = model_.request;
  for (;;) {
    if (p.cont == kNone) {
      // The start asserts: producible (we got here) and every via-point passed.
      ++stats_.derivations;
      if (p.state.viapoints_used < request.viapoints.size()) {
        std::uint32_t e = p.last;  // the root: walked once per complete derivation, as long as it
        while (e != kNone && events_[e].prev != kNone) e = events_[e].prev;
        explanation_.viapoints_left(p.state.viapoints_used, p.steps,
                                    [root = e == kNone ? std::vector<std::string>{}
                                                       : std::vector<std::string>{grammar.symbol_name(events_[e].symbol)}] {
                                      return root;
                                    });
        return Advance::failed;
      }
      return Advance::complete;
    }
    const Cell c = cells_[p.cont];
    stats_.deepest = std::max(stats_.deepest, c.depth);
    if (c.exit) {
      std::vector<grammar::Value> values;
      if (program_) {
        auto& frames = p.state.frames;
        if (!attribute_check(program_->exit(frames.back()), c.symbol, p, events_[c.node].node))
          return Advance::failed;
        const auto own = program_->node_values(frames.back());
        values.assign(own.begin(), own.end());
        frames.pop_back();
        if (!frames.empty() &&
            !attribute_check(program_->after_child(frames.back(), values),
                             events_[events_[c.node].node].symbol, p, events_[events_[c.node].node].node))
          return Advance::failed;
      }
      events_.push_back(Event{Event::Kind::exit, p.last, c.node, c.symbol, 0, 0, p.state, std::move(values)});
      p.last = static_cast<std::uint32_t>(events_.size() - 1);
      p.cont = c.next;
      continue;
    }
    // User attributes: the parent assigns this child's inherited values before it starts.
    if (program_ && !p.state.frames.empty() &&
        !attribute_check(program_->before_child(p.state.frames.back()), events_[c.node].symbol, p,
                         events_[c.node].node))
      return Advance::failed;
    if (grammar.is_nonterminal(c.symbol)) {
      if (c.depth > request.options.max_depth) {
        depth_cut_ = true;
        explanation_.depth_cut(c.symbol, p.steps, path(c.node, c.symbol));
        return Advance::failed;
      }
      return Advance::choice;
    }
    if (!budget_.spend()) return Advance::stopped;
    TerminalRun run;
    AttributeState next = p.state;
    const TerminalOutcome outcome = run_terminal(model_.terminals[c.symbol], c.symbol, request, model_.reach,
                                                 model_.adaptations, next, run);
    stats_.conditionings += outcome.conditionings;
    if (outcome.miss) explanation_.viapoint_missed(c.symbol, *outcome.miss);
    if (!outcome.ok) {
      explanation_.terminal_failed(c.symbol, outcome.failure, p.steps, p.last_terminal, path(c.node, c.symbol));
      return Advance::failed;
    }
    run.step.primitive = grammar.terminal(c.symbol).primitive;
    if (!keep_conditioned_) run.step.conditioned.reset();
    steps_.push_back(StepRecord{std::move(run), next});
    events_.push_back(Event{Event::Kind::terminal, p.last, c.node, c.symbol, 0,
                            static_cast<std::uint32_t>(steps_.size() - 1), std::move(p.state), {}});
    p.state = std::move(next);
    if (program_ && !p.state.frames.empty() &&
        !attribute_check(program_->after_child(p.state.frames.back(), {}), events_[c.node].symbol, p,
                         events_[c.node].node))
      return Advance::failed;
    p.last = static_cast<std::uint32_t>(events_.size() - 1);
    p.cont = c.next;
    ++p.steps;
    p.last_terminal = c.symbol;
  }
}

Search::Partial Search::expand(const Partial& base, grammar::RuleId rule_id) {
  const Cell c = cells_[base.cont];
  const grammar::Rule& rule = model_.grammar.rule(rule_id);
  Partial child = base;
  if (program_) {
    grammar::AttributeProgram::Frame frame;
    enter(base, rule_id, &frame);  // pruned before: the entry conditions hold
    child.state.frames.push_back(std::move(frame));
  }
  events_.push_back(Event{Event::Kind::enter, base.last, c.node, c.symbol, rule_id, 0, base.state, {}});
  const auto e = static_cast<std::uint32_t>(events_.size() - 1);
  path_cells_.push_back(PathCell{c.symbol, c.node == kNone ? kNone : events_[c.node].path_cell});
  events_[e].path_cell = static_cast<std::uint32_t>(path_cells_.size() - 1);
  cells_.push_back(Cell{c.symbol, e, c.depth, c.next, true});
  auto cont = static_cast<std::uint32_t>(cells_.size() - 1);
  for (auto it = rule.rhs.rbegin(); it != rule.rhs.rend(); ++it) {
    cells_.push_back(Cell{*it, e, c.depth + 1, cont, false});
    cont = static_cast<std::uint32_t>(cells_.size() - 1);
  }
  child.cont = cont;
  child.last = e;
  child.logp += std::log(rule.p);
  return child;
}

Search::Partial Search::start(const Partial& root, grammar::SymbolId symbol) {
  Partial p = root;
  cells_.push_back(Cell{symbol, kNone, 1, kNone, false});
  p.cont = static_cast<std::uint32_t>(cells_.size() - 1);
  return p;
}

Search::Next Search::try_next(Choice& choice, Random& rng, Partial& out) {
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
  if (!budget_.spend()) return Next::stopped;
  // Draw without replacement, each draw proportional to p among the rules left (§II-C).
  std::size_t pick = 0;
  if (choice.left.size() > 1) {
    double total = 0.0;
    for (grammar::RuleId r : choice.left) total += model_.grammar.rule(r).p;
    if (total > 0.0) {
      const double u = rng.uniform() * total;
      double acc = 0.0;
      pick = choice.left.size();
      for (std::size_t i = 0; i < choice.left.size(); ++i) {
        acc += model_.grammar.rule(choice.left[i]).p;
        if (u < acc) {
          pick = i;
          break;
        }
      }
      if (pick == choice.left.size())  // rounding at the top end: the last rule with weight
        for (std::size_t i = choice.left.size(); i-- > 0;)
          if (model_.grammar.rule(choice.left[i]).p > 0.0) {
            pick = i;
            break;
          }
    }
  }
  const grammar::RuleId rule = choice.left[pick];
  choice.left.erase(choice.left.begin() + static_cast<std::ptrdiff_t>(pick));
  out = expand(choice.base, rule);
  return Next::tried;
}

Search::Outcome Search::first(Random& rng, Sequence& out) {
  reset();
  keep_conditioned_ = true;
  std::vector<Choice> choices;
  {
    Choice root;
    root.base.state = AttributeState::initial(model_.request);
    root.left = model_.roots;
    root.root = true;
    choices.push_back(std::move(root));
  }
  Partial cur;
  if (try_next(choices.back(), rng, cur) != Next::tried) return Outcome::exhausted;
  for (;;) {
    const Advance a = advance(cur);
    if (a == Advance::stopped) return Outcome::stopped;
    if (a == Advance::complete) {
      out = extract(cur);
      return Outcome::found;
    }
    if (a == Advance::choice) {
      Choice choice;
      const auto rules = model_.grammar.rules_of(cells_[cur.cont].symbol);
      choice.left.assign(rules.begin(), rules.end());
      prune(cur, choice.left);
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

Search::Outcome Search::best(std::size_t k, std::vector<Sequence>& out) {
  reset();
  keep_conditioned_ = false;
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
  Partial root;
  root.state = AttributeState::initial(model_.request);
  for (grammar::SymbolId s : model_.roots) push(start(root, s));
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
      if (seen.insert(terminals_of(p)).second) {
        out.push_back(extract(p));
        if (out.size() >= k) return Outcome::found;
      }
      continue;
    }
    for (grammar::RuleId r : model_.grammar.rules_of(cells_[p.cont].symbol)) {
      if (!budget_.spend()) return Outcome::stopped;
      if (program_ && !enter(p, r, nullptr)) continue;
      push(expand(p, r));
    }
  }
  return Outcome::exhausted;
}

std::vector<grammar::SymbolId> Search::terminals_of(const Partial& p) const {
  std::vector<grammar::SymbolId> out;
  for (std::uint32_t e = p.last; e != kNone; e = events_[e].prev)
    if (events_[e].kind == Event::Kind::terminal) out.push_back(events_[e].symbol);
  std::reverse(out.begin(), out.end());
  return out;
}

Sequence Search::extract(const Partial& p) const {
  const auto& request = model_.request;
  std::vector<std::uint32_t> chain;
  for (std::uint32_t e = p.last; e != kNone; e = events_[e].prev) chain.push_back(e);
  std::reverse(chain.begin(), chain.end());

  Sequence seq;
  seq.tree.reserve(chain.size());
  // Enter event -> tree index, for the events on this chain (one lookup table, not a node per entry).
  std::vector<std::uint32_t> node_of(events_.size(), kNone);
  auto attach = [&](std::uint32_t parent_event, std::uint32_t index) {
    if (parent_event != kNone) seq.tree.at(node_of.at(parent_event)).children.push_back(index);
  };
  for (std::uint32_t e : chain) {
    const Event& ev = events_[e];
    if (ev.kind == Event::Kind::exit) {
      seq.tree[node_of.at(ev.node)].out = ev.state.summary(request);
      seq.tree[node_of.at(ev.node)].values = ev.values;
      continue;
    }
    TreeNode node;
    node.symbol = ev.symbol;
    node.in = ev.state.summary(request);
    const auto index = static_cast<std::uint32_t>(seq.tree.size());
    if (ev.kind == Event::Kind::enter) {
      const grammar::Rule& rule = model_.grammar.rule(ev.rule);
      node.rule = ev.rule;
      node.p = rule.p;
      seq.probability *= rule.p;
      node_of[e] = index;
    } else {
      const StepRecord& record = steps_[ev.step];
      node.terminal = true;
      node.out = record.out.summary(request);
      node.step = static_cast<int>(seq.steps.size());
      seq.terminals.push_back(ev.symbol);
      Step step = record.run.step;
      if (!step.conditioned) {
        auto rebuilt = replay(model_.terminals[ev.symbol].primitive, record.run.recipe, model_.adaptations);
        if (rebuilt) step.conditioned = std::move(rebuilt).value();
      }
      if (step.conditioned && request.options.trajectory_samples > 0)
        step.trajectory =
            primitives::trajectory(model_.adaptations, step.conditioned, request.options.trajectory_samples);
      seq.steps.push_back(std::move(step));
    }
    seq.tree.push_back(std::move(node));
    attach(ev.node, index);
  }
  return seq;
}

}  // namespace mpseq::evaluation
