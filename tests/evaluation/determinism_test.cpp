// A seed makes a request reproducible: the same seed and inputs give the same result, and
// evaluations on 8 threads at once agree with serial ones (the model is shared read-only).
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "engine/evaluation/evaluate.hpp"
#include "support/pick_and_place.hpp"
#include "support/worlds.hpp"

namespace mpseq::evaluation {
namespace {

// Everything a result says except the wall time, bit for bit.
void expect_same(const Result& a, const Result& b) {
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.stats.evaluations, b.stats.evaluations);
  EXPECT_EQ(a.stats.backtracks, b.stats.backtracks);
  EXPECT_EQ(a.stats.conditionings, b.stats.conditionings);
  ASSERT_EQ(a.sequences.size(), b.sequences.size());
  for (std::size_t i = 0; i < a.sequences.size(); ++i) {
    const auto& x = a.sequences[i];
    const auto& y = b.sequences[i];
    EXPECT_EQ(x.terminals, y.terminals);
    EXPECT_EQ(x.probability, y.probability);
    ASSERT_EQ(x.steps.size(), y.steps.size());
    for (std::size_t s = 0; s < x.steps.size(); ++s) {
      EXPECT_EQ(x.steps[s].end, y.steps[s].end);
      EXPECT_EQ(x.steps[s].trajectory.mean, y.steps[s].trajectory.mean);
      EXPECT_EQ(x.steps[s].trajectory.std, y.steps[s].trajectory.std);
      ASSERT_EQ(x.steps[s].consumed.size(), y.steps[s].consumed.size());
      for (std::size_t c = 0; c < x.steps[s].consumed.size(); ++c)
        EXPECT_EQ(x.steps[s].consumed[c].phase, y.steps[s].consumed[c].phase);
    }
    EXPECT_EQ(x.tree.size(), y.tree.size());
  }
}

struct Scenario {
  std::shared_ptr<const grammar::Grammar> g = testing::make_grammar(R"(
START -> MOVE (1.0)
MOVE -> X MOVE (0.4) | X (0.6)
X -> a (0.3) | b (0.3) | c (0.4)
)");
  std::shared_ptr<const primitives::Library> lib = testing::star_library(
      {{"a", testing::star_end(0, 3)}, {"b", testing::star_end(1, 3)}, {"c", testing::star_end(2, 3)}});
  Request request(std::uint64_t seed) const {
    Request r;
    r.seed = seed;
    r.n = 8;
    r.transition = testing::make_point(*lib, {{"x", 0.0}, {"y", 0.0}});
    const auto e = testing::star_end(1, 3);
    r.viapoints.push_back({testing::make_point(*lib, {{"x", e[0]}, {"y", e[1]}}), "b's end"});
    return r;
  }
};

TEST(Determinism, SameSeedSameResult) {
  Scenario s;
  for (std::uint64_t seed : {0u, 1u, 42u}) {
    auto a = evaluate(*s.g, *s.lib, s.request(seed));
    auto b = evaluate(*s.g, *s.lib, s.request(seed));
    ASSERT_TRUE(a && b);
    expect_same(*a, *b);
  }
}

TEST(Determinism, DifferentSeedsDiffer) {
  Scenario s;
  auto a = evaluate(*s.g, *s.lib, s.request(1));
  auto b = evaluate(*s.g, *s.lib, s.request(2));
  ASSERT_TRUE(a && b);
  bool differ = false;
  for (std::size_t i = 0; i < a->sequences.size(); ++i)
    differ = differ || a->sequences[i].terminals != b->sequences[i].terminals;
  EXPECT_TRUE(differ);
}

TEST(Determinism, EightThreadsAgreeWithSerial) {
  Scenario s;
  const auto pp_grammar = testing::make_grammar(testing::kPickAndPlaceGrammar);
  const auto pp_library = testing::pick_and_place_library();
  const Request pp = testing::pick_and_place_request(*pp_library, 0.70, 0.30, 0.50, -0.15);
  constexpr int kThreads = 8, kRounds = 6;
  std::vector<Result> serial;
  for (int t = 0; t < kThreads; ++t) {
    auto r = t % 2 ? evaluate(*pp_grammar, *pp_library, pp)
                   : evaluate(*s.g, *s.lib, s.request(static_cast<std::uint64_t>(t)));
    ASSERT_TRUE(r);
    serial.push_back(std::move(r).value());
  }
  std::vector<std::vector<Result>> parallel(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < kRounds; ++round) {
        auto r = t % 2 ? evaluate(*pp_grammar, *pp_library, pp)
                       : evaluate(*s.g, *s.lib, s.request(static_cast<std::uint64_t>(t)));
        if (r) parallel[static_cast<std::size_t>(t)].push_back(std::move(r).value());
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(parallel[static_cast<std::size_t>(t)].size(), static_cast<std::size_t>(kRounds));
    for (const auto& r : parallel[static_cast<std::size_t>(t)])
      expect_same(serial[static_cast<std::size_t>(t)], r);
  }
}

}  // namespace
}  // namespace mpseq::evaluation
