// A seed makes a request reproducible: the same seed and inputs give the same result, and
// evaluations on 8 threads at once agree with serial ones (the model is shared read-only). An
// adaptation cache shared between evaluations changes none of it.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "engine/evaluation/evaluate.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "support/evaluation/pick_and_place.hpp"
#include "support/primitives/worlds.hpp"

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

// Every request of these scenes, in every mode, with and without a shared adaptation cache.
std::vector<std::pair<std::string, Request>> cached_cases(const Scenario& s,
                                                          const primitives::Library& pp_library) {
  std::vector<std::pair<std::string, Request>> cases;
  for (std::uint64_t seed : {0u, 1u, 2u, 42u}) cases.emplace_back("star", s.request(seed));
  Request top = s.request(5);
  top.mode = Mode::top_k;
  top.k = 4;
  cases.emplace_back("star", top);
  for (double field_y : {-0.15, -0.30}) {
    Request pp = testing::pick_and_place_request(pp_library, 0.70, 0.30, 0.50, field_y);
    pp.n = 3;
    cases.emplace_back("pp", pp);
    pp.mode = Mode::most_probable;
    cases.emplace_back("pp", pp);
    pp.options.condition_on_transition = false;
    cases.emplace_back("pp", pp);
  }
  return cases;
}

TEST(Determinism, AnAdaptationCacheChangesNoResult) {
  Scenario s;
  const auto pp_grammar = testing::make_grammar(testing::kPickAndPlaceGrammar);
  const auto pp_library = testing::pick_and_place_library();
  const auto cases = cached_cases(s, *pp_library);
  primitives::AdaptationCache cache(64 << 20);
  Control control;
  control.adaptations = &cache;
  const auto run = [&](const std::pair<std::string, Request>& c, const Control& ctl) {
    return c.first == "star" ? evaluate(*s.g, *s.lib, c.second, ctl)
                             : evaluate(*pp_grammar, *pp_library, c.second, ctl);
  };
  int solved = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const auto before = cache.stats();
    for (const auto& c : cases) {
      auto plain = run(c, Control{});
      auto cached = run(c, control);
      ASSERT_TRUE(plain && cached);
      if (c.second.mode == Mode::sample) {
        ASSERT_EQ(plain->status, Status::solved)
            << c.first << " seed " << c.second.seed << " " << plain->reason;
      }
      solved += plain->status == Status::solved;
      expect_same(*plain, *cached);
    }
    const auto after = cache.stats();
    if (pass == 0) {
      EXPECT_GT(after.misses, 0u);
      EXPECT_GT(after.hits, 0u);  // the scenes repeat their points from request to request
    } else {
      EXPECT_EQ(after.misses, before.misses) << "the same requests again must all be answered from the cache";
      EXPECT_GT(after.hits, before.hits);
    }
  }
  // 9 of the 11 cases a pass: two most-probable pick-and-place scenes have no solution (their
  // reasons are compared like everything else).
  EXPECT_EQ(solved, 2 * 9);
}

TEST(Determinism, EightThreadsSharingAnAdaptationCacheAgreeWithSerial) {
  Scenario s;
  const auto pp_grammar = testing::make_grammar(testing::kPickAndPlaceGrammar);
  const auto pp_library = testing::pick_and_place_library();
  const auto cases = cached_cases(s, *pp_library);
  const auto run = [&](const std::pair<std::string, Request>& c, const Control& ctl) {
    return c.first == "star" ? evaluate(*s.g, *s.lib, c.second, ctl)
                             : evaluate(*pp_grammar, *pp_library, c.second, ctl);
  };
  std::vector<Result> serial;
  for (const auto& c : cases) {
    auto r = run(c, Control{});
    ASSERT_TRUE(r);
    serial.push_back(std::move(r).value());
  }
  primitives::AdaptationCache cache(64 << 20);
  Control control;
  control.adaptations = &cache;
  constexpr int kThreads = 8, kRounds = 3;
  std::vector<std::vector<Result>> parallel(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < kRounds; ++round)
        for (std::size_t i = 0; i < cases.size(); ++i) {
          auto r = run(cases[(i + static_cast<std::size_t>(t)) % cases.size()], control);
          if (r) parallel[static_cast<std::size_t>(t)].push_back(std::move(r).value());
        }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(parallel[static_cast<std::size_t>(t)].size(), cases.size() * kRounds);
    for (std::size_t j = 0; j < parallel[static_cast<std::size_t>(t)].size(); ++j)
      expect_same(serial[(j + static_cast<std::size_t>(t)) % cases.size()],
                  parallel[static_cast<std::size_t>(t)][j]);
  }
  EXPECT_GT(cache.stats().hits, cache.stats().misses);
}

}  // namespace
}  // namespace mpseq::evaluation
