// The committed tic-tac-toe library covers exactly the regions its primitive names say, within the
// paper's 2 sigma, and chains: every primitive can start where the one before it ends.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/library_json.hpp"
#include "engine/tasks/tictactoe/layout.hpp"

namespace mpseq::tasks::tictactoe {
namespace {

using primitives::Point;
using primitives::PrimitivePtr;

std::shared_ptr<const primitives::Library> load_library() {
  std::ifstream f(std::string(MPSEQ_SOURCE_DIR) + "/examples/tictactoe/library.json");
  auto json = nlohmann::json::parse(f, nullptr, false);
  if (json.is_discarded()) return nullptr;
  auto library = api::library_from_json(json);
  return library ? *library : nullptr;
}

Point on_table(const Location& l) {
  Point p;
  p.dims = {0, 1, 2};
  p.values = Eigen::Vector3d(l.x, l.y, l.z);
  return p;
}

Point full_state(const Eigen::VectorXd& state) {
  Point p;
  p.dims = {0, 1, 2, 3};
  p.values = state;
  return p;
}

class TicTacToeLibrary : public ::testing::Test {
 protected:
  void SetUp() override {
    library_ = load_library();
    ASSERT_NE(library_, nullptr) << "examples/tictactoe/library.json must load";
    ASSERT_EQ(library_->dims, (std::vector<std::string>{"x", "y", "z", "gripper"}));
    home_ = Eigen::Vector4d(layout_.home.at.x, layout_.home.at.y, layout_.home.at.z, layout_.home.gripper);
  }
  PrimitivePtr get(const char* name) {
    auto p = library_->find(name);
    EXPECT_NE(p, nullptr) << name;
    return p;
  }
  // Starts `name` at `state` (asserting it may), as the evaluation's scheme (10) step 1 does.
  PrimitivePtr start_at(const char* name, const Eigen::VectorXd& state) {
    auto p = get(name);
    const auto r = p->reach(full_state(state), 0.0, options_);
    EXPECT_TRUE(r.reachable) << name << " cannot start at the previous end: " << r.distance << " sigma";
    auto c = p->condition(full_state(state), 0.0);
    EXPECT_TRUE(c);
    return c ? *c : p;
  }
  // Conditions on a target at its most likely phase when reachable.
  PrimitivePtr through(const PrimitivePtr& p, const Location& target) {
    const auto r = p->reach(on_table(target), std::nullopt, options_);
    if (!r.reachable) return nullptr;
    auto c = p->condition(on_table(target), r.phase);
    return c ? *c : nullptr;
  }

  Layout layout_ = standard_layout();
  std::shared_ptr<const primitives::Library> library_;
  primitives::ReachOptions options_;  // 2 sigma per dimension, as in the paper
  Eigen::VectorXd home_;
};

TEST_F(TicTacToeLibrary, HasThePapersSevenPrimitives) {
  for (const char* name : {"pick_near", "pick_far", "close", "place_left", "place_right", "open", "home"})
    EXPECT_NE(library_->find(name), nullptr) << name;
  EXPECT_EQ(library_->primitives.size(), 7u);
}

TEST_F(TicTacToeLibrary, PicksReachTheirPartOfThePileOnly) {
  for (const char* name : {"pick_near", "pick_far"}) {
    auto pick = start_at(name, home_);
    const PilePart part = std::string(name) == "pick_near" ? PilePart::near : PilePart::far;
    for (const auto& s : layout_.stones) {
      const auto r = pick->reach(on_table(s.at), std::nullopt, options_);
      EXPECT_EQ(r.reachable, s.part == part)
          << name << " stone " << s.label << ": " << r.distance << " sigma";
      // Clear margins, not a knife edge: in-region well inside 2 sigma, out-of-region far outside.
      if (s.part == part) {
        EXPECT_LT(r.distance, 1.8) << name << " stone " << s.label;
      } else {
        EXPECT_GT(r.distance, 3.0) << name << " stone " << s.label;
      }
    }
  }
}

TEST_F(TicTacToeLibrary, PlacesReachTheirColumnsOnlyFromEveryStone) {
  for (const auto& s : layout_.stones) {
    auto pick = through(start_at(s.part == PilePart::near ? "pick_near" : "pick_far", home_), s.at);
    ASSERT_NE(pick, nullptr) << "stone " << s.label;
    auto close = start_at("close", pick->endpoint());
    for (const char* name : {"place_left", "place_right"}) {
      auto place = start_at(name, close->endpoint());
      const auto& columns = std::string(name) == "place_left" ? kLeftColumns : kRightColumns;
      for (int f = 0; f < 9; ++f) {
        const bool mine = field_column(f) == columns[0] || field_column(f) == columns[1];
        const auto r = place->reach(on_table(layout_.fields[f].at), std::nullopt, options_);
        EXPECT_EQ(r.reachable, mine) << name << " from stone " << s.label << " field " << f << ": "
                                     << r.distance;
        if (!mine) {
          EXPECT_GT(r.distance, 2.4) << name << " field " << f;
        }
      }
    }
  }
}

TEST_F(TicTacToeLibrary, EveryStoneAndFieldChainsFromHomeBackHome) {
  for (const auto& s : layout_.stones) {
    for (int f = 0; f < 9; ++f) {
      SCOPED_TRACE("stone " + s.label + " field " + std::to_string(f));
      auto pick = through(start_at(s.part == PilePart::near ? "pick_near" : "pick_far", home_), s.at);
      ASSERT_NE(pick, nullptr);
      EXPECT_LT((pick->endpoint().head<3>() - Eigen::Vector3d(s.at.x, s.at.y, s.at.z)).norm(), 0.02);
      auto close = start_at("close", pick->endpoint());
      EXPECT_LT(close->endpoint()[3], 0.2) << "the gripper closes";
      auto place = through(start_at(field_column(f) == 0 ? "place_left" : "place_right", close->endpoint()),
                           layout_.fields[f].at);
      ASSERT_NE(place, nullptr);
      const auto& field = layout_.fields[f].at;
      EXPECT_LT((place->endpoint().head<3>() - Eigen::Vector3d(field.x, field.y, field.z)).norm(), 0.02);
      auto open = start_at("open", place->endpoint());
      EXPECT_GT(open->endpoint()[3], 0.8) << "the gripper opens";
      auto home = start_at("home", open->endpoint());
      EXPECT_LT((home->endpoint() - home_).norm(), 0.03);
      // The next move starts where this one ended.
      start_at("pick_far", home->endpoint());
      start_at("pick_near", home->endpoint());
    }
  }
}

TEST_F(TicTacToeLibrary, OrderMattersTheGripperStatesDoNotChainOutOfOrder) {
  // Placing straight after picking (gripper still open) or picking from the board is refused.
  auto pick = through(start_at("pick_near", home_), layout_.stones[0].at);
  ASSERT_NE(pick, nullptr);
  EXPECT_FALSE(get("place_left")->reach(full_state(pick->endpoint()), 0.0, options_).reachable);
  EXPECT_FALSE(get("home")->reach(full_state(pick->endpoint()), 0.0, options_).reachable);
  EXPECT_FALSE(get("close")->reach(full_state(home_), 0.0, options_).reachable);
}

}  // namespace
}  // namespace mpseq::tasks::tictactoe
