#include "engine/evaluation/sequence_scheme.hpp"

#include <utility>

namespace mpseq::evaluation {

derivation::TerminalVerdict SequenceScheme::run(grammar::SymbolId terminal, AttributeState& state,
                                                TerminalRun& run, const derivation::Place& place) {
  if (!budget_.spend()) return derivation::TerminalVerdict::stopped;
  const TerminalOutcome outcome = run_terminal(model_.terminals[terminal], terminal, model_.request,
                                               model_.reach, model_.adaptations, state, run);
  stats_.conditionings += outcome.conditionings;
  if (outcome.miss) explanation_.viapoint_missed(terminal, *outcome.miss);
  if (!outcome.ok) {
    explanation_.terminal_failed(terminal, outcome.failure, place.steps, place.last_terminal, place.path());
    return derivation::TerminalVerdict::failed;
  }
  run.step.primitive = model_.grammar.terminal(terminal).primitive;
  if (!keep_conditioned_) run.step.conditioned.reset();
  return derivation::TerminalVerdict::ok;
}

bool SequenceScheme::accept(const AttributeState& state, const derivation::Place& place) {
  if (state.viapoints_used >= model_.request.viapoints.size()) return true;
  explanation_.viapoints_left(state.viapoints_used, place.steps, place.path());
  return false;
}

Sequence extract(const SequenceSearch& search, const SequenceSearch::Partial& found,
                 const SequenceModel& model) {
  using Event = SequenceSearch::Event;
  const auto& request = model.request;
  Sequence seq;
  // Enter event -> tree index, for the events on this chain (one lookup table, not a node per entry).
  std::vector<std::uint32_t> node_of(search.event_count(), derivation::kNoIndex);
  const std::vector<std::uint32_t> chain = search.chain(found);
  seq.tree.reserve(chain.size());
  for (std::uint32_t e : chain) {
    const Event& ev = search.event(e);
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
      const grammar::Rule& rule = model.grammar.rule(ev.rule);
      node.rule = ev.rule;
      node.p = rule.p;
      seq.probability *= rule.p;
      node_of[e] = index;
    } else {
      const auto& record = search.step(ev);
      node.terminal = true;
      node.out = record.out.summary(request);
      node.step = static_cast<int>(seq.steps.size());
      seq.terminals.push_back(ev.symbol);
      Step step = record.step.step;
      const TerminalModel& terminal = model.terminals[ev.symbol];
      if (!step.conditioned) {
        auto rebuilt = replay(terminal, record.step.recipe, model.adaptations);
        if (rebuilt) step.conditioned = std::move(rebuilt).value();
      }
      const Options& o = request.options;
      if (step.conditioned && !o.trajectory_phases.empty())
        step.trajectory = step.conditioned->trajectory_at(o.trajectory_phases);
      else if (step.conditioned && o.trajectory_samples > 0)
        step.trajectory = primitives::trajectory(
            model.adaptations,
            model.adaptations ? identity_of(terminal, record.step.recipe) : primitives::PrimitiveKey{},
            step.conditioned, o.trajectory_samples);
      seq.steps.push_back(std::move(step));
    }
    seq.tree.push_back(std::move(node));
    if (ev.node != derivation::kNoIndex) seq.tree.at(node_of.at(ev.node)).children.push_back(index);
  }
  return seq;
}

}  // namespace mpseq::evaluation
