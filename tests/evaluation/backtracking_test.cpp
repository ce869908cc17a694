// §II-C: when a later symbol fails, the evaluation backtracks into the next result of an earlier
// nonterminal. Here A's likelier first result (a1) makes B fail; only A's next result (a2) works.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/pick_and_place.hpp"
#include "support/primitives/worlds.hpp"

namespace mpseq::evaluation {
namespace {

std::string joined(const grammar::Grammar& g, const std::vector<grammar::SymbolId>& ids) {
  std::string out;
  for (auto id : ids) out += (out.empty() ? "" : " ") + g.symbol_name(id);
  return out;
}

// a1 ends at (1, 0), a2 at (-1, 0), b at (0, -1). The goal (-0.5, -0.5) lies on b's path only when
// b starts from a2's end.
struct Fixture {
  std::shared_ptr<const primitives::Library> lib =
      testing::star_library({{"a1", {1.0, 0.0}}, {"a2", {-1.0, 0.0}}, {"b", {0.0, -1.0}}, {"c", {0.0, 1.0}}});
  Request request() const {
    Request r;
    r.transition = testing::make_point(*lib, {{"x", 0.0}, {"y", 0.0}});
    r.targets.push_back({"goal", {{testing::make_point(*lib, {{"x", -0.5}, {"y", -0.5}}), "g"}}});
    return r;
  }
};

TEST(Backtracking, IntoTheNextResultOfAnEarlierNonterminal) {
  Fixture f;
  const auto g = testing::make_grammar(
      "START -> A B (1.0)\nA -> a1 (0.9) | a2 (0.1)\nB -> b (1.0)\n@terminal b keywords=goal\n");
  int backtracked = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Request r = f.request();
    r.seed = seed;
    auto result = evaluate(*g, *f.lib, r);
    ASSERT_TRUE(result);
    ASSERT_EQ(result->status, Status::solved) << result->reason;
    EXPECT_EQ(joined(*g, result->sequences[0].terminals), "a2 b");
    EXPECT_DOUBLE_EQ(result->sequences[0].probability, 0.1);
    if (result->stats.backtracks > 0) ++backtracked;
  }
  // a1 is drawn first with probability 0.9: most seeds needed the backtrack to get anywhere.
  EXPECT_GT(backtracked, 25);
}

TEST(Backtracking, WithoutTheAlternativeTheSameRequestIsUnsolvable) {
  Fixture f;
  const auto g =
      testing::make_grammar("START -> A B (1.0)\nA -> a1 (1.0)\nB -> b (1.0)\n@terminal b keywords=goal\n");
  auto result = evaluate(*g, *f.lib, f.request());
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, Status::unsolvable);
}

TEST(Backtracking, ThroughSeveralLevelsAndSiblings) {
  // The failing symbol (B) comes after a nested nonterminal whose own first results must all be
  // exhausted: A -> P Q, and only P = a2 (deep inside) lets b reach the goal after Q = c... then b.
  // c ends at (0, 1), so Q must not be c: Q -> c | a2, and the goal is on the path a2 -> b.
  Fixture f;
  const auto g = testing::make_grammar(R"(
START -> A B (1.0)
A -> P Q (1.0)
P -> a1 (0.5) | c (0.5)
Q -> c (0.7) | a1 (0.2) | a2 (0.1)
B -> b (1.0)
@terminal b keywords=goal
)");
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Request r = f.request();
    r.seed = seed;
    auto result = evaluate(*g, *f.lib, r);
    ASSERT_TRUE(result);
    ASSERT_EQ(result->status, Status::solved) << result->reason;
    const auto text = joined(*g, result->sequences[0].terminals);
    EXPECT_TRUE(text == "a1 a2 b" || text == "c a2 b") << text;
    // The failed derivations before it were each abandoned for the next alternative.
    EXPECT_EQ(result->stats.derivations, 1u);
  }
}

}  // namespace
}  // namespace mpseq::evaluation
