// The paper's pick-and-place task on a fixture library of real ProMPs: the evaluation picks the
// primitives that reach the stone and the field, adapts each to them, and chains them without jumps.
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "engine/evaluation/evaluate.hpp"
#include "support/evaluation/pick_and_place.hpp"

namespace mpseq::evaluation {
namespace {

using testing::make_grammar;
using testing::pick_and_place_library;
using testing::pick_and_place_request;

std::vector<std::string> names(const grammar::Grammar& g, const std::vector<grammar::SymbolId>& ids) {
  std::vector<std::string> out;
  for (auto id : ids) out.push_back(g.symbol_name(id));
  return out;
}

struct SceneCase {
  double stone_x, stone_y, field_x, field_y;
  const char* pick;
  const char* place;
};

// The scene's places, so that the listing of the cases (and the test names ctest takes from it)
// reads the same every run, not the bytes of the case with its pointers.
void PrintTo(const SceneCase& c, std::ostream* os) {
  *os << "stone " << c.stone_x << "," << c.stone_y << " field " << c.field_x << "," << c.field_y;
}

class PickAndPlace : public ::testing::TestWithParam<SceneCase> {};

TEST_P(PickAndPlace, ChoosesThePrimitivesThatReachStoneAndField) {
  const auto c = GetParam();
  const auto grammar = make_grammar(testing::kPickAndPlaceGrammar);
  const auto library = pick_and_place_library();
  Request request = pick_and_place_request(*library, c.stone_x, c.stone_y, c.field_x, c.field_y);
  request.seed = 7;
  request.n = 5;  // every draw must find the same, only, sequence

  auto result = evaluate(*grammar, *library, request);
  ASSERT_TRUE(result) << result.error().message;
  ASSERT_EQ(result->status, Status::solved) << result->reason;
  ASSERT_EQ(result->sequences.size(), 5u);
  for (const auto& seq : result->sequences) {
    EXPECT_EQ(names(*grammar, seq.terminals),
              (std::vector<std::string>{c.pick, "close", c.place, "open", "home"}));
    ASSERT_EQ(seq.steps.size(), 5u);
    const double p_pick = std::string(c.pick) == "pick_near" ? 0.40 : 0.60;
    const double p_to = std::string(c.place) == "place_left" ? 0.47 : 0.53;
    EXPECT_DOUBLE_EQ(seq.probability, 1.0 * p_pick * p_to * 1.0);

    // The stone is consumed by the pick, the field by the place, nothing by the others.
    ASSERT_EQ(seq.steps[0].consumed.size(), 1u);
    EXPECT_EQ(seq.steps[0].consumed[0].keyword, "stone");
    EXPECT_EQ(seq.steps[0].consumed[0].label, "4");
    ASSERT_EQ(seq.steps[2].consumed.size(), 1u);
    EXPECT_EQ(seq.steps[2].consumed[0].keyword, "field");
    EXPECT_EQ(seq.steps[2].consumed[0].label, "7");
    for (int i : {1, 3, 4}) EXPECT_TRUE(seq.steps[static_cast<std::size_t>(i)].consumed.empty());

    // Each step starts where the one before ended; the first where the robot is.
    const auto& t = request.transition;
    for (std::size_t d = 0; d < t.dims.size(); ++d)
      EXPECT_NEAR(seq.steps[0].start[t.dims[d]], t.values[static_cast<Eigen::Index>(d)], 1e-3);
    for (std::size_t i = 1; i < seq.steps.size(); ++i)
      EXPECT_LT((seq.steps[i].start - seq.steps[i - 1].end).cwiseAbs().maxCoeff(), 1e-3) << "step " << i;

    // Each consumed target is hit by the conditioned mean at the phase it was consumed.
    for (const auto& step : seq.steps) {
      ASSERT_TRUE(step.conditioned);
      for (const auto& item : step.consumed) {
        const auto state = step.conditioned->state(item.phase);
        for (std::size_t d = 0; d < item.point.dims.size(); ++d)
          EXPECT_NEAR(state.mean[item.point.dims[d]], item.point.values[static_cast<Eigen::Index>(d)], 2e-3)
              << step.primitive << " misses " << item.keyword << " in dimension " << item.point.dims[d];
      }
      EXPECT_EQ(step.trajectory.phase.size(), 50u);
      EXPECT_EQ(step.trajectory.mean.rows(), 50);
      EXPECT_EQ(step.trajectory.mean.cols(), 4);
    }
    // The trajectory is the conditioned one: it starts at the step's start and ends at its end.
    EXPECT_LT((seq.steps[0].trajectory.mean.row(0).transpose() - seq.steps[0].start).norm(), 1e-9);
    EXPECT_LT((seq.steps[0].trajectory.mean.row(49).transpose() - seq.steps[0].end).norm(), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PickAndPlace,
                         ::testing::Values(SceneCase{0.72, 0.30, 0.50, -0.30, "pick_far", "place_right"},
                                           SceneCase{0.70, 0.28, 0.45, -0.12, "pick_far", "place_left"},
                                           SceneCase{0.45, 0.32, 0.55, -0.31, "pick_near", "place_right"},
                                           SceneCase{0.42, 0.27, 0.50, -0.18, "pick_near", "place_left"}),
                         // Named by the primitives a scene needs: a case's name is the same every run.
                         [](const ::testing::TestParamInfo<SceneCase>& info) {
                           return std::string(info.param.pick) + "_" + info.param.place;
                         });

TEST(PickAndPlaceTree, RecordsAttributesInAndOutAtEveryNode) {
  const auto grammar = make_grammar(testing::kPickAndPlaceGrammar);
  const auto library = pick_and_place_library();
  Request request = pick_and_place_request(*library, 0.72, 0.30, 0.50, -0.30);
  auto result = evaluate(*grammar, *library, request);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, Status::solved) << result->reason;
  const auto& tree = result->sequences[0].tree;
  // START MOVE pick_far TO RIGHT close place_right open home: 9 nodes in pre-order.
  std::vector<std::string> order;
  for (const auto& n : tree) order.push_back(grammar->symbol_name(n.symbol));
  EXPECT_EQ(order, (std::vector<std::string>{"START", "MOVE", "pick_far", "TO", "RIGHT", "close",
                                             "place_right", "open", "home"}));
  EXPECT_EQ(tree[0].children, (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(tree[1].children, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(tree[3].children, (std::vector<std::uint32_t>{4, 8}));
  // The root starts with both targets left (field, stone in request order) and ends with none.
  EXPECT_EQ(tree[0].in.targets_left, (std::vector<std::uint32_t>{1, 1}));
  EXPECT_EQ(tree[0].out.targets_left, (std::vector<std::uint32_t>{0, 0}));
  // pick_far consumes the stone: in 1, out 0; the field stays until place_right.
  EXPECT_EQ(tree[2].in.targets_left, (std::vector<std::uint32_t>{1, 1}));
  EXPECT_EQ(tree[2].out.targets_left, (std::vector<std::uint32_t>{1, 0}));
  EXPECT_EQ(tree[6].out.targets_left, (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(tree[2].step, 0);
  EXPECT_EQ(tree[8].step, 4);
  // A nonterminal's out-transition is that of its last symbol; MOVE's is home's end.
  EXPECT_LT((tree[1].out.transition->values - result->sequences[0].steps[4].end).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(tree[1].p, 0.60);
  EXPECT_EQ(grammar->rule(*tree[1].rule).alternative, 1u);
}

}  // namespace
}  // namespace mpseq::evaluation
