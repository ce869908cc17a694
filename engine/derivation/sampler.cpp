#include "engine/derivation/sampler.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "engine/derivation/search.hpp"
#include "engine/derivation/weighted_draw.hpp"

namespace mpseq::derivation {

using grammar::DerivationNode;
using grammar::Grammar;
using grammar::SymbolId;

namespace {

// What the search does for a PCFG with user attributes: nothing at a terminal, and the bound on the
// rule choices tried; it keeps why attempts failed, the distinct reasons (the first few) with how often.
class AttributeChecks {
 public:
  struct State {};
  struct Step {};

  AttributeChecks(const Grammar& grammar, const SampleOptions& options) : g_(grammar), options_(options) {}

  // A new sample: its own bound and reasons.
  void restart() {
    attempts_ = 0;
    reasons_.clear();
  }
  bool spend() { return ++attempts_ <= options_.max_attempts; }
  TerminalVerdict run(SymbolId, State&, Step&, const Place&) { return TerminalVerdict::ok; }
  bool accept(const State&, const Place&) { return true; }
  void attribute_failed(SymbolId, const std::string& reason, const Place&) { note(reason); }
  void depth_cut(SymbolId nonterminal, const Place&) {
    note("the derivation grew deeper than max_depth = " + std::to_string(options_.max_depth) +
         " at nonterminal '" + g_.symbol_name(nonterminal) + "'");
  }

  std::string reasons() const {
    if (reasons_.empty()) return "no rule applies";
    std::string out;
    for (const auto& [r, n] : reasons_)
      out += (out.empty() ? "" : "; ") + r + (n > 1 ? " (" + std::to_string(n) + " times)" : "");
    return out;
  }

 private:
  void note(const std::string& reason) {
    for (auto& [r, n] : reasons_)
      if (r == reason) {
        ++n;
        return;
      }
    if (reasons_.size() < 4) reasons_.emplace_back(reason, 1);
  }

  const Grammar& g_;
  const SampleOptions& options_;
  std::size_t attempts_ = 0;
  std::vector<std::pair<std::string, std::size_t>> reasons_;
};

using AttributedSearch = Search<AttributeChecks>;

// The sample of a complete derivation: its nodes in the order the search created them (the root,
// then each rule's right side as it expands), a node's values from its exit.
Sample to_sample(const AttributedSearch& search, const AttributedSearch::Partial& found) {
  Sample sample;
  auto& nodes = sample.tree.nodes;
  // Per enter event: its node, and the node of its next child still to be met.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> node_of(search.event_count());
  nodes.reserve(found.nodes);
  nodes.push_back(grammar::DerivationNode{found.root, std::nullopt, 1.0, {}, {}});
  for (std::uint32_t e : search.chain(found)) {
    using Kind = AttributedSearch::Event::Kind;
    const AttributedSearch::Event& ev = search.event(e);
    if (ev.kind == Kind::exit) {
      nodes[node_of[ev.node].first].attributes = ev.values;
      continue;
    }
    const std::uint32_t index = ev.node == kNoIndex ? 0 : node_of[ev.node].second++;
    if (ev.kind == Kind::terminal) {
      sample.terminals.push_back(ev.symbol);
      continue;
    }
    const grammar::Rule& rule = search.grammar().rule(ev.rule);
    const auto first_child = static_cast<std::uint32_t>(nodes.size());
    node_of[e] = {index, first_child};
    nodes[index].rule = ev.rule;
    nodes[index].p = rule.p;
    for (SymbolId s : rule.rhs) nodes.push_back(grammar::DerivationNode{s, std::nullopt, 1.0, {}, {}});
    for (std::uint32_t k = 0; k < rule.rhs.size(); ++k) nodes[index].children.push_back(first_child + k);
  }
  sample.log_probability = found.logp;
  sample.probability = std::exp(sample.log_probability);
  return sample;
}

// Samples of a grammar with user attributes, one search reused for all of them.
class AttributedSampler {
 public:
  AttributedSampler(const Grammar& grammar, const SampleOptions& options)
      : options_(options),
        checks_(grammar, options),
        search_(grammar, SearchOptions{options.max_depth, options.max_nodes, Draw::every_choice}, checks_) {}

  Expected<Sample> draw(SymbolId root, double log_start, Random& random) {
    checks_.restart();
    search_.forget_paths();  // the reasons are kept as text
    AttributedSearch::Partial found;
    const SymbolId roots[] = {root};
    switch (search_.first(random, roots, {}, found, log_start)) {
      case AttributedSearch::Outcome::found:
        return to_sample(search_, found);
      case AttributedSearch::Outcome::stopped:
        if (search_.size_cut())
          return Error{ErrorCode::budget_exhausted,
                       "the derivation grew beyond " + std::to_string(options_.max_nodes) + " nodes",
                       {Problem{"", "size bound reached"}}};
        return Error{ErrorCode::budget_exhausted,
                     "no derivation satisfying the attribute conditions was found within " +
                         std::to_string(options_.max_attempts) + " rule choices: " + checks_.reasons(),
                     {Problem{"", "attempt bound reached"}}};
      case AttributedSearch::Outcome::exhausted:
        break;
    }
    if (search_.depth_cut())
      return Error{ErrorCode::budget_exhausted,
                   "no derivation satisfies the attribute conditions within max_depth = " +
                       std::to_string(options_.max_depth) + ": " + checks_.reasons() +
                       "; raise max_depth or bound the recursion with a condition",
                   {Problem{"/max_depth", "depth bound reached"}}};
    return Error{ErrorCode::unsolvable,
                 "no derivation satisfies the attribute conditions: " + checks_.reasons(),
                 {Problem{"", checks_.reasons()}}};
  }

 private:
  const SampleOptions& options_;
  AttributeChecks checks_;
  AttributedSearch search_;
};

// One sample; `attributed` serves a grammar with user attributes.
Expected<Sample> draw_one(const Grammar& grammar, Random& random, const SampleOptions& options,
                          AttributedSampler* attributed) {
  auto start = grammar.start();
  if (start.empty()) return Error::invalid("the grammar has no start symbol");
  const SymbolId root = start.size() == 1 ? start[0] : start[random.below(start.size())];
  const double log_start = start.size() == 1 ? 0.0 : -std::log(static_cast<double>(start.size()));
  if (attributed) return attributed->draw(root, log_start, random);
  Sample sample;
  auto& nodes = sample.tree.nodes;
  nodes.push_back(DerivationNode{root, std::nullopt, 1.0, {}, {}});
  sample.log_probability = log_start;

  // Without conditions nothing can fail, so there is nothing to search: one draw per nonterminal,
  // depth-first, leftmost first: the draws happen in the order a reader expands the tree.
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
    const auto rules = grammar.rules_of(symbol);
    const grammar::RuleId r = rules[weighted_pick(grammar, rules, random.uniform())];
    const grammar::Rule& rule = grammar.rule(r);
    if (nodes.size() + rule.rhs.size() > options.max_nodes)
      return Error{ErrorCode::budget_exhausted,
                   "the derivation grew beyond " + std::to_string(options.max_nodes) + " nodes",
                   {Problem{"", "size bound reached"}}};
    nodes[index].rule = r;
    nodes[index].p = rule.p;
    sample.log_probability += std::log(rule.p);
    const auto first_child = static_cast<std::uint32_t>(nodes.size());
    for (SymbolId s : rule.rhs) nodes.push_back(DerivationNode{s, std::nullopt, 1.0, {}, {}});
    auto& children = nodes[index].children;
    for (std::uint32_t k = 0; k < rule.rhs.size(); ++k) children.push_back(first_child + k);
    for (std::uint32_t k = static_cast<std::uint32_t>(rule.rhs.size()); k-- > 0;)
      stack.emplace_back(first_child + k, depth + 1);
  }
  sample.probability = std::exp(sample.log_probability);
  return sample;
}

}  // namespace

Expected<Sample> sample_one(const Grammar& grammar, Random& random, const SampleOptions& options) {
  if (!grammar.attributes()) return draw_one(grammar, random, options, nullptr);
  AttributedSampler attributed(grammar, options);
  return draw_one(grammar, random, options, &attributed);
}

std::vector<Problem> check_sample(std::size_t n, const SampleOptions& options) {
  std::vector<Problem> problems;
  if (n < 1 || n > limits::kMaxSamples)
    problems.push_back({"/n", "must be between 1 and " + std::to_string(limits::kMaxSamples)});
  if (options.max_depth < 1 || options.max_depth > limits::kMaxSampleDepth)
    problems.push_back({"/max_depth", "must be between 1 and " + std::to_string(limits::kMaxSampleDepth)});
  return problems;
}

Expected<std::vector<Sample>> sample(const Grammar& grammar, std::size_t n, std::uint64_t seed,
                                     const SampleOptions& options) {
  if (auto problems = check_sample(n, options); !problems.empty()) {
    std::string message;  // "n must be between 1 and 10000; max_depth …"
    for (const auto& p : problems)
      message += (message.empty() ? "" : "; ") + p.where.substr(1) + " " + p.message;
    return Error::invalid(std::move(message), std::move(problems));
  }
  std::optional<AttributedSampler> attributed;
  if (grammar.attributes()) attributed.emplace(grammar, options);
  std::vector<Sample> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Random random = Random::stream(seed, i);
    auto s = draw_one(grammar, random, options, attributed ? &*attributed : nullptr);
    if (!s) {
      Error e = s.take_error();
      e.message = "sample " + std::to_string(i) + ": " + e.message;
      return e;
    }
    out.push_back(std::move(*s));
  }
  return out;
}

}  // namespace mpseq::derivation
