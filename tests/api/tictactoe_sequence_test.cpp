// The whole experiment in the engine: the example grammar and library, every stone with every
// field, evaluated by the paper's scheme from the home pose. Each must be solved by exactly the
// primitives the layout implies, each consuming its target where its conditioned mean passes it.
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/library_json.hpp"
#include "engine/evaluation/evaluate.hpp"
#include "engine/grammar/notation.hpp"
#include "engine/grammar/validation.hpp"
#include "engine/tasks/tictactoe/layout.hpp"

namespace mpseq::tasks::tictactoe {
namespace {

std::string read(const std::string& file) {
  std::ifstream f(std::string(MPSEQ_SOURCE_DIR) + "/examples/tictactoe/" + file);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

primitives::Point table_point(const Location& l) {
  primitives::Point p;
  p.dims = {0, 1, 2};
  p.values = Eigen::Vector3d(l.x, l.y, l.z);
  return p;
}

class TicTacToeSequences : public ::testing::Test {
 protected:
  void SetUp() override {
    auto spec = grammar::parse_notation(read("grammar.txt"));
    ASSERT_TRUE(spec) << spec.error().message;
    EXPECT_TRUE(grammar::validate(*spec).empty()) << "the example grammar has no problem at all";
    auto built = grammar::Grammar::build(*spec);
    ASSERT_TRUE(built) << built.error().message;
    grammar_ = std::make_shared<const grammar::Grammar>(std::move(*built));
    auto json = nlohmann::json::parse(read("library.json"), nullptr, false);
    ASSERT_FALSE(json.is_discarded());
    auto library = api::library_from_json(json);
    ASSERT_TRUE(library) << library.error().message;
    library_ = *library;
  }

  evaluation::Request request(const Location& stone, const std::string& stone_label, int field,
                              std::uint64_t seed) const {
    evaluation::Request r;
    r.transition.dims = {0, 1, 2, 3};
    r.transition.values =
        Eigen::Vector4d(layout_.home.at.x, layout_.home.at.y, layout_.home.at.z, layout_.home.gripper);
    r.targets.push_back({"stone", {{table_point(stone), stone_label}}});
    r.targets.push_back({"field", {{table_point(layout_.fields[field].at), layout_.fields[field].label}}});
    r.seed = seed;
    return r;
  }

  std::vector<std::string> names(const evaluation::Sequence& s) const {
    std::vector<std::string> out;
    for (auto t : s.terminals) out.push_back(grammar_->symbol_name(t));
    return out;
  }

  Layout layout_ = standard_layout();
  std::shared_ptr<const grammar::Grammar> grammar_;
  std::shared_ptr<const primitives::Library> library_;
};

TEST_F(TicTacToeSequences, EveryStoneOnEveryFieldIsSolvedByTheRightPrimitives) {
  for (const auto& stone : layout_.stones) {
    for (int f = 0; f < 9; ++f) {
      SCOPED_TRACE("stone " + stone.label + " field " + std::to_string(f));
      auto result = evaluation::evaluate(*grammar_, *library_, request(stone.at, stone.label, f, 100 + f));
      ASSERT_TRUE(result) << result.error().message;
      ASSERT_EQ(result->status, evaluation::Status::solved) << result->reason;
      ASSERT_EQ(result->sequences.size(), 1u);
      const auto& seq = result->sequences[0];
      const auto terminals = names(seq);
      ASSERT_EQ(terminals.size(), 5u);
      EXPECT_EQ(terminals[0], stone.part == PilePart::near ? "pick_near" : "pick_far");
      EXPECT_EQ(terminals[1], "close");
      if (field_column(f) == 0) {
        EXPECT_EQ(terminals[2], "place_left");
      }
      if (field_column(f) == 2) {
        EXPECT_EQ(terminals[2], "place_right");
      }
      if (field_column(f) == 1) {
        EXPECT_TRUE(terminals[2] == "place_left" || terminals[2] == "place_right");
      }
      EXPECT_EQ(terminals[3], "open");
      EXPECT_EQ(terminals[4], "home");
      // The stone is consumed by the pick, the field by the place, each where the mean passes it.
      ASSERT_EQ(seq.steps.size(), 5u);
      ASSERT_EQ(seq.steps[0].consumed.size(), 1u);
      EXPECT_EQ(seq.steps[0].consumed[0].keyword, "stone");
      EXPECT_EQ(seq.steps[0].consumed[0].label, stone.label);
      ASSERT_EQ(seq.steps[2].consumed.size(), 1u);
      EXPECT_EQ(seq.steps[2].consumed[0].keyword, "field");
      EXPECT_EQ(seq.steps[2].consumed[0].label, std::to_string(f));
      for (int i : {0, 2}) {
        const auto& c = seq.steps[i].consumed[0];
        const Eigen::VectorXd mean = seq.steps[i].conditioned->state(c.phase).mean;
        EXPECT_LT((mean.head<3>() - c.point.values).norm(), 0.005) << "step " << i;
      }
      for (int i : {1, 3, 4}) EXPECT_TRUE(seq.steps[i].consumed.empty());
      // No jumps: each primitive starts where the previous one ended, the first at home.
      EXPECT_LT((seq.steps[0].start - request(stone.at, stone.label, f, 0).transition.values).norm(), 1e-3);
      for (std::size_t i = 1; i < seq.steps.size(); ++i)
        EXPECT_LT((seq.steps[i].start - seq.steps[i - 1].end).norm(), 1e-3) << "step " << i;
      // The gripper closes on the stone and opens on the field.
      EXPECT_LT(seq.steps[1].end[3], 0.2);
      EXPECT_GT(seq.steps[3].end[3], 0.8);
    }
  }
}

TEST_F(TicTacToeSequences, TheMiddleColumnFollowsTheGrammarsProbabilities) {
  // Both placements reach field 4, so LEFT and RIGHT keep their rule probabilities 0.47 / 0.53.
  int left = 0;
  const int n = 400;
  for (int seed = 0; seed < n; ++seed) {
    auto result = evaluation::evaluate(*grammar_, *library_, request(layout_.stones[2].at, "2", 4, seed));
    ASSERT_TRUE(result);
    ASSERT_EQ(result->status, evaluation::Status::solved);
    left += names(result->sequences[0])[2] == "place_left";
  }
  // Binomial(400, 0.47): mean 188, sd 10; a 4-sd window.
  EXPECT_GT(left, 148);
  EXPECT_LT(left, 228);
}

TEST_F(TicTacToeSequences, MostProbableIsPickFarThenRightForAFarStoneInTheMiddle) {
  auto r = request(layout_.stones[3].at, "3", 4, 1);
  r.mode = evaluation::Mode::most_probable;
  auto result = evaluation::evaluate(*grammar_, *library_, r);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, evaluation::Status::solved);
  EXPECT_EQ(names(result->sequences[0]),
            (std::vector<std::string>{"pick_far", "close", "place_right", "open", "home"}));
  EXPECT_NEAR(result->sequences[0].probability, 0.60 * 0.53, 1e-12);
}

TEST_F(TicTacToeSequences, AStoneOffTheTableIsUnsolvableWithTheReason) {
  auto result =
      evaluation::evaluate(*grammar_, *library_, request(Location{0.9, 0.9, 0.02}, "far away", 4, 1));
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, evaluation::Status::unsolvable);
  EXPECT_NE(result->reason.find("stone"), std::string::npos) << result->reason;
  ASSERT_FALSE(result->failures.empty());
  EXPECT_EQ(result->failures[0].keyword, "stone");
}

}  // namespace
}  // namespace mpseq::tasks::tictactoe
