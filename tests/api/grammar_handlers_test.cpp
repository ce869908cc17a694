// The parse and sample handlers with user attributes: the verdict of the conditions and the values
// at each node; a plain grammar's answer has neither.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/grammar_handlers.hpp"
#include "api/grammar_json.hpp"
#include "grammar/fixtures.hpp"

namespace mpseq::grammar {
namespace {

using nlohmann::json;

std::shared_ptr<const Grammar> anbncn() {
  auto g = api::load_grammar(testing::read_example("anbncn/anbncn.txt"));
  EXPECT_TRUE(g) << (g ? "" : g.error().message);
  return *g;
}

std::vector<std::string> letters(const std::string& w) {
  std::vector<std::string> out;
  for (char c : w) out.emplace_back(1, c);
  return out;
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
