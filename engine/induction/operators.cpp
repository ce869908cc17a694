#include "engine/induction/operators.hpp"

#include <algorithm>
#include <map>

namespace mpseq::induction {

CandidateGrammar least_general_grammar(const SequenceCorpus& corpus, std::vector<std::string>& terminals) {
  std::map<std::string, std::size_t> index;
  terminals.clear();
  for (const auto& sequence : corpus.sequences)
    for (const auto& t : sequence.terminals)
      if (index.emplace(t, terminals.size()).second) terminals.push_back(t);
  CandidateGrammar g;
  g.terminal_count = terminals.size();
  g.rules.resize(1 + terminals.size());
  // Preterminal of terminal t is nonterminal 1 + t.
  for (std::size_t t = 0; t < terminals.size(); ++t)
    g.rules[1 + t].push_back(CandidateRule{{static_cast<Symbol>(t)}, 0.0});
  for (const auto& sequence : corpus.sequences) {
    std::vector<Symbol> rhs;
    for (const auto& t : sequence.terminals) {
      const auto k = index[t];
      rhs.push_back(nonterminal_symbol(1 + k));
      g.rules[1 + k][0].count += static_cast<double>(sequence.count);
    }
    g.rules[0].push_back(CandidateRule{std::move(rhs), static_cast<double>(sequence.count)});
  }
  canonicalize(g);
  return g;
}

namespace {

// Replaces non-overlapping occurrences of `symbols` in `rhs`, left to right; returns how many.
std::size_t replace_occurrences(std::vector<Symbol>& rhs, const std::vector<Symbol>& symbols, Symbol with) {
  if (rhs.size() < symbols.size()) return 0;
  std::vector<Symbol> out;
  std::size_t found = 0;
  for (std::size_t k = 0; k < rhs.size();) {
    if (k + symbols.size() <= rhs.size() && std::equal(symbols.begin(), symbols.end(), rhs.begin() + k)) {
      out.push_back(with);
      k += symbols.size();
      ++found;
    } else {
      out.push_back(rhs[k++]);
    }
  }
  if (found) rhs = std::move(out);
  return found;
}

}  // namespace

std::vector<ChunkCandidate> chunk_candidates(const CandidateGrammar& grammar, std::size_t max_length) {
  std::map<std::vector<Symbol>, std::size_t> seen;
  for (const auto& alternatives : grammar.rules)
    for (const auto& rule : alternatives) {
      const auto& rhs = rule.rhs;
      for (std::size_t length = 2; length <= std::min(max_length, rhs.size()); ++length) {
        // Non-overlapping occurrences within one rule: count greedily left to right.
        std::map<std::vector<Symbol>, std::size_t> next_free;
        for (std::size_t k = 0; k + length <= rhs.size(); ++k) {
          std::vector<Symbol> s(rhs.begin() + static_cast<std::ptrdiff_t>(k),
                                rhs.begin() + static_cast<std::ptrdiff_t>(k + length));
          auto [it, fresh] = next_free.emplace(s, 0);
          if (!fresh && k < it->second) continue;
          it->second = k + length;
          ++seen[s];
        }
      }
    }
  std::vector<ChunkCandidate> out;
  for (auto& [symbols, n] : seen)
    if (n >= 2) out.push_back(ChunkCandidate{symbols, n});
  std::stable_sort(out.begin(), out.end(), [](const ChunkCandidate& x, const ChunkCandidate& y) {
    if (x.occurrences != y.occurrences) return x.occurrences > y.occurrences;
    if (x.symbols.size() != y.symbols.size()) return x.symbols.size() > y.symbols.size();
    return x.symbols < y.symbols;
  });
  return out;
}

std::vector<std::size_t> inline_candidates(const CandidateGrammar& grammar) {
  std::vector<std::size_t> out;
  for (std::size_t a = 1; a < grammar.rules.size(); ++a)
    if (grammar.rules[a].size() == 1) out.push_back(a);
  return out;
}

std::vector<std::size_t> split_candidates(const CandidateGrammar& grammar) {
  std::vector<std::size_t> out;
  const auto used = uses(grammar);
  for (std::size_t a = 0; a < used.size(); ++a)
    if (used[a] >= 2) out.push_back(a);
  return out;
}

CandidateGrammar chunk(const CandidateGrammar& grammar, const std::vector<Symbol>& symbols) {
  CandidateGrammar g = grammar;
  const std::size_t c = g.rules.size();
  const Symbol with = nonterminal_symbol(c);
  double count = 0.0;
  for (auto& alternatives : g.rules)
    for (auto& rule : alternatives)
      count += rule.count * static_cast<double>(replace_occurrences(rule.rhs, symbols, with));
  g.rules.push_back({CandidateRule{symbols, count}});
  canonicalize(g);
  return g;
}

CandidateGrammar inline_nonterminal(const CandidateGrammar& grammar, std::size_t nonterminal) {
  CandidateGrammar g = grammar;
  const Symbol target = nonterminal_symbol(nonterminal);
  const auto body = g.rules[nonterminal].front().rhs;
  for (std::size_t a = 0; a < g.rules.size(); ++a) {
    if (a == nonterminal) continue;
    for (auto& rule : g.rules[a]) {
      std::vector<Symbol> out;
      for (Symbol s : rule.rhs) {
        if (s == target)
          out.insert(out.end(), body.begin(), body.end());
        else
          out.push_back(s);
      }
      rule.rhs = std::move(out);
    }
  }
  g.rules[nonterminal].clear();
  canonicalize(g);
  return g;
}

CandidateGrammar merge(const CandidateGrammar& grammar, std::size_t a, std::size_t b) {
  if (b < a) std::swap(a, b);
  CandidateGrammar g = grammar;
  const Symbol from = nonterminal_symbol(b), to = nonterminal_symbol(a);
  for (auto& alternatives : g.rules)
    for (auto& rule : alternatives) std::replace(rule.rhs.begin(), rule.rhs.end(), from, to);
  auto moved = std::move(g.rules[b]);
  g.rules[b].clear();
  for (auto& rule : moved) g.rules[a].push_back(std::move(rule));
  canonicalize(g);
  return g;
}

CandidateGrammar split(const CandidateGrammar& grammar, std::size_t nonterminal,
                       const std::vector<bool>& selected) {
  CandidateGrammar g = grammar;
  const std::size_t copy = g.rules.size();
  const Symbol from = nonterminal_symbol(nonterminal), to = nonterminal_symbol(copy);
  // Expected uses moved to the copy: each use carries its rule's count.
  double moved = 0.0, total = 0.0;
  std::size_t k = 0;
  for (auto& alternatives : g.rules)
    for (auto& rule : alternatives)
      for (Symbol& s : rule.rhs) {
        if (s != from) continue;
        total += rule.count;
        if (k < selected.size() && selected[k]) {
          s = to;
          moved += rule.count;
        }
        ++k;
      }
  const double share = total > 0.0 ? moved / total : 0.5;
  auto copied = g.rules[nonterminal];
  for (auto& rule : copied) rule.count *= share;
  for (auto& rule : g.rules[nonterminal]) rule.count *= 1.0 - share;
  g.rules.push_back(std::move(copied));
  canonicalize(g);
  return g;
}

}  // namespace mpseq::induction
