#include "engine/grammar/grammar.hpp"

#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::grammar {

Expected<Grammar> Grammar::build(GrammarSpec spec) {
  if (auto problems = blocking_problems(spec); !problems.empty()) {
    std::string message = problems_summary(problems);
    return Error::invalid(std::move(message), std::move(problems));
  }

  Grammar g;
  auto intern = [&g](const std::string& name) -> SymbolId {
    auto [it, fresh] = g.ids_.try_emplace(name, static_cast<SymbolId>(g.names_.size()));
    if (fresh) g.names_.push_back(name);
    return it->second;
  };
  // Symbols in order of first appearance, so ids are stable for a given spec.
  for (const auto& rule : spec.rules) {
    intern(rule.lhs);
    for (const auto& s : rule.rhs) intern(s);
  }
  g.rules_of_.assign(g.names_.size(), {});
  g.rules_.reserve(spec.rules.size());
  for (const auto& rs : spec.rules) {
    Rule rule;
    rule.id = static_cast<RuleId>(g.rules_.size());
    rule.lhs = g.ids_.at(rs.lhs);
    for (const auto& s : rs.rhs) rule.rhs.push_back(g.ids_.at(s));
    rule.p = rs.p;
    rule.alternative = static_cast<std::uint32_t>(g.rules_of_[rule.lhs].size());
    g.rules_of_[rule.lhs].push_back(rule.id);
    g.rules_.push_back(std::move(rule));
  }
  for (const auto& s : effective_start(spec)) {
    SymbolId id = g.ids_.at(s);
    bool dup = false;
    for (SymbolId t : g.start_) dup = dup || t == id;
    if (!dup) g.start_.push_back(id);
  }
  g.terminal_attributes_.resize(g.names_.size());
  for (SymbolId s = 0; s < g.names_.size(); ++s) {
    if (!g.rules_of_[s].empty()) continue;
    auto it = spec.terminals.find(g.names_[s]);
    g.terminal_attributes_[s] = it != spec.terminals.end() ? it->second : TerminalAttributes{g.names_[s], {}};
  }
  g.attributes_ = AttributeProgram::compile(spec, g);
  g.spec_ = std::move(spec);
  return g;
}

std::optional<SymbolId> Grammar::find(std::string_view name) const {
  auto it = ids_.find(std::string(name));
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

std::vector<SymbolId> Grammar::terminals() const {
  std::vector<SymbolId> out;
  for (SymbolId s = 0; s < names_.size(); ++s)
    if (rules_of_[s].empty()) out.push_back(s);
  return out;
}

std::vector<SymbolId> Grammar::nonterminals() const {
  std::vector<SymbolId> out;
  for (SymbolId s = 0; s < names_.size(); ++s)
    if (!rules_of_[s].empty()) out.push_back(s);
  return out;
}

}  // namespace mpseq::grammar
