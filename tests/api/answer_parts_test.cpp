// What a sequence answer holds ("include", options.trajectory): the conditioned weights are the
// condition endpoint's for the same points, bit for bit; rolling them out on a basis built here
// reproduces the answer's trajectory at any phases asked for; every combination of parts is in the
// response schema and holds exactly those parts; bad values are refused at their pointers.
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "api/answer_parts.hpp"
#include "api/primitive_handlers.hpp"
#include "api/schema_validation.hpp"
#include "api/sequence_handler.hpp"
#include "api/tictactoe_handlers.hpp"
#include "engine/tasks/tictactoe/layout.hpp"
#include "tests/support/api/example_catalog.hpp"
#include "tests/support/api/sequence_answer.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;
using testing::ExampleCatalog;

const ExampleCatalog& catalog() {
  static const ExampleCatalog c;
  return c;
}

json at(const tasks::tictactoe::Location& l) {
  return {{"x", l.x}, {"y", l.y}, {"z", l.z}};
}

// From home, stone 4 to field 2 (as the web UI's scene): five steps, each conditioned on its
// transition and targets.
json request(json include = nullptr, json options = json::object()) {
  const auto layout = tasks::tictactoe::standard_layout();
  json home = at(layout.home.at);
  home["gripper"] = layout.home.gripper;
  options["report_elapsed"] = false;
  json body{{"grammar", "tictactoe"},
            {"library", "tictactoe"},
            {"transition", std::move(home)},
            {"targets",
             {{"stone", {{{"point", at(layout.stone("4")->at)}, {"label", "4"}}}},
              {"field", {{{"point", at(layout.fields[2].at)}, {"label", "2"}}}}}},
            {"seed", 3},
            {"options", std::move(options)}};
  if (!include.is_null()) body["include"] = std::move(include);
  return body;
}

Response answer(const json& body) {
  return testing::answer_sequence_body(body, Context{&catalog()});
}

json solved(const json& body) {
  const Response r = answer(body);
  EXPECT_EQ(r.status, 200) << r.body;
  json j = json::parse(r.body);
  EXPECT_EQ(j["status"], "solved") << r.body.substr(0, 2000);
  return j;
}

std::vector<std::string> pointers(const Response& r) {
  std::vector<std::string> out;
  const json problem = json::parse(r.body);
  for (const auto& e : problem["errors"]) out.push_back(e["pointer"]);
  return out;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

TEST(AnswerParts, WithoutIncludeTheAnswerIsTodaysAndNamingItsPartsChangesNoByte) {
  const Response plain = answer(request());
  ASSERT_EQ(plain.status, 200) << plain.body;
  const json j = json::parse(plain.body);
  const json& seq = j["sequences"][0];
  for (const char* part : {"terminals", "steps", "tree"}) EXPECT_TRUE(seq.contains(part)) << part;
  EXPECT_TRUE(seq["steps"][0].contains("trajectory"));
  EXPECT_FALSE(seq["steps"][0].contains("weights"));
  EXPECT_EQ(seq["steps"][0]["trajectory"]["phase"].size(), 50u);
  const Response named = answer(request({"tree", "trajectory", "steps", "terminals"}));
  EXPECT_EQ(named.body, plain.body);
}

// The points a step was conditioned on, as POST …/condition takes them: its transition at phase
// 0 (the request's for the first step, the previous step's end after), then what it consumed at
// the phases the evaluation found.
json condition_body(const json& transition, const json& step) {
  json points = json::array();
  points.push_back({{"point", transition}, {"phase", 0.0}});
  for (const auto& c : step["consumed"]) points.push_back({{"point", c["point"]}, {"phase", c["phase"]}});
  return {{"points", std::move(points)}};
}

TEST(AnswerParts, WeightsAreTheConditionEndpointsForTheSamePointsBitForBit) {
  const json body = request({"steps", "weights", "covariance"});
  const json j = solved(body);
  const json& steps = j["sequences"][0]["steps"];
  ASSERT_EQ(steps.size(), 5u);
  const auto library = catalog().library("tictactoe").value();
  json transition = body["transition"];
  std::size_t compared = 0;
  for (const auto& step : steps) {
    Request r;
    r.params["name"] = step["primitive"];
    r.body = condition_body(transition, step).dump();
    const Response c = handle_condition(*library, r);
    ASSERT_EQ(c.status, 200) << c.body;
    const json reference = json::parse(c.body)["weights"];
    const json& weights = step["weights"];
    EXPECT_EQ(weights["type"], "promp");
    ASSERT_EQ(weights["mean"].size(), reference["mean"].size());
    ASSERT_EQ(weights["cov"].size(), reference["cov"].size());
    for (std::size_t i = 0; i < reference["mean"].size(); ++i, ++compared)
      ASSERT_TRUE(same_bits(weights["mean"][i], reference["mean"][i])) << step["primitive"] << " mean " << i;
    for (std::size_t i = 0; i < reference["cov"].size(); ++i)
      for (std::size_t k = 0; k < reference["cov"][i].size(); ++k, ++compared)
        ASSERT_TRUE(same_bits(weights["cov"][i][k], reference["cov"][i][k])) << "cov " << i << "," << k;
    transition = step["end"];
  }
  EXPECT_EQ(compared, 5u * (60 + 60 * 60));
}

// An independent rollout: the normalised Gaussian basis of docs/primitives.md, written out here.
std::vector<double> activations(int n, double overlap, double z) {
  const double h = -1.0 / (8.0 * n * n * std::log(overlap));
  std::vector<double> phi(static_cast<std::size_t>(n));
  double sum = 0;
  for (int i = 0; i < n; ++i)
    sum += phi[i] = std::exp(-std::pow(z - static_cast<double>(i) / (n - 1), 2) / (2 * h));
  for (auto& p : phi) p /= sum;
  return phi;
}

// The answer's trajectory of every step against Phi w and sqrt(phi^T Sigma_dd phi + noise_d).
void expect_rollout_reproduces(const json& j, bool with_std) {
  const json library = json::parse(testing::tictactoe_example_file("library.json"));
  const auto& dims = library["dims"];
  std::size_t checked = 0;
  for (const auto& step : j["sequences"][0]["steps"]) {
    const json& primitive = library["primitives"][step["primitive"].get<std::string>()];
    const int n = primitive["basis"]["n"];
    const double overlap = primitive["basis"]["overlap"];
    const json& w = step["weights"];
    const json& t = step["trajectory"];
    ASSERT_EQ(t.contains("std"), with_std);
    for (std::size_t s = 0; s < t["phase"].size(); ++s) {
      const auto phi = activations(n, overlap, t["phase"][s]);
      for (std::size_t d = 0; d < dims.size(); ++d, ++checked) {
        double mean = 0, var = 0;
        for (int k = 0; k < n; ++k) {
          mean += phi[k] * w["mean"][d * n + k].get<double>();
          if (with_std)
            for (int l = 0; l < n; ++l) var += phi[k] * phi[l] * w["cov"][d * n + k][d * n + l].get<double>();
        }
        const std::string dim = dims[d];
        EXPECT_NEAR(t["mean"][dim][s].get<double>(), mean, 1e-12)
            << step["primitive"] << " " << dim << " " << s;
        if (with_std) {
          EXPECT_NEAR(t["std"][dim][s].get<double>(), std::sqrt(var + primitive["noise"][d].get<double>()),
                      1e-10);
        }
      }
    }
  }
  EXPECT_GT(checked, 0u);
}

TEST(AnswerParts, RollingOutTheWeightsAtExplicitPhasesReproducesTheTrajectory) {
  const std::vector<double> phases = {0.0, 0.013, 0.25, 0.5, 0.61803, 0.99, 1.0};
  const json j =
      solved(request({"trajectory", "weights", "covariance"}, {{"trajectory", {{"phases", phases}}}}));
  const json& t = j["sequences"][0]["steps"][2]["trajectory"];
  EXPECT_EQ(t["phase"].get<std::vector<double>>(), phases);
  EXPECT_FALSE(t.contains("time"));
  expect_rollout_reproduces(j, true);
}

TEST(AnswerParts, EvenlySpacedSamplesAreTheExplicitPhasesOfTheSameCount) {
  const json even =
      solved(request({"trajectory", "weights", "covariance"}, {{"trajectory", {{"samples", 7}}}}));
  expect_rollout_reproduces(even, true);
  const json explicit_phases =
      solved(request({"trajectory", "weights", "covariance"},
                     {{"trajectory", {{"phases", {0.0, 1 / 6.0, 2 / 6.0, 0.5, 4 / 6.0, 5 / 6.0, 1.0}}}}}));
  EXPECT_EQ(even["sequences"][0]["steps"][1]["trajectory"],
            explicit_phases["sequences"][0]["steps"][1]["trajectory"]);
  const json old_option = solved(request(nullptr, {{"trajectory_samples", 7}}));
  const json new_option = solved(request(nullptr, {{"trajectory", {{"samples", 7}}}}));
  EXPECT_EQ(old_option, new_option);
}

TEST(AnswerParts, TimeSamplesAreTheControllersTicksOverTheDuration) {
  // 0.29 s at 100 Hz: 0, 0.01, ..., 0.28 (29 ticks) and the end itself, 0.29.
  const json j = solved(request({"trajectory", "weights"},
                                {{"trajectory", {{"duration", 0.29}, {"rate", 100}, {"std", false}}}}));
  const json& t = j["sequences"][0]["steps"][0]["trajectory"];
  ASSERT_EQ(t["time"].size(), 30u);
  ASSERT_EQ(t["phase"].size(), 30u);
  for (std::size_t k = 0; k < 29; ++k) EXPECT_DOUBLE_EQ(t["time"][k].get<double>(), k / 100.0);
  EXPECT_EQ(t["time"][29].get<double>(), 0.29);
  EXPECT_EQ(t["phase"][29].get<double>(), 1.0);
  for (std::size_t k = 0; k < 30; ++k)
    EXPECT_DOUBLE_EQ(t["phase"][k].get<double>(), t["time"][k].get<double>() / 0.29);
  expect_rollout_reproduces(j, false);
  // 2 s at 50 Hz ends on a tick: 101 samples.
  const json whole = solved(request({"trajectory"}, {{"trajectory", {{"duration", 2}, {"rate", 50}}}}));
  EXPECT_EQ(whole["sequences"][0]["steps"][0]["trajectory"]["time"].size(), 101u);
}

TEST(AnswerParts, MeanOnlyLeavesTheStandardDeviationOutAndTheMeanAsItWas) {
  const json both = solved(request({"trajectory"}));
  const json mean_only = solved(request({"trajectory"}, {{"trajectory", {{"samples", 50}, {"std", false}}}}));
  const json& a = both["sequences"][0]["steps"][3]["trajectory"];
  const json& b = mean_only["sequences"][0]["steps"][3]["trajectory"];
  EXPECT_TRUE(a.contains("std"));
  EXPECT_FALSE(b.contains("std"));
  EXPECT_EQ(a["mean"], b["mean"]);
  EXPECT_EQ(a["phase"], b["phase"]);
}

// Which of the six parts an answer's sequence holds, in kAnswerPartNames' order.
std::vector<std::string> parts_held(const json& seq) {
  const json step = seq.contains("steps") ? seq["steps"][0] : json::object();
  std::vector<std::string> held;
  if (seq.contains("terminals")) held.push_back("terminals");
  if (step.contains("start") && step.contains("end") && step.contains("consumed")) held.push_back("steps");
  if (step.contains("trajectory")) held.push_back("trajectory");
  if (step.contains("weights")) held.push_back("weights");
  if (step.contains("weights") && step["weights"].contains("cov")) held.push_back("covariance");
  if (seq.contains("tree")) held.push_back("tree");
  return held;
}

TEST(AnswerParts, EveryCombinationIsInTheResponseSchemaAndHoldsExactlyItsParts) {
  const std::vector<std::string> names(std::begin(kAnswerPartNames), std::end(kAnswerPartNames));
  for (unsigned mask = 0; mask < 64; ++mask) {
    json include = json::array();
    std::vector<std::string> expected;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (mask & (1u << i)) include.push_back(names[i]);
    for (std::size_t i = 0; i < names.size(); ++i)
      if ((mask & (1u << i)) || (names[i] == "weights" && (mask & (1u << 4)))) expected.push_back(names[i]);
    json j = solved(request(include, {{"trajectory", {{"samples", 3}}}}));
    j["id"] = "seq-test";
    auto valid = validate_against_schema("sequence.json", j);
    EXPECT_TRUE(valid) << include.dump() << ": "
                       << (valid ? ""
                           : valid.error().problems.empty()
                               ? valid.error().message
                               : valid.error().problems[0].where + " " + valid.error().problems[0].message);
    EXPECT_EQ(parts_held(j["sequences"][0]), expected) << include.dump();
    EXPECT_EQ(j["sequences"][0].contains("steps"), (mask & 0b011110u) != 0) << include.dump();
  }
}

TEST(AnswerParts, TheSchemaRefusesAnAnswerWithAPartOutOfPlace) {
  json j = solved(request({"steps", "weights"}));
  j["id"] = "seq-test";
  ASSERT_TRUE(validate_against_schema("sequence.json", j));
  json broken = j;
  broken["sequences"][0]["steps"][0].erase("end");  // start and consumed without end
  EXPECT_FALSE(validate_against_schema("sequence.json", broken));
  broken = j;
  broken["sequences"][0]["steps"][0]["weights"].erase("mean");
  EXPECT_FALSE(validate_against_schema("sequence.json", broken));
  broken = j;
  broken["sequences"][0]["weights"] = json::array();
  EXPECT_FALSE(validate_against_schema("sequence.json", broken));
}

TEST(AnswerParts, BadIncludeAndTrajectoryValuesAreRefusedAtTheirPointers) {
  struct Case {
    json include;
    json options;
    std::string pointer;
  };
  const std::vector<Case> cases = {
      {{"steps", "weight"}, json::object(), "/include/1"},
      {"weights", json::object(), "/include"},
      {{"tree", "tree"}, json::object(), "/include/1"},
      {{7}, json::object(), "/include/0"},
      {nullptr, {{"trajectory", json::object()}}, "/options/trajectory"},
      {nullptr, {{"trajectory", 50}}, "/options/trajectory"},
      {nullptr, {{"trajectory", {{"samples", -1}}}}, "/options/trajectory/samples"},
      {nullptr, {{"trajectory", {{"samples", 10001}}}}, "/options/trajectory/samples"},
      {nullptr, {{"trajectory", {{"samples", 5}, {"phases", {0.5}}}}}, "/options/trajectory"},
      {nullptr, {{"trajectory", {{"phases", json::array()}}}}, "/options/trajectory/phases"},
      {nullptr, {{"trajectory", {{"phases", {0.5, 1.5}}}}}, "/options/trajectory/phases/1"},
      {nullptr, {{"trajectory", {{"phases", {0.5, "1"}}}}}, "/options/trajectory/phases/1"},
      {nullptr, {{"trajectory", {{"duration", 1}}}}, "/options/trajectory"},
      {nullptr, {{"trajectory", {{"duration", 0}, {"rate", 100}}}}, "/options/trajectory/duration"},
      {nullptr, {{"trajectory", {{"duration", 1}, {"rate", -5}}}}, "/options/trajectory/rate"},
      {nullptr, {{"trajectory", {{"duration", 1000}, {"rate", 1000}}}}, "/options/trajectory"},
      {nullptr, {{"trajectory", {{"samples", 5}, {"std", "no"}}}}, "/options/trajectory/std"},
      {nullptr, {{"trajectory", {{"samples", 5}, {"hz", 5}}}}, "/options/trajectory/hz"},
      {nullptr, {{"trajectory", {{"samples", 5}}}, {"trajectory_samples", 5}}, "/options/trajectory_samples"},
  };
  for (const auto& c : cases) {
    const json body = request(c.include, c.options);
    const Response r = answer(body);
    EXPECT_EQ(r.status, 422) << body.dump();
    const auto where = pointers(r);
    EXPECT_NE(std::find(where.begin(), where.end(), c.pointer), where.end())
        << body["options"].dump() << " " << c.include.dump() << " -> " << r.body;
    // The schema the HTTP route checks first refuses the same bodies, but for what it cannot
    // express: trajectory_samples beside trajectory, and the product of duration and rate.
    if (c.pointer != "/options/trajectory_samples" && c.pointer != "/options/trajectory") {
      EXPECT_FALSE(validate_against_schema("sequence_request.json", body)) << body.dump();
    }
  }
}

TEST(AnswerParts, TheMoveTakesTheSameIncludeAndTrajectoryOptions) {
  Request r;
  r.body = json{{"board", "X........"},
                {"seed", 1},
                {"include", {"terminals", "weights"}},
                {"options", {{"report_elapsed", false}}}}
               .dump();
  const Context ctx{&catalog()};
  const Response lean = handle_tictactoe_move(r, ctx);
  ASSERT_EQ(lean.status, 200) << lean.body;
  const json move = json::parse(lean.body);
  const json& seq = move["sequence"]["sequences"][0];
  EXPECT_EQ(parts_held(seq), (std::vector<std::string>{"terminals", "weights"}));
  EXPECT_EQ(seq["steps"].size(), 5u);
  EXPECT_EQ(seq["steps"][0]["weights"]["mean"].size(), 60u);
  EXPECT_TRUE(validate_against_schema("tictactoe_move.json", move));
  json full_body = json::parse(r.body);
  full_body.erase("include");
  r.body = full_body.dump();
  const Response full = handle_tictactoe_move(r, ctx);
  EXPECT_GT(full.body.size(), 5 * lean.body.size()) << "a lean move is a fraction of the full one";
  EXPECT_EQ(json::parse(full.body)["sequence"]["sequences"][0]["terminals"], seq["terminals"]);

  r.body = json{{"board", "X........"}, {"include", {"weights", "everything"}}}.dump();
  const Response bad = handle_tictactoe_move(r, ctx);
  EXPECT_EQ(bad.status, 422);
  EXPECT_EQ(pointers(bad), std::vector<std::string>{"/include/1"});
  r.body = json{{"board", "X........"}, {"options", {{"trajectory", {{"phases", {2}}}}}}}.dump();
  const Response bad_phase = handle_tictactoe_move(r, ctx);
  EXPECT_EQ(bad_phase.status, 422);
  EXPECT_EQ(pointers(bad_phase), std::vector<std::string>{"/options/trajectory/phases/0"});
}

}  // namespace
}  // namespace mpseq::api
