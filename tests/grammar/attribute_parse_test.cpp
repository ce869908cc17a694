// Parsing with user attributes: the most probable context-free parse is evaluated in the same pass
// and checked against the conditions.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/grammar/validation.hpp"

namespace mpseq::grammar {
namespace {

std::shared_ptr<const Grammar> anbncn() {
  std::ifstream in(std::string(MPSEQ_SOURCE_DIR) + "/examples/anbncn/anbncn.txt");
  std::stringstream s;
  s << in.rdbuf();
  auto spec = parse_notation(s.str());
  EXPECT_TRUE(spec) << (spec ? "" : spec.error().message);
  EXPECT_TRUE(validate(*spec).empty());
  auto g = Grammar::build(std::move(*spec));
  EXPECT_TRUE(g) << (g ? "" : g.error().message);
  return std::make_shared<const Grammar>(std::move(*g));
}

std::vector<std::string> letters(const std::string& w) {
  std::vector<std::string> out;
  for (char c : w) out.emplace_back(1, c);
  return out;
}

AttributeProgram::Verdict check(const Grammar& g, const std::string& w, Derivation* tree = nullptr) {
  auto names = letters(w);
  auto seq = to_sequence(g, names);
  EXPECT_TRUE(seq);
  auto parsed = parse(g, *seq);
  EXPECT_TRUE(parsed && parsed->best) << w;
  auto verdict = g.attributes()->evaluate(g, parsed->best->tree);
  if (tree) *tree = parsed->best->tree;
  return verdict;
}

TEST(AttributeParse, TheConditionsDecideWhatTheContextFreeParseAccepts) {
  const auto g = anbncn();
  for (const char* w : {"abc", "aabbcc", "aaaaabbbbbccccc"}) EXPECT_TRUE(check(*g, w).ok) << w;
  auto v = check(*g, "aabbc");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.reason, "in a rule of 'C': cond(C.n == 1) is false");
  v = check(*g, "abbc");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.reason, "in a rule of 'B': cond(B1.n > 1) is false");
  // Six a's: A's recursion is pruned at max_depth = 5.
  v = check(*g, "aaaaaabbbbbbcccccc");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.reason, "in a rule of 'A': cond(A1.max_depth > 1) is false");

  Derivation tree;
  ASSERT_TRUE(check(*g, "aaabbbccc", &tree).ok);
  const auto& root = tree.nodes[0];
  EXPECT_EQ(tree.nodes[root.children[0]].attributes[1], Value::integer(3));  // A.n
}

}  // namespace
}  // namespace mpseq::grammar
