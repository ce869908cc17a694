#include "engine/induction/candidate_grammar.hpp"

#include <algorithm>
#include <deque>
#include <map>

namespace mpseq::induction {

std::size_t CandidateGrammar::rule_count() const {
  std::size_t n = 0;
  for (const auto& alternatives : rules) n += alternatives.size();
  return n;
}

std::size_t CandidateGrammar::size() const {
  std::size_t n = 0;
  for (const auto& alternatives : rules)
    for (const auto& rule : alternatives) n += rule.rhs.size();
  return n;
}

void canonicalize(CandidateGrammar& grammar) {
  // Join identical alternatives and drop self-rules, per nonterminal.
  for (std::size_t a = 0; a < grammar.rules.size(); ++a) {
    auto& alternatives = grammar.rules[a];
    std::map<std::vector<Symbol>, double> joined;
    std::vector<std::vector<Symbol>> order;
    for (auto& rule : alternatives) {
      if (rule.rhs.size() == 1 && rule.rhs[0] == nonterminal_symbol(a)) continue;
      auto [it, fresh] = joined.emplace(rule.rhs, 0.0);
      if (fresh) order.push_back(rule.rhs);
      it->second += rule.count;
    }
    alternatives.clear();
    for (auto& rhs : order) alternatives.push_back(CandidateRule{rhs, joined[rhs]});
  }
  // Breadth-first numbering from the start; nonterminals never met (or without rules) go.
  const std::size_t n = grammar.rules.size();
  std::vector<std::int64_t> number(n, -1);
  std::vector<std::size_t> order;
  std::deque<std::size_t> queue;
  if (n > 0 && !grammar.rules[0].empty()) {
    number[0] = 0;
    order.push_back(0);
    queue.push_back(0);
  }
  while (!queue.empty()) {
    const auto a = queue.front();
    queue.pop_front();
    for (const auto& rule : grammar.rules[a])
      for (Symbol s : rule.rhs) {
        if (!is_nonterminal(s)) continue;
        const auto b = nonterminal_index(s);
        if (number[b] >= 0 || grammar.rules[b].empty()) continue;
        number[b] = static_cast<std::int64_t>(order.size());
        order.push_back(b);
        queue.push_back(b);
      }
  }
  std::vector<std::vector<CandidateRule>> renumbered(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    auto alternatives = std::move(grammar.rules[order[k]]);
    for (auto& rule : alternatives) {
      std::vector<Symbol> rhs;
      rhs.reserve(rule.rhs.size());
      bool dangling = false;
      for (Symbol s : rule.rhs) {
        if (!is_nonterminal(s)) {
          rhs.push_back(s);
          continue;
        }
        const auto b = number[nonterminal_index(s)];
        if (b < 0) dangling = true;  // a nonterminal without rules derives nothing: so does the rule
        rhs.push_back(nonterminal_symbol(static_cast<std::size_t>(b < 0 ? 0 : b)));
      }
      if (!dangling) renumbered[k].push_back(CandidateRule{std::move(rhs), rule.count});
    }
    std::sort(renumbered[k].begin(), renumbered[k].end(),
              [](const CandidateRule& x, const CandidateRule& y) { return x.rhs < y.rhs; });
  }
  grammar.rules = std::move(renumbered);
}

std::uint64_t fingerprint(const CandidateGrammar& grammar) {
  // FNV-1a over the symbols, with separators: the same canonical grammar, the same bits anywhere.
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](std::uint64_t v) {
    for (int i = 0; i < 4; ++i) {
      h ^= (v >> (16 * i)) & 0xffff;
      h *= 1099511628211ull;
    }
  };
  for (const auto& alternatives : grammar.rules) {
    mix(0xfffe);
    for (const auto& rule : alternatives) {
      mix(0xfffd);
      for (Symbol s : rule.rhs) mix(static_cast<std::uint32_t>(s));
    }
  }
  return h;
}

bool has_unit_cycle(const CandidateGrammar& grammar) {
  const std::size_t n = grammar.rules.size();
  std::vector<std::vector<std::size_t>> edges(n);
  for (std::size_t a = 0; a < n; ++a)
    for (const auto& rule : grammar.rules[a])
      if (rule.rhs.size() == 1 && is_nonterminal(rule.rhs[0]))
        edges[a].push_back(nonterminal_index(rule.rhs[0]));
  // Iterative depth-first search with three colours.
  std::vector<int> colour(n, 0);
  for (std::size_t root = 0; root < n; ++root) {
    if (colour[root]) continue;
    std::vector<std::pair<std::size_t, std::size_t>> stack{{root, 0}};
    colour[root] = 1;
    while (!stack.empty()) {
      auto& [a, next] = stack.back();
      if (next == edges[a].size()) {
        colour[a] = 2;
        stack.pop_back();
        continue;
      }
      const auto b = edges[a][next++];
      if (colour[b] == 1) return true;
      if (colour[b] == 0) {
        colour[b] = 1;
        stack.emplace_back(b, 0);
      }
    }
  }
  return false;
}

std::vector<std::size_t> uses(const CandidateGrammar& grammar) {
  std::vector<std::size_t> out(grammar.rules.size(), 0);
  for (const auto& alternatives : grammar.rules)
    for (const auto& rule : alternatives)
      for (Symbol s : rule.rhs)
        if (is_nonterminal(s)) ++out[nonterminal_index(s)];
  return out;
}

std::vector<bool> adjacent_terminals(const CandidateGrammar& grammar) {
  const std::size_t t = grammar.terminal_count;
  const std::size_t n = grammar.rules.size();
  // FIRST and LAST sets by fixpoint: no rule is empty, so only the first (last) symbol counts.
  std::vector<std::vector<bool>> first(n, std::vector<bool>(t, false)), last = first;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t a = 0; a < n; ++a)
      for (const auto& rule : grammar.rules[a]) {
        const auto spread = [&](Symbol s, std::vector<bool>& into,
                                const std::vector<std::vector<bool>>& from) {
          if (!is_nonterminal(s)) {
            if (!into[static_cast<std::size_t>(s)]) changed = into[static_cast<std::size_t>(s)] = true;
            return;
          }
          const auto& source = from[nonterminal_index(s)];
          for (std::size_t k = 0; k < t; ++k)
            if (source[k] && !into[k]) changed = into[k] = true;
        };
        spread(rule.rhs.front(), first[a], first);
        spread(rule.rhs.back(), last[a], last);
      }
  }
  std::vector<bool> adjacent(t * t, false);
  for (const auto& alternatives : grammar.rules)
    for (const auto& rule : alternatives)
      for (std::size_t k = 0; k + 1 < rule.rhs.size(); ++k) {
        const Symbol x = rule.rhs[k], y = rule.rhs[k + 1];
        std::vector<bool> ends(t, false), begins(t, false);
        if (is_nonterminal(x))
          ends = last[nonterminal_index(x)];
        else
          ends[static_cast<std::size_t>(x)] = true;
        if (is_nonterminal(y))
          begins = first[nonterminal_index(y)];
        else
          begins[static_cast<std::size_t>(y)] = true;
        for (std::size_t a = 0; a < t; ++a)
          if (ends[a])
            for (std::size_t b = 0; b < t; ++b)
              if (begins[b]) adjacent[a * t + b] = true;
      }
  return adjacent;
}

}  // namespace mpseq::induction
