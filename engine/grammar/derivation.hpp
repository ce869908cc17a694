#pragma once
// A derivation (parse) tree of the plain PCFG, as the sampler and the parser produce it. Flat: nodes
// live in one vector and refer to their children by index, so a tree a thousand levels deep is
// built, copied and destroyed without recursion. nodes[0] is the root.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/grammar/grammar.hpp"

namespace mpseq::grammar {

struct DerivationNode {
  SymbolId symbol = 0;
  std::optional<RuleId> rule;           // the rule that expands a nonterminal; none for a terminal
  double p = 1.0;                       // that rule's probability (1 for a terminal)
  std::vector<std::uint32_t> children;  // indices into Derivation::nodes, left to right
  std::vector<Value> attributes{};      // user attribute values (Grammar::attributes()), as declared
};

struct Derivation {
  std::vector<DerivationNode> nodes;

  bool empty() const { return nodes.empty(); }
  const DerivationNode& root() const { return nodes.front(); }

  // The terminals at the leaves, left to right.
  std::vector<SymbolId> leaves() const {
    std::vector<SymbolId> out;
    if (nodes.empty()) return out;
    std::vector<std::uint32_t> stack{0};
    while (!stack.empty()) {
      const auto& node = nodes[stack.back()];
      stack.pop_back();
      if (node.children.empty() && !node.rule) out.push_back(node.symbol);
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    }
    return out;
  }

  // Σ log p over the rules used: the log of the product of rule probabilities.
  double log_probability() const {
    double sum = 0.0;
    for (const auto& node : nodes)
      if (node.rule) sum += std::log(node.p);
    return sum;
  }

  // Number of nodes on the longest root-to-leaf path (a lone root has depth 1).
  std::size_t depth() const {
    if (nodes.empty()) return 0;
    std::size_t best = 0;
    std::vector<std::pair<std::uint32_t, std::size_t>> stack{{0, 1}};
    while (!stack.empty()) {
      auto [i, d] = stack.back();
      stack.pop_back();
      best = d > best ? d : best;
      for (auto c : nodes[i].children) stack.emplace_back(c, d + 1);
    }
    return best;
  }
};

}  // namespace mpseq::grammar
