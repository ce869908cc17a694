// Sampling with user attributes: the conditions hold in every sample (aⁿbⁿcⁿ, the paper's eq. (3)),
// pruning and backtracking stay reproducible, run-time errors make a rule unproducible, and no
// grammar can make the sampler run away.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/derivation/sampler.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::derivation {
namespace {

using namespace grammar;

std::string read_example(const std::string& path) {
  std::ifstream in(std::string(MPSEQ_SOURCE_DIR) + "/examples/" + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Grammar build(const std::string& text) {
  auto spec = parse_notation(text);
  EXPECT_TRUE(spec) << (spec ? "" : spec.error().message);
  auto problems = validate(*spec);
  for (const auto& p : problems) ADD_FAILURE() << p.where << ": " << p.message;
  auto g = Grammar::build(std::move(*spec));
  EXPECT_TRUE(g) << (g ? "" : g.error().message);
  return std::move(*g);
}

std::string sentence(const Grammar& g, const Sample& s) {
  std::string out;
  for (SymbolId t : s.terminals) out += g.symbol_name(t);
  return out;
}

// The value of attribute `name` at a tree node.
Value value_at(const Grammar& g, const DerivationNode& node, const std::string& name) {
  const auto declared = g.attributes()->attributes_of(node.symbol);
  for (std::size_t k = 0; k < declared.size(); ++k)
    if (declared[k].name == name) return node.attributes.at(k);
  ADD_FAILURE() << "no attribute " << name;
  return Value{};
}

TEST(AttributeSampler, EverySampleOfAnbncnIsAnBnCnAndEveryNUpToTheBoundOccurs) {
  const Grammar g = build(read_example("anbncn/anbncn.txt"));
  const std::size_t n = 4000;
  auto samples = sample(g, n, 7);
  ASSERT_TRUE(samples) << samples.error().message;
  std::map<std::size_t, std::size_t> count;
  for (const auto& s : *samples) {
    const std::string w = sentence(g, s);
    const std::size_t k = w.size() / 3;
    ASSERT_EQ(w, std::string(k, 'a') + std::string(k, 'b') + std::string(k, 'c')) << w;
    ASSERT_GE(k, 1u);
    ASSERT_LE(k, 5u);
    ++count[k];
    // The counted n arrives at the root's A, and its leaves agree.
    const auto& root = s.tree.nodes[0];
    EXPECT_EQ(value_at(g, root, "max_depth"), Value::integer(5));
    EXPECT_EQ(value_at(g, s.tree.nodes[root.children[0]], "n"), Value::integer(static_cast<std::int64_t>(k)));
    EXPECT_EQ(value_at(g, s.tree.nodes[root.children[1]], "n"), Value::integer(static_cast<std::int64_t>(k)));
  }
  EXPECT_EQ(count.size(), 5u);
  // A stops with 1/2 at each level until the bound forces it: P(n) = 2^-n, P(5) = 2^-4.
  for (std::size_t k = 1; k <= 5; ++k) {
    const double p = k < 5 ? std::pow(0.5, static_cast<double>(k)) : 0.0625;
    const double sd = std::sqrt(n * p * (1 - p));
    EXPECT_NEAR(static_cast<double>(count[k]), n * p, 5 * sd) << "n = " << k;
  }
}

TEST(AttributeSampler, AnbncnWithALargerBoundReachesIt) {
  std::string text = read_example("anbncn/anbncn.txt");
  const auto at = text.find("max_depth = 5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "max_depth = 2");
  const Grammar g = build(text);
  auto samples = sample(g, 200, 1);
  ASSERT_TRUE(samples);
  std::set<std::string> seen;
  for (const auto& s : *samples) seen.insert(sentence(g, s));
  EXPECT_EQ(seen, (std::set<std::string>{"abc", "aabbcc"}));
}

TEST(AttributeSampler, Equation3DepthEqualsTheRecursionCount) {
  const Grammar g = build(read_example("anbncn/paper_eq3.txt"));
  auto samples = sample(g, 3000, 11);
  ASSERT_TRUE(samples) << samples.error().message;
  std::map<std::int64_t, std::size_t> depths;
  for (const auto& s : *samples) {
    const std::string w = sentence(g, s);
    const std::size_t k = w.size() / 2;
    ASSERT_EQ(w, std::string(k, 'a') + std::string(k, 'b'));
    // Walk the spine of A's: each level's max_depth is one less, and depth counts the levels.
    std::uint32_t node = s.tree.nodes[0].children[0];
    std::int64_t levels = 0, max_depth = 3;
    std::vector<std::uint32_t> spine;
    for (;;) {
      const auto& a = s.tree.nodes[node];
      ASSERT_EQ(g.symbol_name(a.symbol), "A");
      EXPECT_EQ(value_at(g, a, "max_depth"), Value::integer(max_depth));
      spine.push_back(node);
      ++levels;
      --max_depth;
      if (a.children.size() == 2) break;
      node = a.children[1];
    }
    EXPECT_EQ(levels, static_cast<std::int64_t>(k));
    for (std::size_t i = 0; i < spine.size(); ++i)  // depth at each A: the levels below it, itself included
      EXPECT_EQ(value_at(g, s.tree.nodes[spine[i]], "depth"),
                Value::integer(levels - static_cast<std::int64_t>(i)));
    ++depths[value_at(g, s.tree.nodes[spine[0]], "depth").i];
  }
  // cond(A1.max_depth > 0) with max_depth = 3 allows three recursions: depth 1 to 4, each seen.
  EXPECT_EQ(depths.size(), 4u);
  EXPECT_EQ(depths.begin()->first, 1);
  EXPECT_EQ(depths.rbegin()->first, 4);
  EXPECT_NEAR(static_cast<double>(depths[1]) / 3000, 0.7, 0.03);
}

TEST(AttributeSampler, ReproducibleFromTheSeedAndIndependentOfN) {
  const Grammar g = build(read_example("anbncn/anbncn.txt"));
  auto a = sample(g, 50, 99);
  auto b = sample(g, 50, 99);
  auto c = sample(g, 10, 99);
  auto d = sample(g, 50, 100);
  ASSERT_TRUE(a && b && c && d);
  bool differs = false;
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ((*a)[i].terminals, (*b)[i].terminals);
    EXPECT_EQ((*a)[i].log_probability, (*b)[i].log_probability);
    if (i < 10) {
      EXPECT_EQ((*a)[i].terminals, (*c)[i].terminals);
    }
    differs = differs || (*a)[i].terminals != (*d)[i].terminals;
  }
  EXPECT_TRUE(differs);
}

// Conditions that never fail change nothing: the same draws pick the same rules as the plain PCFG.
TEST(AttributeSampler, ConditionsThatAlwaysHoldSampleThePlainGrammarsSentences) {
  const Grammar plain = build("START -> A (1.00)\nA -> a b (0.70) | a A b (0.30)\n");
  const Grammar attributed = build(
      "@attribute A inherited int k = 0\n@attribute A synthesized int n\nSTART -> A (1.00)\n"
      "A -> a b (0.70)\n  A.n = 1\n  cond(A.k >= 0)\nA -> a A b (0.30)\n  A2.k = A1.k + 1\n  A1.n = A2.n + "
      "1\n"
      "  cond(A1.n == A2.n + 1)\n");
  auto p = sample(plain, 500, 5);
  auto q = sample(attributed, 500, 5);
  ASSERT_TRUE(p && q);
  for (std::size_t i = 0; i < 500; ++i) {
    ASSERT_EQ(sentence(plain, (*p)[i]), sentence(attributed, (*q)[i])) << i;
    EXPECT_DOUBLE_EQ((*p)[i].probability, (*q)[i].probability);
  }
}

// A condition on synthesized values is an assert: a derivation that fails it is abandoned and the
// most recent choice is drawn again, until one passes.
TEST(AttributeSampler, SynthesizedConditionsBacktrack) {
  const Grammar g = build(
      "@attribute A synthesized int n\nSTART -> A (1.00)\n  cond(A.n == 3)\n"
      "A -> a (0.50)\n  A.n = 1\nA -> a A (0.50)\n  A1.n = A2.n + 1\n");
  auto samples = sample(g, 300, 3);
  ASSERT_TRUE(samples) << samples.error().message;
  for (const auto& s : *samples) {
    EXPECT_EQ(sentence(g, s), "aaa");
    EXPECT_DOUBLE_EQ(s.probability, 0.125);  // the rules of the derivation kept, not of those abandoned
    EXPECT_EQ(s.tree.nodes.size(), 7u);      // START, A, a, A, a, A, a: nothing left of the attempts
  }
}

// Each node is the child of exactly one parent, every child index is inside the tree, and the
// leaves read left to right are the sample's terminals.
void expect_consistent_tree(const Grammar& g, const Sample& s) {
  const auto& nodes = s.tree.nodes;
  std::vector<int> parents(nodes.size(), 0);
  for (const auto& n : nodes)
    for (auto c : n.children) {
      ASSERT_LT(c, nodes.size());
      ++parents[c];
    }
  for (std::size_t i = 1; i < nodes.size(); ++i) EXPECT_EQ(parents[i], 1) << "node " << i;
  std::vector<SymbolId> leaves;
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const auto i = stack.back();
    stack.pop_back();
    if (g.is_terminal(nodes[i].symbol)) leaves.push_back(nodes[i].symbol);
    for (auto it = nodes[i].children.rbegin(); it != nodes[i].children.rend(); ++it) stack.push_back(*it);
  }
  EXPECT_EQ(leaves, s.terminals);
}

// A case fuzz_grammar_notation reaches (a heap-use-after-free when mishandled): B is expanded, its
// child's condition fails, and backtracking goes back into A, before B. B's node is kept but must
// be expanded afresh, not appended to.
TEST(AttributeSampler, BacktrackingIntoALeftSiblingExpandsTheRightOneAfresh) {
  const Grammar g = build(
      "@attribute A synthesized int n\n@attribute B inherited int n\n@attribute C inherited int n\n"
      "START -> A B (1.00)\n  B.n = A.n\n"
      "A -> a (0.50)\n  A.n = 1\nA -> a A (0.50)\n  A1.n = A2.n + 1\n"
      "B -> C (1.00)\n  C.n = B.n\n"
      "C -> c (1.00)\n  cond(C.n == 3)\n");
  auto samples = sample(g, 200, 11);
  ASSERT_TRUE(samples) << samples.error().message;
  for (const auto& s : *samples) {
    EXPECT_EQ(sentence(g, s), "aaac");
    EXPECT_EQ(s.tree.nodes.size(), 10u);  // START, A, a, A, a, A, a, B, C, c
    expect_consistent_tree(g, s);
  }
}

// The fuzzer's input itself: aⁿbⁿcⁿ with a C that can never end. A clear error, not a crash.
TEST(AttributeSampler, AnUnsatisfiableRightSiblingIsAnErrorAfterBacktracking) {
  std::string text = read_example("anbncn/anbncn.txt");
  const auto at = text.find("cond(C.n == 1)");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "cond(C.n == 0)");
  const Grammar g = build(text);
  auto samples = sample(g, 7, 2);
  ASSERT_FALSE(samples);
  EXPECT_NE(samples.error().message.find("attribute conditions"), std::string::npos)
      << samples.error().message;
}

TEST(AttributeSampler, RunTimeErrorsMakeTheRuleUnproducible) {
  // 10 / S.zero divides by zero: the first rule can never be used, the second always is.
  const Grammar g =
      build("@attribute S inherited int zero = 0\nS -> x (0.90)\n  cond(10 / S.zero > 1)\nS -> y (0.10)\n");
  auto samples = sample(g, 100, 1);
  ASSERT_TRUE(samples) << samples.error().message;
  for (const auto& s : *samples) EXPECT_EQ(sentence(g, s), "y");

  const Grammar none = build("@attribute S inherited int zero = 0\nS -> x (1.00)\n  cond(10 / S.zero > 1)\n");
  auto failed = sample(none, 1, 1);
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().code, ErrorCode::unsolvable);
  EXPECT_NE(failed.error().message.find("cond(10 / S.zero > 1): division by zero (at character 4)"),
            std::string::npos)
      << failed.error().message;
}

TEST(AttributeSampler, OverflowAtRunTimeIsAReasonNotUndefinedBehaviour) {
  // n grows tenfold a level; START wants a negative n, which only overflow could give.
  const Grammar g = build(
      "@attribute A synthesized int n\nSTART -> A (1.00)\n  cond(A.n < 0)\n"
      "A -> a (0.50)\n  A.n = 1\nA -> a A (0.50)\n  A1.n = A2.n * 10\n");
  SampleOptions options;
  options.max_depth = 40;
  auto s = sample(g, 1, 2, options);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("integer overflow in '*'"), std::string::npos) << s.error().message;
}

// Conditions can ask for more recursion than any bound allows; the depth bound cuts each attempt
// and the sampler reports it instead of running on.
TEST(AttributeSampler, ConditionsThatWouldRecurseForeverStopAtTheBounds) {
  const Grammar g = build(
      "@attribute A inherited int k = 0\nSTART -> A (1.00)\n"
      "A -> a (0.50)\n  cond(A.k > 1000000)\nA -> a A (0.50)\n  A2.k = A1.k + 1\n");
  auto s = sample(g, 1, 1);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::budget_exhausted);
  EXPECT_NE(s.error().message.find("max_depth = 64"), std::string::npos) << s.error().message;

  // Twelve independent binary choices and an assert no combination meets: 4096 leaves, cut short.
  std::string text =
      "@attribute B synthesized int v\nSTART -> B B B B B B B B B B B B (1.00)\n  cond($12.v < 0)\n"
      "B -> x (0.50)\n  B.v = 0\nB -> y (0.50)\n  B.v = 1\n";
  const Grammar wide = build(text);
  SampleOptions options;
  options.max_attempts = 1000;
  auto w = sample(wide, 1, 1, options);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, ErrorCode::budget_exhausted);
  EXPECT_NE(w.error().message.find("within 1000 rule choices"), std::string::npos) << w.error().message;
}

}  // namespace
}  // namespace mpseq::derivation
