#pragma once
// The paper's terminal scheme (10), in the order of docs/evaluation.md § The terminal scheme (10),
// each step on the primitive as conditioned by the step before: assert the transition reachable at
// phase 0 and condition on it; for each keyword assert a target is left and reachable at its most
// likely phase, condition, consume; pass the first via-point if reachable; the endpoint becomes the
// transition.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/evaluation/attribute_state.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/evaluation/result.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::evaluation {

// What a request fixes for every terminal: its primitive and which target list each keyword reads.
struct TerminalModel {
  primitives::PrimitivePtr primitive;
  primitives::PrimitiveKey identity;  // what `primitive` is, for the adaptation cache
  std::vector<int> keys;  // per keyword: index into Request::targets, or -1 when the request has none
};

// One conditioning, kept so a step can be rebuilt exactly without holding the primitive.
struct Conditioning {
  primitives::Point point;
  double phase = 0.0;
};

struct TerminalRun {
  Step step;
  std::vector<Conditioning> recipe;
};

struct TerminalFailure {
  Failure::Assertion assertion = Failure::Assertion::reachable_transition;
  int key = -1;    // Request::targets index
  int index = -1;  // position in that list
  primitives::Point point;
  primitives::Reach reach;
  std::string detail;  // conditioning errors
};

// An optional via-point the terminal did not reach (for explanations).
struct ViapointMiss {
  std::uint32_t index = 0;
  primitives::Reach reach;
};

struct TerminalOutcome {
  bool ok = false;
  TerminalFailure failure;
  std::optional<ViapointMiss> miss;
  std::uint64_t conditionings = 0;
};

// Runs scheme (10) for terminal `symbol` from `state`; on success updates `state` and fills `run`.
// Reach and conditioning go through `cache` when it is not null.
TerminalOutcome run_terminal(const TerminalModel& model, grammar::SymbolId symbol, const Request& request,
                             const primitives::ReachOptions& reach, primitives::AdaptationCache* cache,
                             AttributeState& state, TerminalRun& run);

// Rebuilds the conditioned primitive of a step from its recipe (the same operations, so the same bits).
Expected<primitives::PrimitivePtr> replay(const TerminalModel& model, const std::vector<Conditioning>& recipe,
                                          primitives::AdaptationCache* cache = nullptr);

// What the primitive of `model` conditioned by `recipe` is.
primitives::PrimitiveKey identity_of(const TerminalModel& model, const std::vector<Conditioning>& recipe);

}  // namespace mpseq::evaluation
