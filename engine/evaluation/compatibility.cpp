#include "engine/evaluation/compatibility.hpp"

namespace mpseq::evaluation {

std::vector<Problem> check_compatibility(const grammar::Grammar& grammar,
                                         const primitives::Library& library) {
  std::vector<Problem> problems;
  for (grammar::SymbolId t : grammar.terminals()) {
    const auto& name = grammar.symbol_name(t);
    const auto& attributes = grammar.terminal(t);
    if (library.find(attributes.primitive)) continue;
    std::string where;
    if (auto it = grammar.spec().terminal_where.find(name); it != grammar.spec().terminal_where.end()) {
      where = it->second;
    } else {
      for (const auto& rule : grammar.spec().rules) {
        bool uses = false;
        for (const auto& s : rule.rhs) uses = uses || s == name;
        if (uses) {
          where = rule.where;
          break;
        }
      }
    }
    std::string message = "terminal '" + name + "' runs primitive '" + attributes.primitive +
                          "', which library '" + library.name + "' does not have";
    problems.push_back(Problem{where, message});
  }
  return problems;
}

}  // namespace mpseq::evaluation
