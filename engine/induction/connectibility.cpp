#include "engine/induction/connectibility.hpp"

#include <algorithm>

#include "engine/evaluation/attribute_state.hpp"

namespace mpseq::induction {

bool Connectibility::allows(const std::string& a, const std::string& b) const {
  const auto ia = std::find(terminals.begin(), terminals.end(), a);
  const auto ib = std::find(terminals.begin(), terminals.end(), b);
  if (ia == terminals.end() || ib == terminals.end()) return true;  // unknown to the table: unrestricted
  const auto n = terminals.size();
  return follows[static_cast<std::size_t>(ia - terminals.begin()) * n +
                 static_cast<std::size_t>(ib - terminals.begin())];
}

Expected<Connectibility> connectibility(const primitives::Library& library,
                                        const std::vector<std::string>& terminals,
                                        const std::map<std::string, grammar::TerminalAttributes>& declared,
                                        const primitives::ReachOptions& reach) {
  std::vector<primitives::PrimitivePtr> primitive;
  std::vector<Problem> problems;
  for (const auto& t : terminals) {
    const auto it = declared.find(t);
    const std::string& name =
        it != declared.end() && !it->second.primitive.empty() ? it->second.primitive : t;
    auto found = library.find(name);
    if (!found)
      problems.push_back({"", "terminal '" + t + "' runs primitive '" + name + "', which library '" +
                                  library.name + "' does not have"});
    primitive.push_back(std::move(found));
  }
  if (!problems.empty()) {
    std::string message = problems.front().message;
    if (problems.size() > 1) message += " (and " + std::to_string(problems.size() - 1) + " more)";
    return Error::invalid(std::move(message), std::move(problems));
  }
  Connectibility out;
  out.terminals = terminals;
  const auto n = terminals.size();
  out.follows.assign(n * n, false);
  for (std::size_t a = 0; a < n; ++a) {
    // The whole end state: every dimension given, as the evaluation's transition point.
    const primitives::Point end = evaluation::full_point(primitive[a]->endpoint());
    for (std::size_t b = 0; b < n; ++b)
      out.follows[a * n + b] = primitive[b]->reach(end, 0.0, reach).reachable;
  }
  return out;
}

}  // namespace mpseq::induction
