// Parsing with user attributes: the most probable context-free parse is evaluated in the same pass
// and checked against the conditions; the parse and sample handlers show the values and the verdict.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/grammar_handlers.hpp"
#include "api/grammar_json.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "engine/grammar/parser.hpp"

namespace mpseq::grammar {
namespace {

using nlohmann::json;

std::shared_ptr<const Grammar> anbncn() {
  std::ifstream in(std::string(MPSEQ_SOURCE_DIR) + "/examples/anbncn/anbncn.txt");
  std::stringstream s;
  s << in.rdbuf();
  auto g = api::load_grammar(s.str());
  EXPECT_TRUE(g) << (g ? "" : g.error().message);
  return *g;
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

TEST(AttributeParse, HandlersReportTheVerdictAndTheValues) {
  const auto g = anbncn();
  api::Request r;
  r.body = json({{"sequence", letters("aabbc")}}).dump();
  auto response = api::handle_parse(*g, r);
  ASSERT_EQ(response.status, 200) << response.body;
  json out = json::parse(response.body);
  EXPECT_EQ(out["best"]["conditions"],
            json({{"hold", false}, {"reason", "in a rule of 'C': cond(C.n == 1) is false"}}));

  r.body = json({{"sequence", letters("aabbcc")}}).dump();
  out = json::parse(api::handle_parse(*g, r).body);
  EXPECT_EQ(out["best"]["conditions"], json({{"hold", true}}));
  EXPECT_EQ(out["best"]["tree"]["children"][0]["attributes"], json({{"max_depth", 5}, {"n", 2}}));

  r.body = json({{"n", 20}, {"seed", 3}}).dump();
  response = api::handle_sample(*g, r);
  ASSERT_EQ(response.status, 200) << response.body;
  out = json::parse(response.body);
  for (const auto& s : out["samples"]) {
    const std::size_t k = s["terminals"].size() / 3;
    EXPECT_EQ(s["tree"]["children"][1]["attributes"]["n"], k);
  }
}

TEST(AttributeParse, PlainGrammarsAnswerAsBefore) {
  auto g = api::load_grammar("START -> A (1.00)\nA -> a b (0.70) | a A b (0.30)\n");
  ASSERT_TRUE(g);
  api::Request r;
  r.body = json({{"sequence", {"a", "a", "b", "b"}}}).dump();
  const json out = json::parse(api::handle_parse(**g, r).body);
  EXPECT_FALSE(out["best"].contains("conditions"));
  EXPECT_FALSE(out["best"]["tree"]["children"][0].contains("attributes"));
}

}  // namespace
}  // namespace mpseq::grammar
