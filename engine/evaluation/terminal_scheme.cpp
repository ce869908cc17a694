#include "engine/evaluation/terminal_scheme.hpp"

namespace mpseq::evaluation {

namespace {

bool condition_on(primitives::AdaptationCache* cache, primitives::PrimitiveKey& identity,
                  primitives::PrimitivePtr& current, const primitives::Point& point, double phase,
                  TerminalRun& run, TerminalOutcome& outcome) {
  auto next = primitives::condition(cache, identity, current, point, phase);
  ++outcome.conditionings;
  if (!next) {
    outcome.failure.assertion = Failure::Assertion::condition;
    outcome.failure.point = point;
    outcome.failure.detail = next.error().message;
    return false;
  }
  current = std::move(next).value();
  if (cache) identity.condition(point, phase);
  run.recipe.push_back(Conditioning{point, phase});
  return true;
}

}  // namespace

TerminalOutcome run_terminal(const TerminalModel& model, grammar::SymbolId symbol, const Request& request,
                             const primitives::ReachOptions& reach, primitives::AdaptationCache* cache,
                             AttributeState& state, TerminalRun& run) {
  TerminalOutcome outcome;
  run.recipe.clear();
  primitives::PrimitivePtr current = model.primitive;
  // What `current` is; followed only when there is a cache to ask.
  primitives::PrimitiveKey identity = cache ? model.identity : primitives::PrimitiveKey{};

  // 1. Start where the previous primitive ended, so the sequence has no jump in state space.
  const auto start = state.transition;  // kept alive: state.transition is replaced at the end
  const primitives::Point& transition = *start;
  if (transition.size() > 0) {
    const primitives::Reach r = primitives::reach(cache, identity, current, transition, 0.0, reach);
    if (!r.reachable) {
      outcome.failure.assertion = Failure::Assertion::reachable_transition;
      outcome.failure.point = transition;
      outcome.failure.reach = r;
      return outcome;
    }
    if (request.options.condition_on_transition &&
        !condition_on(cache, identity, current, transition, 0.0, run, outcome))
      return outcome;
  }

  // 2. Every keyword consumes the first point left under its key.
  std::vector<Consumed> consumed;
  for (int key : model.keys) {
    if (key < 0 || state.targets_consumed(static_cast<std::size_t>(key)) >=
                       request.targets[static_cast<std::size_t>(key)].points.size()) {
      outcome.failure.assertion = Failure::Assertion::target_present;
      outcome.failure.key = key;
      return outcome;
    }
    const auto& list = request.targets[static_cast<std::size_t>(key)];
    const std::uint32_t index = state.targets_consumed(static_cast<std::size_t>(key));
    const Target& target = list.points[index];
    const primitives::Reach r =
        primitives::reach(cache, identity, current, target.point, std::nullopt, reach);
    if (!r.reachable) {
      outcome.failure.assertion = Failure::Assertion::reachable_target;
      outcome.failure.key = key;
      outcome.failure.index = static_cast<int>(index);
      outcome.failure.point = target.point;
      outcome.failure.reach = r;
      return outcome;
    }
    if (!condition_on(cache, identity, current, target.point, r.phase, run, outcome)) {
      outcome.failure.key = key;
      outcome.failure.index = static_cast<int>(index);
      return outcome;
    }
    consumed.push_back(
        Consumed{Consumed::Kind::target, list.key, target.label, index, target.point, r.phase, r.distance});
    state.consume_target(static_cast<std::size_t>(key));
  }

  // 3. The first via-point is optional: passed when reachable, else left for a later primitive.
  if (state.viapoints_used < request.viapoints.size()) {
    const Target& via = request.viapoints[state.viapoints_used];
    const primitives::Reach r = primitives::reach(cache, identity, current, via.point, std::nullopt, reach);
    if (r.reachable) {
      if (!condition_on(cache, identity, current, via.point, r.phase, run, outcome)) {
        outcome.failure.index = static_cast<int>(state.viapoints_used);
        return outcome;
      }
      consumed.push_back(Consumed{
          Consumed::Kind::viapoint, {}, via.label, state.viapoints_used, via.point, r.phase, r.distance});
      ++state.viapoints_used;
    } else {
      outcome.miss = ViapointMiss{state.viapoints_used, r};
    }
  }

  // 4. The adapted endpoint is where the next primitive starts.
  run.step.terminal = symbol;
  run.step.start = current->startpoint();
  run.step.end = current->endpoint();
  run.step.consumed = std::move(consumed);
  run.step.conditioned = current;
  state.transition = std::make_shared<const primitives::Point>(full_point(run.step.end));
  outcome.ok = true;
  return outcome;
}

Expected<primitives::PrimitivePtr> replay(const TerminalModel& model, const std::vector<Conditioning>& recipe,
                                          primitives::AdaptationCache* cache) {
  primitives::PrimitivePtr current = model.primitive;
  primitives::PrimitiveKey identity = cache ? model.identity : primitives::PrimitiveKey{};
  for (const auto& c : recipe) {
    auto next = primitives::condition(cache, identity, current, c.point, c.phase);
    if (!next) return next.take_error();
    current = std::move(next).value();
    identity.condition(c.point, c.phase);
  }
  return current;
}

primitives::PrimitiveKey identity_of(const TerminalModel& model, const std::vector<Conditioning>& recipe) {
  primitives::PrimitiveKey identity = model.identity;
  for (const auto& c : recipe) identity.condition(c.point, c.phase);
  return identity;
}

}  // namespace mpseq::evaluation
