// The sequence handler end to end in-process: docs/api.md's request and response shapes, located 422s
// for every bad field, unsolvable requests as 200 results, byte-identical output for a seed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/job_json.hpp"
#include "api/json_writer.hpp"
#include "api/library_json.hpp"
#include "api/sequence_handler.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "support/api/sequence_answer.hpp"
#include "support/evaluation/pick_and_place.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

json scene_request(double stone_x, double stone_y, double field_x, double field_y) {
  const auto library = testing::pick_and_place_library();
  return {{"grammar", std::string(testing::kPickAndPlaceGrammar)},
          {"library", library_to_json(*library)},
          {"transition", {{"x", 0.30}, {"y", 0.0}, {"z", 0.30}, {"gripper", 1.0}}},
          {"viapoints", json::array()},
          {"targets",
           {{"stone", {{{"point", {{"x", stone_x}, {"y", stone_y}, {"z", 0.02}}}, {"label", "4"}}}},
            {"field", {{{"point", {{"x", field_x}, {"y", field_y}, {"z", 0.02}}}, {"label", "7"}}}}}},
          {"mode", "sample"},
          {"n", 1},
          {"seed", 7},
          {"options",
           {{"k_sigma", 2.0},
            {"metric", "per_dimension"},
            {"max_depth", 64},
            {"max_evaluations", 100000},
            {"deadline_ms", 2000},
            {"trajectory_samples", 50}}}};
}

Response call(const json& body) {
  return testing::answer_sequence_text(body.dump(), Context{});
}

TEST(SequenceApi, SolvedResponseHasTheApiShape) {
  const Response response = call(scene_request(0.72, 0.30, 0.50, -0.30));
  ASSERT_EQ(response.status, 200) << response.body;
  const json out = json::parse(response.body);
  EXPECT_FALSE(out.contains("id")) << "the transport adds the id";
  EXPECT_EQ(out["status"], "solved");
  EXPECT_EQ(out["seed"], 7);
  ASSERT_EQ(out["sequences"].size(), 1u);
  const json& seq = out["sequences"][0];
  EXPECT_EQ(seq["terminals"], json({"pick_far", "close", "place_right", "open", "home"}));
  EXPECT_DOUBLE_EQ(seq["probability"].get<double>(), 0.60 * 0.53);
  ASSERT_EQ(seq["steps"].size(), 5u);
  const json& pick = seq["steps"][0];
  EXPECT_EQ(pick["terminal"], "pick_far");
  EXPECT_EQ(pick["primitive"], "pick_far");
  EXPECT_EQ(pick["start"].size(), 4u);
  EXPECT_EQ(pick["end"].size(), 4u);
  ASSERT_EQ(pick["consumed"].size(), 1u);
  EXPECT_EQ(pick["consumed"][0]["keyword"], "stone");
  EXPECT_EQ(pick["consumed"][0]["label"], "4");
  EXPECT_NEAR(pick["consumed"][0]["point"]["x"].get<double>(), 0.72, 1e-12);
  EXPECT_GT(pick["consumed"][0]["phase"].get<double>(), 0.5);
  EXPECT_EQ(pick["trajectory"]["phase"].size(), 50u);
  EXPECT_EQ(pick["trajectory"]["mean"]["x"].size(), 50u);
  EXPECT_EQ(pick["trajectory"]["std"]["gripper"].size(), 50u);
  // The step ends where the next starts.
  for (const char* d : {"x", "y", "z", "gripper"})
    EXPECT_NEAR(seq["steps"][1]["start"][d].get<double>(), pick["end"][d].get<double>(), 1e-3);

  const json& tree = seq["tree"];
  EXPECT_EQ(tree["symbol"], "START");
  EXPECT_EQ(tree["kind"], "nonterminal");
  EXPECT_EQ(tree["rule"], 0);
  EXPECT_EQ(tree["p"], 1.0);
  EXPECT_EQ(tree["attributes"]["in"]["targets"], json({{"field", 1}, {"stone", 1}}));
  EXPECT_EQ(tree["attributes"]["out"]["targets"], json({{"field", 0}, {"stone", 0}}));
  EXPECT_EQ(tree["attributes"]["in"]["viapoints"], 0);
  const json& move = tree["children"][0];
  EXPECT_EQ(move["symbol"], "MOVE");
  EXPECT_EQ(move["alternative"], 1);
  EXPECT_DOUBLE_EQ(move["p"].get<double>(), 0.60);
  const json& leaf = move["children"][0];
  EXPECT_EQ(leaf["kind"], "terminal");
  EXPECT_EQ(leaf["primitive"], "pick_far");
  EXPECT_EQ(leaf["keywords"], json({"stone"}));
  EXPECT_EQ(leaf["consumed"][0]["label"], "4");
  EXPECT_EQ(leaf["start"], pick["start"]);
  EXPECT_EQ(leaf["end"], pick["end"]);

  EXPECT_GT(out["stats"]["evaluations"].get<int>(), 0);
  EXPECT_TRUE(out["stats"].contains("backtracks"));
  EXPECT_TRUE(out["stats"].contains("conditionings"));
  EXPECT_TRUE(out["stats"].contains("elapsed_ms"));
}

TEST(SequenceApi, SameSeedGivesByteIdenticalJson) {
  json body = scene_request(0.70, 0.30, 0.50, -0.15);
  body["n"] = 4;
  body["options"]["report_elapsed"] = false;
  const Response a = call(body), b = call(body);
  ASSERT_EQ(a.status, 200);
  EXPECT_EQ(a.body, b.body);
  EXPECT_FALSE(json::parse(a.body)["stats"].contains("elapsed_ms"));
  body["mode"] = "top_k";
  body["k"] = 3;
  EXPECT_EQ(call(body).body, call(body).body);
}

// The pick-and-place grammar and library stored under the name "pp".
class PickAndPlaceCatalog : public Catalog {
 public:
  Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view name) const override {
    return name == "pp" ? grammar_ : nullptr;
  }
  Expected<std::shared_ptr<const primitives::Library>> library(std::string_view name) const override {
    return name == "pp" ? library_ : nullptr;
  }

 private:
  std::shared_ptr<const grammar::Grammar> grammar_ = testing::make_grammar(testing::kPickAndPlaceGrammar);
  std::shared_ptr<const primitives::Library> library_ = testing::pick_and_place_library();
};

// A stored library's adaptations are kept between requests; an inline library's are not (its
// primitives die with the request). Either way the answer is the one computed without the cache.
TEST(SequenceApi, OnlyAStoredLibrarysAdaptationsAreKept) {
  PickAndPlaceCatalog catalog;
  primitives::AdaptationCache cache(64 << 20);
  Context plain, cached;
  plain.catalog = cached.catalog = &catalog;
  cached.adaptations = &cache;
  json inline_body = scene_request(0.70, 0.30, 0.50, -0.15);
  inline_body["options"]["report_elapsed"] = false;
  const auto inline_plain = testing::answer_sequence_body(inline_body, plain, "r");
  ASSERT_EQ(inline_plain.status, 200) << inline_plain.body;
  EXPECT_EQ(testing::answer_sequence_body(inline_body, cached, "r").body, inline_plain.body);
  EXPECT_EQ(cache.stats().hits + cache.stats().misses, 0u) << "an inline library went through the cache";

  json stored_body = inline_body;
  stored_body["library"] = "pp";
  const auto stored_plain = testing::answer_sequence_body(stored_body, plain, "r");
  ASSERT_EQ(stored_plain.status, 200) << stored_plain.body;
  EXPECT_EQ(testing::answer_sequence_body(stored_body, cached, "r").body, stored_plain.body);
  const auto first = cache.stats();
  EXPECT_GT(first.misses, 0u);
  EXPECT_EQ(testing::answer_sequence_body(stored_body, cached, "r").body, stored_plain.body);
  const auto second = cache.stats();
  EXPECT_EQ(second.misses, first.misses) << "the same stored request again adapted something anew";
  EXPECT_GT(second.hits, first.hits);
}

// The handler's options change where the answer goes and how far a first attempt may run, never
// its bytes: written into a caller's writer, or within a trial it does not outgrow, it is the same
// text; a trial it outgrows answers nothing and writes nothing.
TEST(SequenceApi, TheAnswersOptionsLeaveItsBytesAlone) {
  json body = scene_request(0.72, 0.30, 0.50, -0.30);
  body["options"]["report_elapsed"] = false;
  auto resolved = sequence_request_from_json(body, Context{});
  ASSERT_TRUE(resolved) << resolved.error().message;
  const auto plain = answer_sequence(*resolved, Context{}, "r");
  ASSERT_TRUE(plain);
  ASSERT_EQ(plain->status, 200) << plain->body;
  EXPECT_EQ(plain->outcome, "solved");

  JsonWriter into(64);
  const auto written = answer_sequence(*resolved, Context{}, "r", {&into, std::nullopt});
  ASSERT_TRUE(written);
  EXPECT_EQ(written->status, 200);
  EXPECT_TRUE(written->body.empty()) << "the text went into the caller's writer, not the body";
  EXPECT_EQ(written->outcome, plain->outcome);
  EXPECT_EQ(into.take(), plain->body);

  const auto roomy = answer_sequence(*resolved, Context{}, "r", {nullptr, TrialLimits{100000, 1e9}});
  ASSERT_TRUE(roomy) << "the scene takes far fewer than 100 000 evaluations";
  EXPECT_EQ(roomy->body, plain->body);

  JsonWriter untouched(64);
  EXPECT_FALSE(answer_sequence(*resolved, Context{}, "r", {&untouched, TrialLimits{1, 1e9}}))
      << "the scene takes more than one evaluation";
  EXPECT_TRUE(untouched.take().empty());

  // A bound of the request's own, below the trial's, is its answer within the trial as without it.
  body["options"]["max_evaluations"] = 2;
  auto bounded = sequence_request_from_json(body, Context{});
  ASSERT_TRUE(bounded) << bounded.error().message;
  const auto own = answer_sequence(*bounded, Context{}, "r");
  const auto tried = answer_sequence(*bounded, Context{}, "r", {nullptr, TrialLimits{64, 1e9}});
  ASSERT_TRUE(own && tried);
  EXPECT_EQ(json::parse(own->body)["status"], "budget_exhausted") << own->body;
  EXPECT_EQ(tried->body, own->body);
}

TEST(SequenceApi, UnsolvableIsAResultWithItsReason) {
  const Response response = call(scene_request(0.70, 0.55, 0.50, -0.30));
  ASSERT_EQ(response.status, 200) << response.body;
  const json out = json::parse(response.body);
  EXPECT_EQ(out["status"], "unsolvable");
  EXPECT_TRUE(out["sequences"].empty());
  EXPECT_THAT(out["reason"].get<std::string>(),
              HasSubstr("No primitive that uses stone 4 (pick_near, pick_far)"));
  ASSERT_FALSE(out["failures"].empty());
  const json& f = out["failures"][0];
  EXPECT_EQ(f["assert"], "reachable_target");
  EXPECT_EQ(f["symbol_path"][0], "START");
  EXPECT_EQ(f["primitive"], "pick_far");
  EXPECT_EQ(f["dimension"], "y");
  EXPECT_EQ(f["point"], json({{"x", 0.70}, {"y", 0.55}, {"z", 0.02}}));
  EXPECT_GT(f["distance"].get<double>(), 2.0);
}

TEST(SequenceApi, BudgetExhaustedSaysWhichBound) {
  json body = scene_request(0.72, 0.30, 0.50, -0.30);
  body["options"]["max_evaluations"] = 3;
  const json out = json::parse(call(body).body);
  EXPECT_EQ(out["status"], "budget_exhausted");
  EXPECT_EQ(out["bound"], "max_evaluations");
  EXPECT_THAT(out["reason"].get<std::string>(), HasSubstr("max_evaluations"));
}

// A job tells a search its cancel cut short from one that ended by itself through
// api::ended_cancelled, which reads the answer's first member: the real answers, cut and not.
TEST(SequenceApi, ASearchCutByItsCancelFlagEndsCancelledAndOtherBoundsDoNot) {
  const std::atomic<bool> cancel{true};
  Context cancelled_context;
  cancelled_context.cancel = &cancel;
  const Response cut =
      testing::answer_sequence_text(scene_request(0.72, 0.30, 0.50, -0.30).dump(), cancelled_context);
  ASSERT_EQ(cut.status, 200) << cut.body;
  EXPECT_EQ(json::parse(cut.body)["bound"], "cancelled") << cut.body;
  EXPECT_TRUE(ended_cancelled(JobKind::sequence, cut, true));
  EXPECT_FALSE(ended_cancelled(JobKind::sequence, cut, false));

  json bounded = scene_request(0.72, 0.30, 0.50, -0.30);
  bounded["options"]["max_evaluations"] = 3;
  const Response exhausted = call(bounded);
  ASSERT_EQ(json::parse(exhausted.body)["status"], "budget_exhausted");
  EXPECT_FALSE(ended_cancelled(JobKind::sequence, exhausted, true)) << exhausted.body;
  const Response solved = call(scene_request(0.72, 0.30, 0.50, -0.30));
  ASSERT_EQ(json::parse(solved.body)["status"], "solved");
  EXPECT_FALSE(ended_cancelled(JobKind::sequence, solved, true)) << "solved before the cancel reached it";
}

// Every bad field is a 422 problem+json naming it.
std::vector<std::string> pointers(const Response& r) {
  std::vector<std::string> out;
  const json problem = json::parse(r.body);
  for (const auto& e : problem["errors"]) out.push_back(e["pointer"]);
  return out;
}

TEST(SequenceApi, BadFieldsAreLocated) {
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    const char* pointer;
  };
  const std::vector<Case> cases = {
      {"unknown dimension", [](json& b) { b["targets"]["stone"][0]["point"]["w"] = 1; },
       "/targets/stone/0/point/w"},
      {"not a number", [](json& b) { b["transition"]["x"] = "high"; }, "/transition/x"},
      {"mode", [](json& b) { b["mode"] = "best"; }, "/mode"},
      {"n too large", [](json& b) { b["n"] = 100000; }, "/n"},
      {"negative seed", [](json& b) { b["seed"] = -1; }, "/seed"},
      {"k_sigma", [](json& b) { b["options"]["k_sigma"] = 0; }, "/options/k_sigma"},
      {"metric", [](json& b) { b["options"]["metric"] = "euclid"; }, "/options/metric"},
      {"unknown option", [](json& b) { b["options"]["speed"] = 1; }, "/options/speed"},
      {"depth", [](json& b) { b["options"]["max_depth"] = 0; }, "/options/max_depth"},
      {"targets shape", [](json& b) { b["targets"]["stone"] = 3; }, "/targets/stone"},
      {"target without point",
       [](json& b) {
         b["targets"]["stone"][0] = {{"label", "4"}};
       },
       "/targets/stone/0"},
      {"missing keyword key", [](json& b) { b["targets"].erase("field"); }, "/targets"},
      {"unknown member", [](json& b) { b["colour"] = "red"; }, "/colour"},
      {"no library", [](json& b) { b.erase("library"); }, "/library"},
      {"unknown stored grammar", [](json& b) { b["grammar"] = "nope"; }, "/grammar"},
      {"grammar notation error", [](json& b) { b["grammar"] = "START -> MOVE (1.5)\nMOVE -> home (1.0)\n"; },
       "/grammar"},
      {"library error", [](json& b) { b["library"]["primitives"]["home"]["noise"] = -1; },
       "/library/primitives/home/noise"},
      {"start", [](json& b) { b["start"] = "MOVE"; }, "/start"},
  };
  for (const auto& c : cases) {
    json body = scene_request(0.72, 0.30, 0.50, -0.30);
    c.edit(body);
    const Response r = call(body);
    EXPECT_EQ(r.status, 422) << c.what << ": " << r.body;
    EXPECT_EQ(r.content_type, "application/problem+json") << c.what;
    const auto where = pointers(r);
    EXPECT_THAT(where, ::testing::Contains(::testing::StartsWith(c.pointer))) << c.what << ": " << r.body;
  }
}

TEST(SequenceApi, MalformedJsonIsAProblemNotACrash) {
  // not JSON at all: Bad Request, not a schema problem
  EXPECT_EQ(testing::answer_sequence_text("{\"grammar\": ", Context{}).status, 400);
  const Response deep =
      testing::answer_sequence_text(std::string(100, '[') + std::string(100, ']'), Context{});
  EXPECT_GE(deep.status, 400);
  EXPECT_LT(deep.status, 500);
}

TEST(SequenceApi, ATerminalWithoutAPrimitiveIsLocatedInTheGrammar) {
  json body = scene_request(0.72, 0.30, 0.50, -0.30);
  body["library"]["primitives"].erase("home");
  const Response r = call(body);
  ASSERT_EQ(r.status, 422);
  EXPECT_THAT(r.body, HasSubstr("terminal 'home' runs primitive 'home'"));
  EXPECT_THAT(pointers(r), ::testing::Contains(::testing::StartsWith("/grammar")));
}

// User attributes in the answer: each node's values beside the scheme's own.
TEST(AttributeSequence, ResponseJsonShowsTheValuesUnderEachNodesAttributes) {
  const auto library = testing::pick_and_place_library();
  json body = {{"grammar", std::string(testing::kPickAndPlaceLoopGrammar)},
               {"library", api::library_to_json(*library)},
               {"transition", {{"x", 0.30}, {"y", 0.0}, {"z", 0.30}, {"gripper", 1.0}}},
               {"targets",
                {{"stone",
                  {{{"point", {{"x", 0.72}, {"y", 0.30}, {"z", 0.02}}}},
                   {{"point", {{"x", 0.42}, {"y", 0.27}, {"z", 0.02}}}}}},
                 {"field",
                  {{{"point", {{"x", 0.50}, {"y", -0.30}, {"z", 0.02}}}},
                   {{"point", {{"x", 0.50}, {"y", -0.18}, {"z", 0.02}}}}}}}},
               {"mode", "most_probable"},
               {"seed", 1}};
  const api::Response response = call(body);
  ASSERT_EQ(response.status, 200) << response.body;
  const json out = json::parse(response.body);
  ASSERT_EQ(out["status"], "solved") << response.body;
  const json& tree = out["sequences"][0]["tree"];
  EXPECT_EQ(tree["attributes"]["values"], json({{"max_repetitions", 2}}));
  EXPECT_EQ(tree["children"][0]["attributes"]["values"], json({{"left", 2}, {"done", 1}}));
  EXPECT_TRUE(tree["children"][0]["attributes"].contains("in"));  // the MP scheme's values stay
  EXPECT_FALSE(tree["children"][0]["children"][0]["attributes"].contains("values"));  // MOVE has none
}

}  // namespace
}  // namespace mpseq::api
