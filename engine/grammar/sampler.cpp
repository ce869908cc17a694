#include "engine/grammar/sampler.hpp"

#include <cmath>

namespace mpseq::grammar {
namespace {

// The rule a nonterminal expands to for a uniform draw u in [0, 1): the first whose cumulative
// probability exceeds u (rules with p = 0 never), the last usable one when rounding leaves u beyond.
RuleId choose_rule(const Grammar& grammar, SymbolId nonterminal, double u) {
  auto rules = grammar.rules_of(nonterminal);
  double total = 0.0;
  for (RuleId r : rules) total += std::max(0.0, grammar.rule(r).p);
  const double target = u * total;
  double cumulative = 0.0;
  RuleId last = rules.front();
  for (RuleId r : rules) {
    const double p = grammar.rule(r).p;
    if (!(p > 0.0)) continue;
    last = r;
    cumulative += p;
    if (target < cumulative) return r;
  }
  return last;
}

}  // namespace

Expected<Sample> sample_one(const Grammar& grammar, Random& random, const SampleOptions& options) {
  auto start = grammar.start();
  if (start.empty()) return Error::invalid("the grammar has no start symbol");
  const SymbolId root = start.size() == 1 ? start[0] : start[random.below(start.size())];

  Sample sample;
  auto& nodes = sample.tree.nodes;
  nodes.push_back(DerivationNode{root, std::nullopt, 1.0, {}});
  sample.log_probability = start.size() == 1 ? 0.0 : -std::log(static_cast<double>(start.size()));

  // Depth-first, leftmost first: the draws happen in the order a reader expands the tree.
  std::vector<std::pair<std::uint32_t, std::size_t>> stack{{0, 1}};
  while (!stack.empty()) {
    auto [index, depth] = stack.back();
    stack.pop_back();
    const SymbolId symbol = nodes[index].symbol;
    if (grammar.is_terminal(symbol)) {
      sample.terminals.push_back(symbol);
      continue;
    }
    if (depth > options.max_depth)
      return Error{ErrorCode::budget_exhausted,
                   "the derivation grew deeper than max_depth = " + std::to_string(options.max_depth) +
                       " (at nonterminal '" + grammar.symbol_name(symbol) + "', after " +
                       std::to_string(sample.terminals.size()) +
                       " terminals); the grammar's recursion runs long: raise max_depth or make recursive "
                       "rules less likely",
                   {Problem{"/max_depth", "depth bound reached"}}};
    const RuleId r = choose_rule(grammar, symbol, random.uniform());
    const Rule& rule = grammar.rule(r);
    if (nodes.size() + rule.rhs.size() > options.max_nodes)
      return Error{ErrorCode::budget_exhausted,
                   "the derivation grew beyond " + std::to_string(options.max_nodes) + " nodes",
                   {Problem{"", "size bound reached"}}};
    nodes[index].rule = r;
    nodes[index].p = rule.p;
    sample.log_probability += std::log(rule.p);
    const auto first_child = static_cast<std::uint32_t>(nodes.size());
    for (SymbolId s : rule.rhs) nodes.push_back(DerivationNode{s, std::nullopt, 1.0, {}});
    auto& children = nodes[index].children;
    for (std::uint32_t k = 0; k < rule.rhs.size(); ++k) children.push_back(first_child + k);
    for (std::uint32_t k = static_cast<std::uint32_t>(rule.rhs.size()); k-- > 0;)
      stack.emplace_back(first_child + k, depth + 1);
  }
  sample.probability = std::exp(sample.log_probability);
  return sample;
}

Expected<std::vector<Sample>> sample(const Grammar& grammar, std::size_t n, std::uint64_t seed,
                                     const SampleOptions& options) {
  if (n > kMaxSamples)
    return Error{ErrorCode::limit_exceeded,
                 "n = " + std::to_string(n) + " samples exceeds the limit of " + std::to_string(kMaxSamples),
                 {Problem{"/n", "at most " + std::to_string(kMaxSamples)}}};
  if (options.max_depth > kMaxSampleDepth)
    return Error{ErrorCode::limit_exceeded,
                 "max_depth exceeds the limit of " + std::to_string(kMaxSampleDepth),
                 {Problem{"/max_depth", "at most " + std::to_string(kMaxSampleDepth)}}};
  std::vector<Sample> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Random random = Random::stream(seed, i);
    auto s = sample_one(grammar, random, options);
    if (!s) {
      Error e = s.take_error();
      e.message = "sample " + std::to_string(i) + ": " + e.message;
      return e;
    }
    out.push_back(std::move(*s));
  }
  return out;
}

}  // namespace mpseq::grammar
