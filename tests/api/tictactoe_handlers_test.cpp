// GET /v1/tictactoe/layout and POST /v1/tictactoe/move, in-process: the answers of docs/api.md, the
// sequence for the chosen stone and field, the fallback to the compiled-in example, and the 4xx
// problems with their reasons.
#include <functional>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "api/array_text_cache.hpp"
#include "api/sequence_handler.hpp"
#include "api/tictactoe_handlers.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "engine/tasks/tictactoe/game.hpp"
#include "engine/tasks/tictactoe/layout.hpp"
#include "tests/support/api/example_catalog.hpp"
#include "tests/support/api/sequence_answer.hpp"

namespace mpseq::tasks::tictactoe {
namespace {

using nlohmann::json;

using testing::ExampleCatalog;

api::Response move(const json& body, const api::Context& ctx = {}) {
  api::Request r;
  r.body = body.dump();
  return api::handle_tictactoe_move(r, ctx);
}

TEST(TicTacToeHandlers, LayoutListsFieldsStonesAndHomeWithLabels) {
  const auto r = api::handle_tictactoe_layout(api::Request{});
  ASSERT_EQ(r.status, 200);
  const json j = json::parse(r.body);
  const Layout layout = standard_layout();
  ASSERT_EQ(j["fields"].size(), 9u);
  for (int f = 0; f < 9; ++f) {
    EXPECT_EQ(j["fields"][f]["label"], std::to_string(f));
    EXPECT_DOUBLE_EQ(j["fields"][f]["point"]["x"].get<double>(), layout.fields[f].at.x);
    EXPECT_DOUBLE_EQ(j["fields"][f]["point"]["y"].get<double>(), layout.fields[f].at.y);
    EXPECT_EQ(j["fields"][f]["row"], f / 3);
    EXPECT_EQ(j["fields"][f]["column"], f % 3);
  }
  ASSERT_EQ(j["stones"].size(), layout.stones.size());
  for (std::size_t s = 0; s < layout.stones.size(); ++s) {
    EXPECT_EQ(j["stones"][s]["label"], layout.stones[s].label);
    EXPECT_EQ(j["stones"][s]["part"], layout.stones[s].part == PilePart::near ? "near" : "far");
  }
  EXPECT_DOUBLE_EQ(j["home"]["gripper"].get<double>(), layout.home.gripper);
}

void expect_consistent_move(const json& body, const json& answer) {
  const Board before = *Board::parse(body["board"].get<std::string>());
  const int field = answer["field"];
  const auto best = best_robot_fields(before);
  EXPECT_NE(std::find(best.begin(), best.end(), field), best.end()) << "an optimal field";
  EXPECT_EQ(answer["board"], before.with(field, Cell::robot).str());
  const json& seq = answer["sequence"];
  ASSERT_EQ(seq["status"], "solved") << seq.dump();
  const json& steps = seq["sequences"][0]["steps"];
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_EQ(steps[0]["consumed"][0]["keyword"], "stone");
  EXPECT_EQ(steps[0]["consumed"][0]["label"], answer["stone"]);
  EXPECT_EQ(steps[2]["consumed"][0]["keyword"], "field");
  EXPECT_EQ(steps[2]["consumed"][0]["label"], std::to_string(field));
  const std::string pick = steps[0]["primitive"];
  const bool near = answer["stone"] == "0" || answer["stone"] == "1";
  EXPECT_EQ(pick, near ? "pick_near" : "pick_far");
}

TEST(TicTacToeHandlers, MoveWithoutACatalogUsesTheCompiledInExample) {
  const json body = {{"board", "X........"}, {"seed", 1}};
  const auto r = move(body);
  ASSERT_EQ(r.status, 200) << r.body;
  const json answer = json::parse(r.body);
  expect_consistent_move(body, answer);
  EXPECT_EQ(answer["outcome"], "ongoing");
  EXPECT_EQ(answer["stones"].size(), 4u);
  // Reproducible: the same body gives the same answer (all but the measured time).
  json again = json::parse(move(body).body), first = answer;
  again["sequence"]["stats"].erase("elapsed_ms");
  first["sequence"]["stats"].erase("elapsed_ms");
  EXPECT_TRUE(again == first) << "a second move with the same seed differs";
}

TEST(TicTacToeHandlers, MoveUsesTheCatalogsGrammarAndLibraryByName) {
  ExampleCatalog catalog;
  api::Context ctx;
  ctx.catalog = &catalog;
  const json body = {{"board", "X.O.X...."}, {"seed", 5}, {"stones", {"1", "2", "3", "4"}}};
  const auto r = move(body, ctx);
  ASSERT_EQ(r.status, 200) << r.body;
  const json answer = json::parse(r.body);
  expect_consistent_move(body, answer);
  EXPECT_EQ(answer["field"], 8) << "the only move that blocks X's diagonal";
  EXPECT_EQ(catalog.lookups, 2) << "the grammar and the library, each looked up once";
  // The same move without the catalog (the compiled-in files) gives the same sequence.
  EXPECT_TRUE(json::parse(move(body).body)["sequence"]["sequences"] == answer["sequence"]["sequences"]);
}

// The move writes its sequence inside its own answer; the text there must be, byte for byte, what
// POST /v1/sequences answers for the same request (home to the chosen stone and field, one draw).
TEST(TicTacToeHandlers, TheEmbeddedSequenceIsTheSequenceHandlersAnswer) {
  ExampleCatalog catalog;
  api::Context ctx;
  ctx.catalog = &catalog;
  const Layout layout = standard_layout();
  for (const std::uint64_t seed : {1u, 2u, 9u}) {
    const json body = {{"board", "X........"}, {"seed", seed}, {"options", {{"report_elapsed", false}}}};
    const auto r = move(body, ctx);
    ASSERT_EQ(r.status, 200) << r.body;
    const json answer = json::parse(r.body);
    const Stone& stone = *layout.stone(answer["stone"].get<std::string>());
    const auto& field = layout.fields[answer["field"].get<std::size_t>()];
    const auto point = [](const Location& l) { return json{{"x", l.x}, {"y", l.y}, {"z", l.z}}; };
    json home = point(layout.home.at);
    home["gripper"] = layout.home.gripper;
    const json request = {{"grammar", "tictactoe"},
                          {"library", "tictactoe"},
                          {"transition", home},
                          {"targets",
                           {{"stone", {{{"point", point(stone.at)}, {"label", stone.label}}}},
                            {"field", {{{"point", point(field.at)}, {"label", field.label}}}}}},
                          {"mode", "sample"},
                          {"n", 1},
                          {"seed", seed},
                          {"options", {{"report_elapsed", false}}}};
    const auto alone = testing::answer_sequence_text(request.dump(), ctx);
    ASSERT_EQ(alone.status, 200) << alone.body;
    const std::string key = "\"sequence\":";
    const auto at = r.body.find(key);
    ASSERT_NE(at, std::string::npos);
    EXPECT_EQ(r.body.substr(at + key.size(), alone.body.size()), alone.body) << "seed " << seed;
    EXPECT_EQ(r.body.compare(at + key.size() + alone.body.size(), 9, ",\"stone\":"), 0)
        << r.body.substr(at, 200);
  }
}

// The moves of a few boards and seeds answered in `cached` are byte for byte those answered in
// `plain`; after_move runs after each one.
void expect_same_moves(const api::Context& plain, const api::Context& cached,
                       const std::function<void(const char* board, std::uint64_t seed)>& after_move) {
  for (const char* board : {"X........", "....X....", "X.O.X...."})
    for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
      const json body = {{"board", board}, {"seed", seed}, {"options", {{"report_elapsed", false}}}};
      const auto without = move(body, plain);
      const auto with = move(body, cached);
      ASSERT_EQ(without.status, 200) << without.body;
      EXPECT_EQ(with.body, without.body) << board << " seed " << seed;
      after_move(board, seed);
    }
}

// A server shares a text cache between its answers: the trajectories of a move played before come
// from it, and every answer is byte for byte the one written without it.
TEST(TicTacToeHandlers, AnswersWithTheSharedTextCacheAreTheAnswersWithout) {
  ExampleCatalog catalog;
  api::ArrayTextCache cache(16 << 20);
  api::Context plain, cached;
  plain.catalog = cached.catalog = &catalog;
  cached.text_cache = &cache;
  std::uint64_t hits = 0, lookups = 0;
  for (int round = 0; round < 2; ++round)
    expect_same_moves(plain, cached, [&](const char* board, std::uint64_t seed) {
      // 5 steps of 4 dimensions, mean and std, and the phases once: 41 arrays a move, all there
      // the second time.
      const auto stats = cache.stats();
      EXPECT_EQ(stats.hits + stats.misses, lookups + 41) << board << " seed " << seed;
      if (round == 1) {
        EXPECT_EQ(stats.hits, hits + 41) << board << " seed " << seed;
      }
      hits = stats.hits;
      lookups = stats.hits + stats.misses;
    });
  EXPECT_GT(cache.stats().entries, 0u);
}

// A server shares its adaptations too: a move played before conditions nothing anew, and every
// answer is byte for byte the one computed without either cache.
TEST(TicTacToeHandlers, AnswersWithTheSharedAdaptationCacheAreTheAnswersWithout) {
  ExampleCatalog catalog;
  api::ArrayTextCache text(16 << 20);
  primitives::AdaptationCache adaptations(64 << 20);
  api::Context plain, cached;
  plain.catalog = cached.catalog = &catalog;
  cached.text_cache = &text;
  cached.adaptations = &adaptations;
  for (int round = 0; round < 2; ++round) {
    const auto before = adaptations.stats();
    expect_same_moves(plain, cached, [](const char*, std::uint64_t) {});
    const auto after = adaptations.stats();
    EXPECT_GT(after.hits, before.hits);
    if (round == 1) {
      EXPECT_EQ(after.misses, before.misses) << "a move played before computed an adaptation again";
    }
  }
}

// The example compiled in and the same example stored under its name give the same answer.
TEST(TicTacToeHandlers, TheCompiledInExampleAnswersAsTheStoredOne) {
  ExampleCatalog catalog;
  api::Context stored;
  stored.catalog = &catalog;
  for (const char* board : {"X........", "X.O.X....", "XO..X...."})
    for (const std::uint64_t seed : {1u, 7u}) {
      const json body = {{"board", board}, {"seed", seed}, {"options", {{"report_elapsed", false}}}};
      const auto compiled_in = move(body);
      const auto by_name = move(body, stored);
      ASSERT_EQ(compiled_in.status, 200) << compiled_in.body;
      EXPECT_EQ(compiled_in.body, by_name.body) << board << " seed " << seed;
    }
}

TEST(TicTacToeHandlers, EveryStoneCanBeTheOneTaken) {
  std::set<std::string> seen;
  for (const char* s : {"0", "1", "2", "3", "4"}) {
    const json body = {{"board", "XO..X...."}, {"seed", 3}, {"stones", {s}}};
    const auto r = move(body);
    ASSERT_EQ(r.status, 200) << r.body;
    const json answer = json::parse(r.body);
    EXPECT_EQ(answer["stone"], s);
    expect_consistent_move(body, answer);
    seen.insert(answer["stone"]);
    EXPECT_TRUE(answer["stones"].empty());
  }
  EXPECT_EQ(seen.size(), 5u);
}

TEST(TicTacToeHandlers, AWinningMoveEndsTheGame) {
  const auto r = move({{"board", "XX.OO.X.."}, {"seed", 2}, {"stones", {"2", "3", "4"}}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json answer = json::parse(r.body);
  EXPECT_EQ(answer["field"], 5);
  EXPECT_EQ(answer["outcome"], "robot_won");
}

void expect_problem(const json& body, int status, const std::string& words,
                    const std::string& pointer = "/board") {
  const auto r = move(body);
  EXPECT_EQ(r.status, status) << body.dump() << " -> " << r.body;
  EXPECT_EQ(r.content_type, "application/problem+json");
  const json p = json::parse(r.body);
  EXPECT_NE(p["detail"].get<std::string>().find(words), std::string::npos) << p.dump();
  ASSERT_FALSE(p["errors"].empty());
  EXPECT_EQ(p["errors"][0]["pointer"], pointer);
}

TEST(TicTacToeHandlers, FinishedImpossibleAndMalformedBoardsAre4xxWithTheReason) {
  expect_problem({{"board", "XXXOO...."}}, 409, "game is over");
  expect_problem({{"board", "XOXXOOOXX"}}, 409, "board is full");
  expect_problem({{"board", "XXX......"}}, 422, "impossible");
  expect_problem({{"board", "OOOXX.XX."}}, 422, "O already has three");
  expect_problem({{"board", "XO......."}}, 422, "person's turn");
  expect_problem({{"board", "X.O"}}, 422, "9 cells");
  expect_problem({{"board", "X.Oz....."}}, 422, "field 3");
  expect_problem({{"seed", 1}}, 422, "required");
  expect_problem({{"board", 12}}, 422, "required");
  expect_problem({{"board", "X........"}, {"seed", -1}}, 422, "integer", "/seed");
  expect_problem({{"board", "X........"}, {"stones", {"1", "1"}}}, 422, "twice", "/stones/1");
  expect_problem({{"board", "X........"}, {"stones", {"9"}}}, 422, "not a stone", "/stones/0");
  expect_problem({{"board", "X........"}, {"stones", json::array()}}, 409, "no stone", "/stones");
  expect_problem({{"board", "X........"}, {"colour", "red"}}, 422, "unknown member", "/colour");
  expect_problem({{"board", "X........"}, {"options", 3}}, 422, "must be an object", "/options");
  // The options are a sequence request's, read by the same code, with the same pointers.
  const auto option_problem = [](const json& options, const std::string& words, const std::string& pointer) {
    const auto r = move({{"board", "X........"}, {"options", options}});
    EXPECT_EQ(r.status, 422) << r.body;
    const json p = json::parse(r.body);
    ASSERT_FALSE(p["errors"].empty()) << r.body;
    EXPECT_EQ(p["errors"][0]["pointer"], pointer) << r.body;
    EXPECT_NE(p["errors"][0]["message"].get<std::string>().find(words), std::string::npos) << r.body;
  };
  option_problem({{"bogus", 1}}, "unknown option", "/options/bogus");
  option_problem({{"trajectory_samples", -1}}, "not be negative", "/options/trajectory_samples");
  option_problem({{"trajectory_samples", 10001}}, "between 0 and 10000", "/options/trajectory_samples");
  option_problem({{"max_depth", 0}}, "at least 1", "/options/max_depth");
  option_problem({{"k_sigma", 0}}, "> 0", "/options/k_sigma");
  api::Request truncated;
  truncated.body = "{\"board\": ";
  const auto r = api::handle_tictactoe_move(truncated, {});
  EXPECT_EQ(r.status / 100, 4) << r.body;
}

// A transport may first try a move within small limits where the request arrived (the HTTP service
// does, on its connection thread): within them the answer is the whole move's, byte for byte; past
// them there is none, and the move is answered whole elsewhere.
TEST(TicTacToeHandlers, AMoveTriedWithinLimitsAnswersAsTheWholeMoveOrNotAtAll) {
  ExampleCatalog catalog;
  api::Context ctx;
  ctx.catalog = &catalog;
  const auto read = [&](const json& body) {
    auto reading = api::read_tictactoe_move(body, ctx, "r");
    EXPECT_TRUE(reading.move) << reading.problem.body;
    return reading;
  };
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const json body = {{"board", "X........"}, {"seed", seed}, {"options", {{"report_elapsed", false}}}};
    const auto reading = read(body);
    ASSERT_TRUE(reading.move);
    const auto whole = *api::answer_tictactoe_move(*reading.move, ctx, "r");
    EXPECT_EQ(whole.body, move(body, ctx).body) << "seed " << seed;
    const auto tried = api::answer_tictactoe_move(*reading.move, ctx, "r", api::TrialLimits{1000, 1e9});
    ASSERT_TRUE(tried) << "a move takes far fewer than 1000 evaluations";
    EXPECT_EQ(tried->body, whole.body) << "seed " << seed;
    EXPECT_EQ(tried->outcome, "solved");
    EXPECT_FALSE(api::answer_tictactoe_move(*reading.move, ctx, "r", api::TrialLimits{1, 1e9}))
        << "a move takes more than one evaluation";
  }
  // A bound the request sets itself is its answer wherever the move runs.
  const json bounded = {{"board", "X........"},
                        {"seed", 1u},
                        {"options", {{"report_elapsed", false}, {"max_evaluations", 3}}}};
  const auto reading = read(bounded);
  ASSERT_TRUE(reading.move);
  const auto tried = api::answer_tictactoe_move(*reading.move, ctx, "r", api::TrialLimits{64, 1e9});
  ASSERT_TRUE(tried);
  EXPECT_EQ(tried->body, api::answer_tictactoe_move(*reading.move, ctx, "r")->body);
  EXPECT_EQ(json::parse(tried->body)["sequence"]["status"], "budget_exhausted") << tried->body;
}

}  // namespace
}  // namespace mpseq::tasks::tictactoe
