#pragma once
// The sequence evaluation as the search over derivations (derivation/search.hpp) with the
// movement-primitive scheme at every terminal: a terminal runs scheme (10) (terminal_scheme.hpp) on
// the attribute state, within the request's budget; a complete derivation must have passed every
// via-point; every failure goes to the explanation.
#include <vector>

#include "engine/derivation/search.hpp"
#include "engine/evaluation/attribute_state.hpp"
#include "engine/evaluation/budget.hpp"
#include "engine/evaluation/explanation.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/evaluation/result.hpp"
#include "engine/evaluation/terminal_scheme.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::evaluation {

// What the scheme reads, fixed for one request.
struct SequenceModel {
  const grammar::Grammar& grammar;
  const Request& request;
  primitives::ReachOptions reach;
  std::vector<TerminalModel> terminals;                // per symbol (empty primitive for nonterminals)
  primitives::AdaptationCache* adaptations = nullptr;  // Control::adaptations
};

class SequenceScheme {
 public:
  using State = AttributeState;
  using Step = TerminalRun;

  // `keep_conditioned`: whether steps hold their conditioned primitive; best-first holds many partial
  // derivations at once, so it rebuilds the primitives of the ones it returns from their recipes.
  SequenceScheme(const SequenceModel& model, Budget& budget, Explanation& explanation, Stats& stats,
                 bool keep_conditioned)
      : model_(model),
        budget_(budget),
        explanation_(explanation),
        stats_(stats),
        keep_conditioned_(keep_conditioned) {}

  bool spend() { return budget_.spend(); }
  derivation::TerminalVerdict run(grammar::SymbolId terminal, AttributeState& state, TerminalRun& run,
                                  const derivation::Place& place);
  // The start asserts: producible (the search got here) and every via-point passed.
  bool accept(const AttributeState& state, const derivation::Place& place);
  void attribute_failed(grammar::SymbolId symbol, const std::string& reason, const derivation::Place& place) {
    explanation_.attribute_failed(symbol, reason, place.steps, place.path());
  }
  void depth_cut(grammar::SymbolId nonterminal, const derivation::Place& place) {
    explanation_.depth_cut(nonterminal, place.steps, place.path());
  }

 private:
  const SequenceModel& model_;
  Budget& budget_;
  Explanation& explanation_;
  Stats& stats_;
  bool keep_conditioned_;
};

using SequenceSearch = derivation::Search<SequenceScheme>;

// The sequence of a complete derivation: its steps (conditioned primitives rebuilt where the search
// dropped them, trajectories sampled) and its parse tree with the attribute values at each node.
Sequence extract(const SequenceSearch& search, const SequenceSearch::Partial& found,
                 const SequenceModel& model);

}  // namespace mpseq::evaluation
