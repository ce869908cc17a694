#include "brute_force.hpp"

#include <functional>
#include <utility>

namespace mpseq::testing {

std::vector<Derivation> enumerate_derivations(const grammar::Grammar& grammar, unsigned max_depth,
                                              std::size_t limit) {
  std::vector<Derivation> out;
  using Form = std::vector<std::pair<grammar::SymbolId, unsigned>>;  // symbol, depth
  std::function<void(const Form&, std::size_t, Derivation)> go = [&](const Form& form, std::size_t from,
                                                                     Derivation d) {
    if (out.size() >= limit) return;
    std::size_t i = from;
    while (i < form.size() && grammar.is_terminal(form[i].first)) d.terminals.push_back(form[i++].first);
    if (i == form.size()) {
      out.push_back(std::move(d));
      return;
    }
    const auto [symbol, depth] = form[i];
    if (depth > max_depth) return;
    for (auto r : grammar.rules_of(symbol)) {
      const auto& rule = grammar.rule(r);
      Form next(form.begin() + static_cast<std::ptrdiff_t>(i) + 1, form.end());
      Form rhs;
      for (auto s : rule.rhs) rhs.emplace_back(s, depth + 1);
      next.insert(next.begin(), rhs.begin(), rhs.end());
      Derivation child = d;
      child.probability *= rule.p;
      go(next, 0, std::move(child));
    }
  };
  for (auto s : grammar.start()) go(Form{{s, 1}}, 0, Derivation{});
  return out;
}

bool feasible(const grammar::Grammar& grammar, const primitives::Library& library,
              const evaluation::Request& request, const std::vector<grammar::SymbolId>& terminals) {
  const primitives::ReachOptions options{request.options.k_sigma, request.options.metric};
  primitives::Point transition = request.transition;
  std::vector<std::size_t> used(request.targets.size(), 0);
  std::size_t via = 0;
  for (auto t : terminals) {
    primitives::PrimitivePtr a = library.find(grammar.terminal(t).primitive);
    if (transition.size() > 0) {
      if (!a->reach(transition, 0.0, options).reachable) return false;
      if (request.options.condition_on_transition) a = a->condition(transition, 0.0).value();
    }
    for (const auto& keyword : grammar.terminal(t).keywords) {
      std::size_t key = request.targets.size();
      for (std::size_t i = 0; i < request.targets.size(); ++i)
        if (request.targets[i].key == keyword) key = i;
      if (key == request.targets.size() || used[key] >= request.targets[key].points.size()) return false;
      const auto& point = request.targets[key].points[used[key]].point;
      const auto r = a->reach(point, std::nullopt, options);
      if (!r.reachable) return false;
      a = a->condition(point, r.phase).value();
      ++used[key];
    }
    if (via < request.viapoints.size()) {
      const auto& point = request.viapoints[via].point;
      const auto r = a->reach(point, std::nullopt, options);
      if (r.reachable) {
        a = a->condition(point, r.phase).value();
        ++via;
      }
    }
    const Eigen::VectorXd end = a->endpoint();
    transition.dims.clear();
    for (Eigen::Index i = 0; i < end.size(); ++i) transition.dims.push_back(static_cast<int>(i));
    transition.values = end;
    transition.noise.reset();
  }
  return via == request.viapoints.size();
}

}  // namespace mpseq::testing
