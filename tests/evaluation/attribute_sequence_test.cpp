// User attributes alongside the movement-primitive scheme: a pick-and-place loop bounded by a
// max_repetitions attribute, evaluated in the same left-to-right pass (sample, most probable, top-k),
// its values in the parse tree, and a failed condition explained.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "engine/evaluation/evaluate.hpp"
#include "engine/grammar/attribute_program.hpp"
#include "support/evaluation/pick_and_place.hpp"

namespace mpseq::evaluation {
namespace {

using testing::make_grammar;
using testing::make_point;
using testing::pick_and_place_library;
using testing::Scene;

const std::string kLoop(testing::kPickAndPlaceLoopGrammar);

// Three stones and three fields: enough for three moves, so only the attribute bounds the loop.
Request three_moves_request(const primitives::Library& library) {
  Request r;
  r.transition = make_point(
      library, {{"x", Scene::home_x}, {"y", Scene::home_y}, {"z", Scene::home_z}, {"gripper", 1.0}});
  TargetList stones{"stone", {}}, fields{"field", {}};
  for (auto [x, y] : {std::pair{0.72, 0.30}, std::pair{0.42, 0.27}, std::pair{0.70, 0.28}})
    stones.points.push_back({make_point(library, {{"x", x}, {"y", y}, {"z", Scene::table_z}}), ""});
  for (auto [x, y] : {std::pair{0.50, -0.30}, std::pair{0.50, -0.18}, std::pair{0.55, -0.31}})
    fields.points.push_back({make_point(library, {{"x", x}, {"y", y}, {"z", Scene::table_z}}), ""});
  r.targets = {fields, stones};
  return r;
}

std::size_t moves(const grammar::Grammar& g, const Sequence& s) {
  std::size_t n = 0;
  for (auto t : s.terminals) n += g.symbol_name(t) == "home";
  return n;
}

grammar::Value value(const grammar::Grammar& g, const TreeNode& node, const std::string& name) {
  const auto declared = g.attributes()->attributes_of(node.symbol);
  for (std::size_t k = 0; k < declared.size(); ++k)
    if (declared[k].name == name) return node.values.at(k);
  ADD_FAILURE() << "no attribute " << name;
  return {};
}

TEST(AttributeSequence, MaxRepetitionsBoundsThePickAndPlaceLoop) {
  const auto grammar = make_grammar(kLoop);
  const auto library = pick_and_place_library();
  Request request = three_moves_request(*library);
  request.n = 40;
  request.seed = 3;
  auto result = evaluate(*grammar, *library, request);
  ASSERT_TRUE(result) << result.error().message;
  ASSERT_EQ(result->status, Status::solved) << result->reason;
  ASSERT_EQ(result->sequences.size(), 40u);
  std::set<std::size_t> counts;
  for (const auto& seq : result->sequences) {
    const std::size_t m = moves(*grammar, seq);
    counts.insert(m);
    ASSERT_GE(m, 1u);
    ASSERT_LE(m, 2u);  // three stones and fields, but max_repetitions = 2
    ASSERT_EQ(seq.steps.size(), 5 * m);
    // Each step still starts where the one before ended: the MP scheme runs in the same pass.
    for (std::size_t i = 1; i < seq.steps.size(); ++i)
      EXPECT_LT((seq.steps[i].start - seq.steps[i - 1].end).cwiseAbs().maxCoeff(), 1e-3);
    // The parse tree carries the values: the first MOVES has left = 2 and done = the moves made.
    const TreeNode& root = seq.tree[0];
    EXPECT_EQ(value(*grammar, root, "max_repetitions"), grammar::Value::integer(2));
    const TreeNode& loop = seq.tree[root.children[0]];
    EXPECT_EQ(value(*grammar, loop, "left"), grammar::Value::integer(2));
    EXPECT_EQ(value(*grammar, loop, "done"), grammar::Value::integer(static_cast<std::int64_t>(m)));
    // The rules the loop used: 0.5 for each MOVES, then each move's pick and place.
    double p = std::pow(0.5, static_cast<double>(m));
    for (auto t : seq.terminals) {
      const std::string& name = grammar->symbol_name(t);
      p *= name == "pick_near"     ? 0.40
           : name == "pick_far"    ? 0.60
           : name == "place_left"  ? 0.47
           : name == "place_right" ? 0.53
                                   : 1.0;
    }
    EXPECT_DOUBLE_EQ(seq.probability, p);
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{1, 2}));

  // Best-first respects the bound as well: no more than the two-move sequences, best first.
  request.mode = Mode::top_k;
  request.k = 50;
  auto top = evaluate(*grammar, *library, request);
  ASSERT_TRUE(top) << top.error().message;
  ASSERT_FALSE(top->sequences.empty());
  for (std::size_t i = 0; i < top->sequences.size(); ++i) {
    EXPECT_LE(moves(*grammar, top->sequences[i]), 2u);
    if (i) {
      EXPECT_LE(top->sequences[i].probability, top->sequences[i - 1].probability + 1e-15);
    }
  }
  EXPECT_EQ(moves(*grammar, top->sequences.front()), 1u);
  EXPECT_EQ(moves(*grammar, top->sequences.back()), 2u);
}

TEST(AttributeSequence, AConditionNoDerivationMeetsIsExplained) {
  std::string text = kLoop;
  const std::string start_rule = "START -> MOVES (1.00)\n  MOVES.left = START.max_repetitions\n";
  text.replace(text.find(start_rule), start_rule.size(), start_rule + "  cond(MOVES.done == 3)\n");
  const auto grammar = make_grammar(text);
  const auto library = pick_and_place_library();
  Request request = three_moves_request(*library);
  auto result = evaluate(*grammar, *library, request);
  ASSERT_TRUE(result) << result.error().message;
  ASSERT_EQ(result->status, Status::unsolvable);
  bool found = false;
  for (const auto& f : result->failures)
    if (f.assertion == Failure::Assertion::attribute_condition && f.terminal == "START") {
      found = true;
      EXPECT_EQ(f.message, "a rule of START cannot be used: cond(MOVES.done == 3) is false");
      EXPECT_EQ(f.symbol_path, std::vector<std::string>{"START"});
    }
  EXPECT_TRUE(found);
  EXPECT_NE(result->reason.find("cond(MOVES.done == 3) is false"), std::string::npos) << result->reason;
}

}  // namespace
}  // namespace mpseq::evaluation
