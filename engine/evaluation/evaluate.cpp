#include "engine/evaluation/evaluate.hpp"

#include <cmath>
#include <deque>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>

#include "engine/evaluation/budget.hpp"
#include "engine/evaluation/compatibility.hpp"
#include "engine/evaluation/explanation.hpp"
#include "engine/evaluation/limits.hpp"
#include "engine/evaluation/sequence_scheme.hpp"

namespace mpseq::evaluation {

const char* to_string(Status status) {
  switch (status) {
    case Status::solved:
      return "solved";
    case Status::unsolvable:
      return "unsolvable";
    case Status::budget_exhausted:
      return "budget_exhausted";
  }
  return "unknown";
}

const char* to_string(Bound bound) {
  switch (bound) {
    case Bound::none:
      return "none";
    case Bound::max_depth:
      return "max_depth";
    case Bound::max_evaluations:
      return "max_evaluations";
    case Bound::deadline:
      return "deadline";
    case Bound::cancelled:
      return "cancelled";
  }
  return "unknown";
}

namespace {

void check_point(const primitives::Point& p, std::size_t dims, const std::string& where,
                 std::vector<Problem>& out) {
  if (p.values.size() != static_cast<Eigen::Index>(p.dims.size())) {
    out.push_back({where, "the point has " + std::to_string(p.dims.size()) + " dimensions but " +
                              std::to_string(p.values.size()) + " values"});
    return;
  }
  for (std::size_t i = 0; i < p.dims.size(); ++i) {
    if (p.dims[i] < 0 || static_cast<std::size_t>(p.dims[i]) >= dims) {
      out.push_back({where, "dimension index " + std::to_string(p.dims[i]) + " is not one of the library's " +
                                std::to_string(dims) + " dimensions"});
      return;
    }
    if (i > 0 && p.dims[i] <= p.dims[i - 1]) {
      out.push_back({where, "dimensions must be given once each, in the library's order"});
      return;
    }
    if (!std::isfinite(p.values[static_cast<Eigen::Index>(i)])) {
      out.push_back({where, "values must be finite numbers"});
      return;
    }
  }
  if (p.noise && !(std::isfinite(*p.noise) && *p.noise >= 0.0))
    out.push_back({where + "/noise", "noise must be a finite number >= 0"});
}

std::vector<grammar::SymbolId> roots_of(const grammar::Grammar& grammar, const Request& request) {
  if (request.start.empty()) return {grammar.start().begin(), grammar.start().end()};
  if (auto s = grammar.find(request.start)) return {*s};
  return {};
}

// Terminals some derivation from the roots can reach: only their keywords must be fillable.
std::vector<grammar::SymbolId> reachable_terminals(const grammar::Grammar& grammar,
                                                   const std::vector<grammar::SymbolId>& roots) {
  std::vector<bool> seen(grammar.symbol_count(), false);
  std::deque<grammar::SymbolId> queue(roots.begin(), roots.end());
  std::vector<grammar::SymbolId> terminals;
  for (auto s : roots) seen[s] = true;
  while (!queue.empty()) {
    const auto s = queue.front();
    queue.pop_front();
    if (grammar.is_terminal(s)) {
      terminals.push_back(s);
      continue;
    }
    for (auto r : grammar.rules_of(s))
      for (auto x : grammar.rule(r).rhs)
        if (!seen[x]) {
          seen[x] = true;
          queue.push_back(x);
        }
  }
  return terminals;
}

}  // namespace

std::vector<Problem> check_options(const Options& o) {
  std::vector<Problem> problems;
  if (!(std::isfinite(o.k_sigma) && o.k_sigma > 0.0))
    problems.push_back({"/options/k_sigma", "must be a number > 0"});
  if (o.max_depth < 1) problems.push_back({"/options/max_depth", "must be at least 1"});
  if (o.max_evaluations < 1) problems.push_back({"/options/max_evaluations", "must be at least 1"});
  if (!(std::isfinite(o.deadline_ms) && o.deadline_ms > 0.0))
    problems.push_back({"/options/deadline_ms", "must be a number of milliseconds > 0"});
  if (o.trajectory_samples < 0 ||
      static_cast<std::size_t>(o.trajectory_samples) > limits::kMaxTrajectoryPhases)
    problems.push_back({"/options/trajectory_samples",
                        "must be between 0 and " + std::to_string(limits::kMaxTrajectoryPhases)});
  if (o.trajectory_phases.size() > limits::kMaxTrajectoryPhases)
    problems.push_back({"/options/trajectory/phases",
                        "more than " + std::to_string(limits::kMaxTrajectoryPhases) + " phases (limit)"});
  for (std::size_t i = 0; i < o.trajectory_phases.size(); ++i)
    if (!(o.trajectory_phases[i] >= 0.0 && o.trajectory_phases[i] <= 1.0)) {
      problems.push_back({"/options/trajectory/phases/" + std::to_string(i), "must be a phase in [0, 1]"});
      break;
    }
  return problems;
}

std::vector<Problem> check_request(const grammar::Grammar& grammar, const primitives::Library& library,
                                   const Request& request) {
  std::vector<Problem> problems;
  const std::size_t dims = library.dims.size();
  for (const auto& [name, primitive] : library.primitives)
    if (primitive && static_cast<std::size_t>(primitive->dims()) != dims)
      problems.push_back({"/library/primitives/" + name,
                          "primitive '" + name + "' has " + std::to_string(primitive->dims()) +
                              " dimensions, the library " + std::to_string(dims)});

  if (!request.start.empty()) {
    bool is_start = false;
    for (auto s : grammar.start()) is_start = is_start || grammar.symbol_name(s) == request.start;
    if (!is_start)
      problems.push_back(
          {"/start", "'" + request.start + "' is not a start symbol of grammar '" + grammar.name() + "'"});
  } else if (grammar.start().empty()) {
    problems.push_back({"/grammar", "the grammar has no start symbol"});
  }

  check_point(request.transition, dims, "/transition", problems);
  if (request.viapoints.size() > limits::kMaxViapoints)
    problems.push_back(
        {"/viapoints", "more than " + std::to_string(limits::kMaxViapoints) + " via-points (limit)"});
  if (request.targets.size() > limits::kMaxTargetKeys)
    problems.push_back({"/targets", "more than " + std::to_string(limits::kMaxTargetKeys) + " keys (limit)"});
  for (const auto& list : request.targets)
    if (list.points.size() > limits::kMaxTargetsPerKey)
      problems.push_back({"/targets/" + list.key,
                          "more than " + std::to_string(limits::kMaxTargetsPerKey) + " targets (limit)"});
  for (std::size_t i = 0; i < request.viapoints.size(); ++i)
    check_point(request.viapoints[i].point, dims, "/viapoints/" + std::to_string(i), problems);
  std::set<std::string> keys;
  for (const auto& list : request.targets) {
    if (!keys.insert(list.key).second) problems.push_back({"/targets/" + list.key, "target key given twice"});
    for (std::size_t i = 0; i < list.points.size(); ++i)
      check_point(list.points[i].point, dims, "/targets/" + list.key + "/" + std::to_string(i) + "/point",
                  problems);
  }

  for (auto t : reachable_terminals(grammar, roots_of(grammar, request)))
    for (const auto& keyword : grammar.terminal(t).keywords)
      if (!keys.count(keyword))
        problems.push_back({"/targets", "terminal '" + grammar.symbol_name(t) + "' consumes '" + keyword +
                                            "' targets, but the request has no '" + keyword +
                                            "' key (give \"" + keyword + "\": [] if there are none)"});

  for (auto& p : check_options(request.options)) problems.push_back(std::move(p));
  // Whatever the mode: a request names one n and one k, and either is refused past the limit.
  if (request.n < 1 || request.n > limits::kMaxDraws)
    problems.push_back({"/n", "must be between 1 and " + std::to_string(limits::kMaxDraws)});
  if (request.k < 1 || request.k > limits::kMaxK)
    problems.push_back({"/k", "must be between 1 and " + std::to_string(limits::kMaxK)});
  return problems;
}

Expected<Result> evaluate(const grammar::Grammar& grammar, const primitives::Library& library,
                          const Request& request, const Control& control) {
  if (auto problems = check_compatibility(grammar, library); !problems.empty())
    return Error::invalid(
        "grammar '" + grammar.name() + "' runs primitives library '" + library.name + "' does not have",
        std::move(problems));
  if (auto problems = check_request(grammar, library, request); !problems.empty())
    return Error::invalid(
        "the request does not fit grammar '" + grammar.name() + "' and library '" + library.name + "'",
        std::move(problems));
  return evaluate_checked(grammar, library, request, control);
}

Result evaluate_checked(const grammar::Grammar& grammar, const primitives::Library& library,
                        const Request& request, const Control& control) {
  Budget budget(request.options, control);
  SequenceModel model{
      grammar, request, {request.options.k_sigma, request.options.metric}, {}, control.adaptations};
  model.terminals.resize(grammar.symbol_count());
  // Each keyword's target list by key (the last of a key, as check_request allows only one), not
  // by a search of the lists per keyword: terminals x keywords x keys would be up to 10^9 comparisons.
  std::unordered_map<std::string_view, int> key_of;
  for (std::size_t i = 0; i < request.targets.size(); ++i)
    key_of.insert_or_assign(request.targets[i].key, static_cast<int>(i));
  for (auto t : grammar.terminals()) {
    TerminalModel& tm = model.terminals[t];
    tm.primitive = library.find(grammar.terminal(t).primitive);
    tm.identity = library.key(grammar.terminal(t).primitive);
    for (const auto& keyword : grammar.terminal(t).keywords) {
      const auto found = key_of.find(keyword);
      tm.keys.push_back(found == key_of.end() ? -1 : found->second);
    }
  }

  Result result;
  Explanation explanation(grammar, library, request);
  SequenceScheme scheme(model, budget, explanation, result.stats, request.mode == Mode::sample);
  const derivation::SearchOptions search_options{request.options.max_depth};
  SequenceSearch search(grammar, search_options, scheme);
  const std::vector<grammar::SymbolId> roots = roots_of(grammar, request);
  SequenceSearch::Outcome outcome = SequenceSearch::Outcome::found;
  if (request.mode == Mode::sample) {
    for (std::uint32_t i = 0; i < request.n; ++i) {
      Random rng = Random::stream(request.seed, i);
      SequenceSearch::Partial found;
      outcome = search.first(rng, roots, AttributeState::initial(request), found);
      if (outcome != SequenceSearch::Outcome::found) break;
      result.sequences.push_back(extract(search, found, model));
      ++result.draws_completed;
    }
  } else {
    std::vector<SequenceSearch::Partial> found;
    outcome = search.best(request.mode == Mode::top_k ? request.k : 1, roots,
                          AttributeState::initial(request), found);
    for (const auto& p : found) result.sequences.push_back(extract(search, p, model));
  }
  result.stats.backtracks = search.stats().backtracks;
  result.stats.derivations = search.stats().derivations;
  result.stats.deepest = search.stats().deepest;

  result.failures = explanation.failures();
  if (outcome == SequenceSearch::Outcome::stopped) {
    result.status = Status::budget_exhausted;
    result.bound = budget.bound();
  } else if (!result.sequences.empty()) {
    result.status = Status::solved;  // top_k may find fewer than k distinct sequences: that is all there are
  } else if (search.depth_cut()) {
    result.status = Status::budget_exhausted;
    result.bound = Bound::max_depth;
  } else {
    result.status = Status::unsolvable;
  }

  result.stats.evaluations = budget.evaluations();
  budget.publish();
  result.reason = Explanation::reason(result, request);
  result.stats.elapsed_ms = budget.elapsed_ms();
  return result;
}

}  // namespace mpseq::evaluation
