#include "engine/evaluation/compatibility.hpp"

#include <string_view>
#include <unordered_map>

namespace mpseq::evaluation {

std::vector<Problem> check_compatibility(const grammar::Grammar& grammar,
                                         const primitives::Library& library) {
  std::vector<Problem> problems;
  // A terminal without attributes is placed at the first rule using it: one pass over the rules,
  // made when the first such terminal is missing (a search of the rules per terminal is quadratic).
  std::unordered_map<std::string_view, const std::string*> first_use;
  bool indexed = false;
  for (grammar::SymbolId t : grammar.terminals()) {
    const auto& name = grammar.symbol_name(t);
    const auto& attributes = grammar.terminal(t);
    if (library.find(attributes.primitive)) continue;
    std::string where;
    if (auto it = grammar.spec().terminal_where.find(name); it != grammar.spec().terminal_where.end()) {
      where = it->second;
    } else {
      if (!indexed) {
        for (const auto& rule : grammar.spec().rules)
          for (const auto& s : rule.rhs) first_use.try_emplace(s, &rule.where);
        indexed = true;
      }
      if (auto it = first_use.find(name); it != first_use.end()) where = *it->second;
    }
    std::string message = "terminal '" + name + "' runs primitive '" + attributes.primitive +
                          "', which library '" + library.name + "' does not have";
    problems.push_back(Problem{where, message});
  }
  return problems;
}

}  // namespace mpseq::evaluation
