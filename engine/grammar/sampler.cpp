#include "engine/grammar/sampler.hpp"

#include <algorithm>
#include <cmath>

#include "engine/grammar/attribute_program.hpp"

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

// The draw among the rules still allowed, as choose_rule does among all: the same u picks the same
// rule when nothing was pruned. `left` holds rules with p > 0 only.
std::size_t choose_among(const Grammar& grammar, const std::vector<RuleId>& left, double u) {
  double total = 0.0;
  for (RuleId r : left) total += grammar.rule(r).p;
  const double target = u * total;
  double cumulative = 0.0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    cumulative += grammar.rule(left[i]).p;
    if (target < cumulative) return i;
  }
  return left.size() - 1;
}

// Top-down with chronological backtracking (see sampler.hpp). The open nonterminals from the root
// to the current one form the path; a choice keeps a copy of it, so going back restores it.
class AttributedSampler {
 public:
  AttributedSampler(const Grammar& grammar, const AttributeProgram& program, Random& random,
                    const SampleOptions& options)
      : g_(grammar), program_(program), random_(random), options_(options) {}

  Expected<Sample> run(SymbolId root, double log_start) {
    sample_.tree.nodes.push_back(DerivationNode{root, std::nullopt, 1.0, {}, {}});
    sample_.log_probability = log_start;
    const auto values = program_.root_values(root);
    bool ok = open(0, 1, values);
    for (;;) {
      if (budget_hit_) return budget_error();
      if (!ok) {
        ok = backtrack();
        if (budget_hit_) return budget_error();
        if (!ok) return exhausted();
        continue;
      }
      if (path_.empty()) break;
      ok = step();
    }
    sample_.probability = std::exp(sample_.log_probability);
    return std::move(sample_);
  }

 private:
  struct Open {
    std::uint32_t node;
    std::size_t depth;
    AttributeProgram::Frame frame;
  };
  struct Choice {
    std::vector<Open> path;
    std::uint32_t node;
    std::size_t depth;
    std::size_t nodes_mark, terminals_mark;
    double log_probability;
    std::vector<RuleId> left;
    std::vector<AttributeProgram::Frame> frames;  // per rule left, entered
  };

  // A nonterminal node to expand: the rules its entry conditions allow become a choice.
  bool open(std::uint32_t node, std::size_t depth, std::span<const Value> inherited) {
    const SymbolId symbol = sample_.tree.nodes[node].symbol;
    if (depth > options_.max_depth) {
      depth_cut_ = true;
      note("the derivation grew deeper than max_depth = " + std::to_string(options_.max_depth) +
           " at nonterminal '" + g_.symbol_name(symbol) + "'");
      return false;
    }
    Choice c{path_, node, depth, sample_.tree.nodes.size(), sample_.terminals.size(),
             sample_.log_probability, {}, {}};
    for (RuleId r : g_.rules_of(symbol)) {
      if (!(g_.rule(r).p > 0.0)) continue;
      AttributeProgram::Frame frame;
      auto verdict = program_.enter(r, inherited, frame);
      if (!verdict.ok) {
        note(verdict.reason);
        continue;
      }
      c.left.push_back(r);
      c.frames.push_back(std::move(frame));
    }
    if (c.left.empty()) return false;
    choices_.push_back(std::move(c));
    return pick(choices_.back());
  }

  // Draws one of the choice's rules left and applies it.
  bool pick(Choice& c) {
    if (++attempts_ > options_.max_attempts) {
      budget_hit_ = true;
      return false;
    }
    const std::size_t i = choose_among(g_, c.left, random_.uniform());
    const RuleId r = c.left[i];
    AttributeProgram::Frame frame = std::move(c.frames[i]);
    c.left.erase(c.left.begin() + static_cast<std::ptrdiff_t>(i));
    c.frames.erase(c.frames.begin() + static_cast<std::ptrdiff_t>(i));

    auto& nodes = sample_.tree.nodes;
    const Rule& rule = g_.rule(r);
    if (nodes.size() + rule.rhs.size() > options_.max_nodes) {
      budget_hit_ = true;
      size_hit_ = true;
      return false;
    }
    nodes[c.node].rule = r;
    nodes[c.node].p = rule.p;
    sample_.log_probability += std::log(rule.p);
    const auto first_child = static_cast<std::uint32_t>(nodes.size());
    for (SymbolId s : rule.rhs) nodes.push_back(DerivationNode{s, std::nullopt, 1.0, {}, {}});
    // Fresh children: backtracking to an earlier choice truncates the nodes after its mark but
    // leaves nodes before it that later choices expanded (a right sibling) as they were.
    auto& children = nodes[c.node].children;
    children.clear();
    nodes[c.node].attributes.clear();
    for (std::uint32_t k = 0; k < rule.rhs.size(); ++k) children.push_back(first_child + k);
    path_.push_back(Open{c.node, c.depth, std::move(frame)});
    return true;
  }

  // One move of the pass at the innermost open nonterminal.
  bool step() {
    Open& top = path_.back();
    const Rule& rule = g_.rule(top.frame.rule);
    if (top.frame.next == rule.rhs.size()) {
      auto verdict = program_.exit(top.frame);
      if (!verdict.ok) return fail(verdict);
      auto values = program_.node_values(top.frame);
      sample_.tree.nodes[top.node].attributes.assign(values.begin(), values.end());
      std::vector<Value> done(values.begin(), values.end());
      path_.pop_back();
      if (path_.empty()) return true;
      return check(program_.after_child(path_.back().frame, done));
    }
    if (auto verdict = program_.before_child(top.frame); !verdict.ok) return fail(verdict);
    const std::uint32_t child = sample_.tree.nodes[top.node].children[top.frame.next];
    const SymbolId symbol = sample_.tree.nodes[child].symbol;
    if (g_.is_terminal(symbol)) {
      sample_.terminals.push_back(symbol);
      return check(program_.after_child(top.frame, {}));
    }
    auto inherited = program_.child_values(top.frame);
    const std::vector<Value> values(inherited.begin(), inherited.end());
    return open(child, top.depth + 1, values);
  }

  bool fail(const AttributeProgram::Verdict& verdict) {
    note(verdict.reason);
    return false;
  }
  // Why attempts failed: the distinct reasons, the first few, with how often.
  void note(const std::string& reason) {
    for (auto& [r, n] : reasons_)
      if (r == reason) {
        ++n;
        return;
      }
    if (reasons_.size() < 4) reasons_.emplace_back(reason, 1);
  }
  std::string reasons() const {
    if (reasons_.empty()) return "no rule applies";
    std::string out;
    for (const auto& [r, n] : reasons_)
      out += (out.empty() ? "" : "; ") + r + (n > 1 ? " (" + std::to_string(n) + " times)" : "");
    return out;
  }
  bool check(const AttributeProgram::Verdict& verdict) { return verdict.ok || fail(verdict); }

  bool backtrack() {
    while (!choices_.empty()) {
      Choice& c = choices_.back();
      if (c.left.empty()) {
        choices_.pop_back();
        continue;
      }
      path_ = c.path;
      sample_.tree.nodes.resize(c.nodes_mark);
      sample_.tree.nodes[c.node].children.clear();
      sample_.tree.nodes[c.node].rule.reset();
      sample_.tree.nodes[c.node].p = 1.0;
      sample_.tree.nodes[c.node].attributes.clear();
      sample_.terminals.resize(c.terminals_mark);
      sample_.log_probability = c.log_probability;
      return pick(c);
    }
    return false;
  }

  Error budget_error() const {
    if (size_hit_)
      return Error{ErrorCode::budget_exhausted,
                   "the derivation grew beyond " + std::to_string(options_.max_nodes) + " nodes",
                   {Problem{"", "size bound reached"}}};
    return Error{ErrorCode::budget_exhausted,
                 "no derivation satisfying the attribute conditions was found within " +
                     std::to_string(options_.max_attempts) + " rule choices: " + reasons(),
                 {Problem{"", "attempt bound reached"}}};
  }
  Error exhausted() const {
    if (depth_cut_)
      return Error{ErrorCode::budget_exhausted,
                   "no derivation satisfies the attribute conditions within max_depth = " +
                       std::to_string(options_.max_depth) + ": " + reasons() +
                       "; raise max_depth or bound the recursion with a condition",
                   {Problem{"/max_depth", "depth bound reached"}}};
    return Error{ErrorCode::unsolvable, "no derivation satisfies the attribute conditions: " + reasons(),
                 {Problem{"", reasons()}}};
  }

  const Grammar& g_;
  const AttributeProgram& program_;
  Random& random_;
  const SampleOptions& options_;
  Sample sample_;
  std::vector<Open> path_;
  std::vector<Choice> choices_;
  std::vector<std::pair<std::string, std::size_t>> reasons_;
  std::size_t attempts_ = 0;
  bool depth_cut_ = false, budget_hit_ = false, size_hit_ = false;
};

}  // namespace

Expected<Sample> sample_one(const Grammar& grammar, Random& random, const SampleOptions& options) {
  auto start = grammar.start();
  if (start.empty()) return Error::invalid("the grammar has no start symbol");
  const SymbolId root = start.size() == 1 ? start[0] : start[random.below(start.size())];
  if (const AttributeProgram* program = grammar.attributes())
    return AttributedSampler(grammar, *program, random, options)
        .run(root, start.size() == 1 ? 0.0 : -std::log(static_cast<double>(start.size())));

  Sample sample;
  auto& nodes = sample.tree.nodes;
  nodes.push_back(DerivationNode{root, std::nullopt, 1.0, {}, {}});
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
    for (SymbolId s : rule.rhs) nodes.push_back(DerivationNode{s, std::nullopt, 1.0, {}, {}});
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
