#include "engine/induction/learned_grammar.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "engine/induction/rounding.hpp"

namespace mpseq::induction {

namespace {

struct Readable {
  std::vector<std::vector<std::pair<std::vector<Symbol>, double>>> rules;  // with probabilities
};

// Writes out, until none is left, every non-start nonterminal with one rule that is a single
// terminal or is used once: neither the language nor any sentence's probability changes (the rule
// has probability 1), and the grammar loses a name that explains nothing.
void inline_helpers(Readable& g) {
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::size_t> used(g.rules.size(), 0);
    for (const auto& alternatives : g.rules)
      for (const auto& [rhs, p] : alternatives)
        for (Symbol s : rhs)
          if (is_nonterminal(s)) ++used[nonterminal_index(s)];
    for (std::size_t a = 1; a < g.rules.size(); ++a) {
      if (g.rules[a].size() != 1) continue;
      const auto body = g.rules[a][0].first;
      const bool self = std::find(body.begin(), body.end(), nonterminal_symbol(a)) != body.end();
      if (self || !(used[a] == 1 || (body.size() == 1 && !is_nonterminal(body[0])))) continue;
      for (auto& alternatives : g.rules)
        for (auto& [rhs, p] : alternatives) {
          std::vector<Symbol> out;
          for (Symbol s : rhs) {
            if (s == nonterminal_symbol(a))
              out.insert(out.end(), body.begin(), body.end());
            else
              out.push_back(s);
          }
          rhs = std::move(out);
        }
      g.rules[a].clear();
      changed = true;
    }
  }
}

std::string common_prefix_name(const std::vector<std::string>& names) {
  if (names.size() < 2) return "";
  std::string prefix = names.front();
  for (const auto& n : names) {
    std::size_t k = 0;
    while (k < prefix.size() && k < n.size() && prefix[k] == n[k]) ++k;
    prefix.resize(k);
  }
  while (!prefix.empty() && (prefix.back() == '_' || prefix.back() == '-' || prefix.back() == '.'))
    prefix.pop_back();
  if (prefix.size() < 2) return "";
  for (auto& ch : prefix) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return prefix;
}

}  // namespace

grammar::GrammarSpec to_grammar_spec(const ScoredGrammar& scored, const std::vector<std::string>& terminals,
                                     const SequenceCorpus& corpus, const std::string& name) {
  const auto& g = scored.grammar;
  Readable readable;
  readable.rules.resize(g.rules.size());
  std::size_t r = 0;
  for (std::size_t a = 0; a < g.rules.size(); ++a)
    for (const auto& rule : g.rules[a]) readable.rules[a].emplace_back(rule.rhs, scored.probability[r++]);
  inline_helpers(readable);

  // Names: breadth-first from the start, so numbering follows reading order.
  std::vector<std::string> names(g.rules.size());
  std::set<std::string> taken(terminals.begin(), terminals.end());
  names[0] = "START";
  taken.insert("START");
  std::vector<std::size_t> order{0};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (const auto& [rhs, p] : readable.rules[order[k]])
      for (Symbol s : rhs)
        if (is_nonterminal(s) && std::find(order.begin(), order.end(), nonterminal_index(s)) == order.end())
          order.push_back(nonterminal_index(s));
  std::size_t counter = 0;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto a = order[k];
    std::vector<std::string> alternatives;
    for (const auto& [rhs, p] : readable.rules[a])
      if (rhs.size() == 1 && !is_nonterminal(rhs[0]))
        alternatives.push_back(terminals[static_cast<std::size_t>(rhs[0])]);
    std::string base =
        alternatives.size() == readable.rules[a].size() ? common_prefix_name(alternatives) : "";
    std::string chosen = base;
    for (int suffix = 2; chosen.empty() || taken.count(chosen); ++suffix)
      chosen = base.empty() ? "N" + std::to_string(++counter) : base + "_" + std::to_string(suffix);
    taken.insert(chosen);
    names[a] = chosen;
  }

  grammar::GrammarSpec spec;
  spec.name = name;
  spec.start = {"START"};
  for (const auto a : order) {
    std::vector<double> p;
    for (const auto& [rhs, q] : readable.rules[a]) p.push_back(q);
    const auto written = rounded(p);
    for (std::size_t k = 0; k < readable.rules[a].size(); ++k) {
      grammar::RuleSpec rule;
      rule.lhs = names[a];
      for (Symbol s : readable.rules[a][k].first)
        rule.rhs.push_back(is_nonterminal(s) ? names[nonterminal_index(s)]
                                             : terminals[static_cast<std::size_t>(s)]);
      rule.p = written[k];
      spec.rules.push_back(std::move(rule));
    }
  }
  for (const auto& t : terminals)
    if (auto it = corpus.terminals.find(t); it != corpus.terminals.end()) spec.terminals[t] = it->second;
  return spec;
}

}  // namespace mpseq::induction
