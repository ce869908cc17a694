#include "engine/induction/baselines.hpp"

#include <map>
#include <vector>

#include "engine/grammar/limits.hpp"
#include "engine/grammar/names.hpp"
#include "engine/induction/rounding.hpp"

namespace mpseq::induction {

namespace {

std::set<std::string> terminal_names(const SequenceCorpus& corpus) {
  std::set<std::string> out;
  for (const auto& s : corpus.sequences) out.insert(s.terminals.begin(), s.terminals.end());
  return out;
}

// The declared attributes of the terminals the corpus uses (validation flags the others).
void keep_terminal_attributes(const SequenceCorpus& corpus, const std::set<std::string>& used,
                              grammar::GrammarSpec& spec) {
  for (const auto& [t, attributes] : corpus.terminals)
    if (used.count(t)) {
      spec.terminals[t] = attributes;
      if (auto where = corpus.terminal_where.find(t); where != corpus.terminal_where.end())
        spec.terminal_where[t] = where->second;
    }
}

void add_rules(grammar::GrammarSpec& spec, const std::string& lhs,
               std::vector<std::vector<std::string>> bodies, const std::vector<double>& weights) {
  double total = 0.0;
  for (double w : weights) total += w;
  std::vector<double> p;
  for (double w : weights) p.push_back(w / total);
  const auto written = rounded(p);
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    grammar::RuleSpec rule;
    rule.lhs = lhs;
    rule.rhs = std::move(bodies[k]);
    rule.p = written[k];
    spec.rules.push_back(std::move(rule));
  }
}

}  // namespace

std::string fresh_name(const std::string& base, std::set<std::string>& taken) {
  // Room for a "_<n>" suffix within the name limit.
  const std::string stem = base.substr(0, grammar::limits::kMaxNameBytes - 12);
  std::string chosen = base;
  for (std::size_t suffix = 2; !grammar::is_valid_name(chosen) || taken.count(chosen); ++suffix)
    chosen = stem + "_" + std::to_string(suffix);
  taken.insert(chosen);
  return chosen;
}

grammar::GrammarSpec memorise(const SequenceCorpus& corpus, const std::string& name) {
  // Distinct demonstrations in order of first appearance, with their summed counts.
  std::map<std::vector<std::string>, std::size_t> index;
  std::vector<std::vector<std::string>> distinct;
  std::vector<double> count;
  for (const auto& s : corpus.sequences) {
    auto [it, fresh] = index.emplace(s.terminals, distinct.size());
    if (fresh) {
      distinct.push_back(s.terminals);
      count.push_back(0.0);
    }
    count[it->second] += static_cast<double>(s.count);
  }
  auto taken = terminal_names(corpus);
  const auto used = taken;
  grammar::GrammarSpec spec;
  spec.name = name;
  spec.start = {fresh_name("START", taken)};
  add_rules(spec, spec.start.front(), std::move(distinct), count);
  keep_terminal_attributes(corpus, used, spec);
  return spec;
}

grammar::GrammarSpec bigram(const SequenceCorpus& corpus, const std::string& name) {
  // Terminals in order of first appearance; counts of beginnings, transitions and ends.
  std::map<std::string, std::size_t> index;
  std::vector<std::string> terminals;
  for (const auto& s : corpus.sequences)
    for (const auto& t : s.terminals)
      if (index.emplace(t, terminals.size()).second) terminals.push_back(t);
  const std::size_t n = terminals.size();
  std::vector<double> begins(n, 0.0), ends(n, 0.0);
  std::vector<std::vector<double>> follows(n, std::vector<double>(n, 0.0));
  for (const auto& s : corpus.sequences) {
    if (s.terminals.empty()) continue;
    const auto w = static_cast<double>(s.count);
    begins[index[s.terminals.front()]] += w;
    ends[index[s.terminals.back()]] += w;
    for (std::size_t k = 0; k + 1 < s.terminals.size(); ++k)
      follows[index[s.terminals[k]]][index[s.terminals[k + 1]]] += w;
  }

  auto taken = terminal_names(corpus);
  const auto used = taken;
  grammar::GrammarSpec spec;
  spec.name = name;
  spec.start = {fresh_name("START", taken)};
  std::vector<std::string> state(n);
  for (std::size_t t = 0; t < n; ++t) state[t] = fresh_name("AT_" + terminals[t], taken);

  std::vector<std::vector<std::string>> bodies;
  std::vector<double> weights;
  for (std::size_t t = 0; t < n; ++t)
    if (begins[t] > 0.0) {
      bodies.push_back({state[t]});
      weights.push_back(begins[t]);
    }
  add_rules(spec, spec.start.front(), std::move(bodies), weights);
  // Every terminal occurs, so every state has at least one way on (a successor or the end).
  for (std::size_t t = 0; t < n; ++t) {
    bodies.clear();
    weights.clear();
    for (std::size_t u = 0; u < n; ++u)
      if (follows[t][u] > 0.0) {
        bodies.push_back({terminals[t], state[u]});
        weights.push_back(follows[t][u]);
      }
    if (ends[t] > 0.0) {
      bodies.push_back({terminals[t]});
      weights.push_back(ends[t]);
    }
    add_rules(spec, state[t], std::move(bodies), weights);
  }
  keep_terminal_attributes(corpus, used, spec);
  return spec;
}

}  // namespace mpseq::induction
