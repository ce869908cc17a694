// The condition and learn handlers: answers in docs/api.md's shape and every bad field located.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/library_json.hpp"
#include "api/primitive_handlers.hpp"
#include "engine/primitives/limits.hpp"
#include "engine/primitives/promp.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

std::shared_ptr<const primitives::Library> test_library() {
  Random rng(61);
  auto library = std::make_shared<primitives::Library>();
  library->name = "test";
  library->dims = {"x", "y", "gripper"};
  library->primitives["reach"] = primitives::testing::random_promp(rng, 3, 6, 1e-4);
  return library;
}

Response condition(const json& body, const std::string& name = "reach") {
  Request r;
  r.body = body.dump();
  r.params["name"] = name;
  return handle_condition(*test_library(), r);
}

Response learn(const json& body, std::map<std::string, std::string> query = {}) {
  Request r;
  r.body = body.dump();
  r.query = std::move(query);
  return handle_learn(r);
}

// The pointers named in a problem+json response.
std::vector<std::string> pointers(const Response& response) {
  std::vector<std::string> out;
  const json body = json::parse(response.body);
  for (const auto& e : body["errors"]) out.push_back(e["pointer"].get<std::string>());
  return out;
}

bool names(const Response& response, const std::string& pointer) {
  for (const auto& p : pointers(response))
    if (p == pointer) return true;
  return false;
}

TEST(ConditionHandler, AnswersInTheApiShape) {
  const auto library = test_library();
  const auto& promp = dynamic_cast<const primitives::ProMP&>(*library->find("reach"));
  const json body{{"points",
                   {{{"point", {{"x", 0.4}, {"gripper", 1.0}}}, {"phase", 0.5}, {"noise", 1e-6}},
                    {{"point", {{"y", promp.endpoint()[1]}}}}}},
                  {"trajectory_samples", 11}};
  const Response r = condition(body);
  ASSERT_EQ(r.status, 200) << r.body;
  const json out = json::parse(r.body);
  ASSERT_EQ(out["points"].size(), 2u);
  EXPECT_DOUBLE_EQ(out["points"][0]["phase"].get<double>(), 0.5);
  EXPECT_TRUE(out["points"][0].contains("reachable"));
  EXPECT_TRUE(out["points"][0]["distance"].is_number());
  // The second point lies on the (old) endpoint mean: its most likely phase is found, not given.
  EXPECT_TRUE(out["points"][1]["phase"].is_number());
  EXPECT_EQ(out["weights"]["mean"].size(), 18u);
  EXPECT_EQ(out["weights"]["cov"].size(), 18u);
  EXPECT_EQ(out["trajectory"]["phase"].size(), 11u);
  // The trajectory passes through the first point (noise 1e-6: within a few mm).
  EXPECT_NEAR(out["trajectory"]["mean"]["x"][5].get<double>(), 0.4, 5e-3);
  EXPECT_NEAR(out["trajectory"]["mean"]["gripper"][5].get<double>(), 1.0, 5e-3);
  // The weights are those of conditioning directly in the engine, in order.
  primitives::Point p1 = primitives::testing::make_point({0, 2}, {0.4, 1.0});
  p1.noise = 1e-6;
  auto direct = promp.condition_promp(p1, 0.5);
  ASSERT_TRUE(direct.has_value());
  const double z2 = out["points"][1]["phase"].get<double>();
  auto direct2 = (*direct)->condition_promp(primitives::testing::make_point({1}, {promp.endpoint()[1]}), z2);
  ASSERT_TRUE(direct2.has_value());
  for (int i = 0; i < 18; ++i)
    EXPECT_NEAR(out["weights"]["mean"][i].get<double>(), (*direct2)->mean()[i], 1e-12);
}

TEST(ConditionHandler, BadRequestsNameTheirField) {
  EXPECT_EQ(condition(json{{"points", json::array()}}, "nope").status, 404);
  EXPECT_TRUE(names(condition(json{{"points", {{{"point", {{"q", 1.0}}}}}}}), "/points/0/point/q"));
  EXPECT_TRUE(names(condition(json{{"points", {{{"point", {{"x", "a"}}}}}}}), "/points/0/point/x"));
  EXPECT_TRUE(
      names(condition(json{{"points", {{{"point", {{"x", 1.0}}}, {"phase", 1.5}}}}}), "/points/0/phase"));
  EXPECT_TRUE(
      names(condition(json{{"points", {{{"point", {{"x", 1.0}}}, {"noise", -1}}}}}), "/points/0/noise"));
  EXPECT_TRUE(
      names(condition(json{{"points", json::array()}, {"trajectory_samples", 0}}), "/trajectory_samples"));
  EXPECT_TRUE(
      names(condition(json{{"points", json::array()}, {"options", {{"metric", "l1"}}}}), "/options/metric"));
  EXPECT_TRUE(names(condition(json{{"points", {1}}}), "/points/0"));
  EXPECT_TRUE(names(condition(json::object()), "/points"));
  Request r;
  r.body = "{\"points\": [";
  r.params["name"] = "reach";
  const Response malformed = handle_condition(*test_library(), r);
  EXPECT_GE(malformed.status, 400);
  EXPECT_LT(malformed.status, 500);
}

json demonstrations() {
  json demos = json::array();
  for (int k = 0; k < 4; ++k) {
    json points = json::array(), time = json::array();
    const int t = 20 + 5 * k;
    for (int i = 0; i < t; ++i) {
      const double z = static_cast<double>(i) / (t - 1);
      points.push_back({z + 0.01 * k, std::sin(3 * z) - 0.02 * k});
      time.push_back(0.1 * i);
    }
    json demo{{"points", points}};
    if (k % 2 == 0) demo["time"] = time;  // time is optional
    demos.push_back(demo);
  }
  return json{{"dims", {"x", "y"}}, {"basis", {{"n", 8}}}, {"demonstrations", demos}};
}

TEST(LearnHandler, LearnsAProMPInLibraryForm) {
  const Response r = learn(demonstrations());
  ASSERT_EQ(r.status, 200) << r.body;
  const json out = json::parse(r.body);
  EXPECT_EQ(out["type"], "promp");
  EXPECT_EQ(out["basis"]["n"], 8);
  EXPECT_EQ(out["mean"].size(), 16u);
  // It loads back as a library primitive.
  auto primitive = primitive_from_json(out, {"x", "y"}, "/primitives/learned");
  ASSERT_TRUE(primitive.has_value()) << primitive.error().message;
  EXPECT_NEAR((*primitive)->endpoint()[0], 1.015, 0.02);
}

TEST(LearnHandler, TypeAndBasisFromTheQuery) {
  const Response r = learn(demonstrations(), {{"type", "dmp"}, {"n", "12"}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json out = json::parse(r.body);
  EXPECT_EQ(out["type"], "dmp");
  EXPECT_EQ(out["basis"]["n"], 12);
  EXPECT_EQ(out["weights"].size(), 24u);
  EXPECT_TRUE(primitive_from_json(out, {"x", "y"}, "").has_value());
}

TEST(LearnHandler, BadDemonstrationsNameTheirField) {
  json j = demonstrations();
  j["demonstrations"][1]["points"][3][0] = "NaN";
  EXPECT_TRUE(names(learn(j), "/demonstrations/1/points/3/0"));
  j = demonstrations();
  j["demonstrations"][0]["time"][2] = 0.0;
  EXPECT_TRUE(names(learn(j), "/demonstrations/0/time/2"));
  j = demonstrations();
  j["demonstrations"][0]["time"].erase(0);
  EXPECT_TRUE(names(learn(j), "/demonstrations/0/time"));
  j = demonstrations();
  j["demonstrations"][2]["points"][0] = {1.0};
  EXPECT_TRUE(names(learn(j), "/demonstrations/2/points/0"));
  j = demonstrations();
  j["basis"]["n"] = 0;
  EXPECT_TRUE(names(learn(j), "/basis/n"));
  j["basis"]["n"] = 1000000;
  EXPECT_TRUE(names(learn(j), "/basis/n"));
  j = demonstrations();
  j["dims"] = {"x", "x"};
  EXPECT_TRUE(names(learn(j), "/dims/1"));
  EXPECT_TRUE(names(learn(demonstrations(), {{"type", "spline"}}), "?type"));
  EXPECT_TRUE(names(learn(demonstrations(), {{"n", "ten"}}), "?n"));
  j = demonstrations();
  j["demonstrations"] = json::array();
  EXPECT_TRUE(names(learn(j), "/demonstrations"));
  j = demonstrations();
  j["demonstrations"][0]["points"] = {{0.0, 0.0}};
  EXPECT_TRUE(names(learn(j), "/demonstrations/0/points"));
}

// Every demonstration's problems as the answer lists them, each the engine's sentence
// (primitives::recording_problem, check_demonstration_count) at the demonstration's pointer, one per
// demonstration, in their order; more demonstrations than the limit are refused before any is read.
TEST(LearnHandler, TheDemonstrationsProblemsAreListedInTheirOrder) {
  const auto errors = [](const Response& r) {
    EXPECT_EQ(r.status, 422) << r.body;
    const json body = json::parse(r.body);
    EXPECT_EQ(body["detail"], "invalid demonstrations");
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& e : body["errors"]) out.emplace_back(e["pointer"], e["message"]);
    return out;
  };
  json j = demonstrations();
  j["demonstrations"][0]["time"][5] = 0.1;
  j["demonstrations"][1]["points"] = {{0.0, 0.0}};
  j["demonstrations"][2]["points"] = json::array();
  j["demonstrations"][3]["time"] = {0.0, 1.0};
  using P = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(errors(learn(j)), (P{{"/demonstrations/0/time/5", "time must increase strictly"},
                                 {"/demonstrations/1/points", "a demonstration needs at least 2 samples"},
                                 {"/demonstrations/2/points", "a demonstration needs at least 2 samples"},
                                 {"/demonstrations/3/time", "must have 35 entries, has 2"}}));
  j = demonstrations();
  j["demonstrations"] = json::array();
  for (int k = 0; k <= primitives::limits::kMaxDemonstrations; ++k) j["demonstrations"].push_back(7);
  EXPECT_EQ(errors(learn(j)),
            (P{{"/demonstrations", "more than " + std::to_string(primitives::limits::kMaxDemonstrations) +
                                       " demonstrations (limit)"}}));
}

TEST(ConditionHandler, DmpInBetweenPhaseIsALocatedError) {
  auto library = std::make_shared<primitives::Library>();
  library->dims = {"x", "y"};
  const json dmp = json::parse(learn(demonstrations(), {{"type", "dmp"}}).body);
  library->primitives["move"] = primitive_from_json(dmp, library->dims, "").value();
  Request r;
  r.params["name"] = "move";
  r.body = json{{"points", {{{"point", {{"x", 0.5}}}, {"phase", 0.5}}}}}.dump();
  const Response bad = handle_condition(*library, r);
  EXPECT_EQ(bad.status, 422);
  EXPECT_TRUE(names(bad, "/points/0/phase"));
  r.body = json{{"points", {{{"point", {{"x", 1.5}, {"y", 0.0}}}, {"phase", 1.0}, {"noise", 0.0}}}}}.dump();
  const Response good = handle_condition(*library, r);
  ASSERT_EQ(good.status, 200) << good.body;
  const json out = json::parse(good.body);
  EXPECT_NEAR(out["trajectory"]["mean"]["x"].back().get<double>(), 1.5, 1e-9);
  EXPECT_EQ(out["primitive"]["type"], "dmp");
}

}  // namespace
}  // namespace mpseq::api
