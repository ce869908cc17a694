// Library JSON: round trip, canonical form, and every bad input located by its JSON pointer.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/library_json.hpp"
#include "api/resource_handlers.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "engine/primitives/promp.hpp"
#include "tests/support/primitives/reaching_demonstrations.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

json small_library() {
  // n = 2 per dimension, 2 dimensions: 4 weights.
  return json{
      {"name", "demo"},
      {"dims", {"x", "y"}},
      {"primitives",
       {{"reach",
         {{"type", "promp"},
          {"basis", {{"n", 2}, {"overlap", 0.5}}},
          {"mean", {0.0, 1.0, 2.0, 3.0}},
          {"cov", {{1.0, 0.5, 0.0, 0.0}, {0.5, 1.0, 0.0, 0.0}, {0.0, 0.0, 2.0, 0.1}, {0.0, 0.0, 0.1, 2.0}}},
          {"noise", 1e-4}}}}}};
}

// The pointers of every problem the library has.
std::vector<std::string> pointers_of(const json& j) {
  auto lib = library_from_json(j);
  std::vector<std::string> out;
  if (lib) return out;
  for (const auto& p : lib.error().problems) out.push_back(p.where);
  return out;
}

bool has_pointer(const json& j, const std::string& pointer) {
  for (const auto& p : pointers_of(j))
    if (p == pointer) return true;
  return false;
}

TEST(LibraryJson, LoadsAndRoundTripsCanonically) {
  auto lib = library_from_json(small_library());
  ASSERT_TRUE(lib.has_value()) << lib.error().message;
  EXPECT_EQ((*lib)->dims, (std::vector<std::string>{"x", "y"}));
  const auto reach = (*lib)->find("reach");
  ASSERT_NE(reach, nullptr);
  EXPECT_EQ(reach->type(), "promp");
  EXPECT_EQ(reach->dims(), 2);
  const json out = library_to_json(**lib);
  EXPECT_EQ(out, small_library());
  auto again = library_from_json(out);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(library_to_json(**again).dump(), out.dump());
}

TEST(LibraryJson, NoisePerDimensionStaysAnArray) {
  json j = small_library();
  j["primitives"]["reach"]["noise"] = {1e-4, 2e-4};
  auto lib = library_from_json(j);
  ASSERT_TRUE(lib.has_value());
  EXPECT_EQ(library_to_json(**lib)["primitives"]["reach"]["noise"], json({1e-4, 2e-4}));
}

TEST(LibraryJson, EveryBadFieldIsNamed) {
  const std::string p = "/primitives/reach";
  {
    json j = small_library();
    j["primitives"]["reach"]["mean"][2] = "x";
    EXPECT_TRUE(has_pointer(j, p + "/mean/2"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["mean"].erase(3);
    EXPECT_TRUE(has_pointer(j, p + "/mean"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["cov"][1].erase(0);
    EXPECT_TRUE(has_pointer(j, p + "/cov/1"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["cov"][0][1] = 0.7;  // asymmetric
    EXPECT_TRUE(has_pointer(j, p + "/cov/1/0"));
  }
  {
    json j = small_library();
    // Symmetric with a positive diagonal but indefinite: only a factorisation finds it.
    j["primitives"]["reach"]["cov"][0][1] = 2.0;
    j["primitives"]["reach"]["cov"][1][0] = 2.0;
    EXPECT_TRUE(has_pointer(j, p + "/cov"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["noise"] = -1.0;
    EXPECT_TRUE(has_pointer(j, p + "/noise"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["noise"] = {1e-4, -1.0};
    EXPECT_TRUE(has_pointer(j, p + "/noise/1"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["basis"]["n"] = 0;
    EXPECT_TRUE(has_pointer(j, p + "/basis/n"));
    j["primitives"]["reach"]["basis"]["n"] = 1000000;
    EXPECT_TRUE(has_pointer(j, p + "/basis/n"));
    j["primitives"]["reach"]["basis"]["n"] = 2.5;
    EXPECT_TRUE(has_pointer(j, p + "/basis/n"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["basis"]["overlap"] = 1.0;
    EXPECT_TRUE(has_pointer(j, p + "/basis/overlap"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["type"] = "spline";
    EXPECT_TRUE(has_pointer(j, p + "/type"));
  }
  {
    json j = small_library();
    j["dims"] = {"x", "x"};
    EXPECT_TRUE(has_pointer(j, "/dims/1"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["dims"] = {"x", "q"};
    EXPECT_TRUE(has_pointer(j, p + "/dims/1"));
  }
  {
    json j = small_library();
    j["primitives"]["reach"]["mean"][0] = std::nan("");  // only possible in a json built in code
    EXPECT_TRUE(has_pointer(j, p + "/mean/0"));
  }
  EXPECT_TRUE(has_pointer(json::array(), ""));
  EXPECT_TRUE(has_pointer(json{{"dims", {"x"}}}, "/primitives"));
}

// The factorisation runs once (ProMP::create's), unless another problem keeps create from running;
// the answer is the same either way: the message and its place among the others.
TEST(LibraryJson, AnIndefiniteCovarianceIsNamedAloneOrAmongOthers) {
  const std::string p = "/primitives/reach";
  json j = small_library();
  j["primitives"]["reach"]["cov"][0][1] = 2.0;
  j["primitives"]["reach"]["cov"][1][0] = 2.0;
  auto alone = library_from_json(j);
  ASSERT_FALSE(alone);
  ASSERT_EQ(alone.error().problems.size(), 1u);
  EXPECT_EQ(alone.error().problems[0].where, p + "/cov");
  EXPECT_EQ(alone.error().problems[0].message.rfind("covariance not positive semi-definite", 0), 0u)
      << alone.error().problems[0].message;

  j["primitives"]["reach"]["mean"][0] = "x";
  j["primitives"]["reach"]["noise"] = -1.0;
  auto among = library_from_json(j);
  ASSERT_FALSE(among);
  ASSERT_EQ(among.error().problems.size(), 3u);
  EXPECT_EQ(among.error().problems[0].where, p + "/mean/0");
  EXPECT_EQ(among.error().problems[1].where, p + "/cov");
  EXPECT_EQ(among.error().problems[1].message, alone.error().problems[0].message);
  EXPECT_EQ(among.error().problems[2].where, p + "/noise");
}

TEST(LibraryJson, TooManyWeightsIsRefusedBeforeReadingTheMatrix) {
  json j = small_library();
  j["dims"] = json::array();
  for (int i = 0; i < 20; ++i) j["dims"].push_back("d" + std::to_string(i));
  j["primitives"]["reach"]["basis"]["n"] = 200;  // 4000 weights > 2000
  EXPECT_TRUE(has_pointer(j, "/primitives/reach/basis/n"));
}

TEST(PointJson, ReadsGivenDimensionsInLibraryOrder) {
  const std::vector<std::string> dims{"x", "y", "z"};
  auto p = point_from_json(json{{"z", 3.0}, {"x", 1.0}}, dims, "/points/0/point");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->dims, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(p->values[0], 1.0);
  EXPECT_DOUBLE_EQ(p->values[1], 3.0);
  auto unknown = point_from_json(json{{"q", 1.0}}, dims, "/p");
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().problems.at(0).where, "/p/q");
  auto text = point_from_json(json{{"x", "1"}}, dims, "/p");
  ASSERT_FALSE(text.has_value());
  EXPECT_EQ(text.error().problems.at(0).where, "/p/x");
  auto nan = point_from_json(json{{"y", std::nan("")}}, dims, "/p");
  ASSERT_FALSE(nan.has_value());
  EXPECT_EQ(nan.error().problems.at(0).where, "/p/y");
  EXPECT_FALSE(point_from_json(json::array(), dims, "/p").has_value());
}

TEST(PointJson, TrajectoryAndPointShapes) {
  const std::vector<std::string> dims{"x", "y"};
  EXPECT_EQ(point_to_json(Eigen::Vector2d(1.0, 2.0), dims), json({{"x", 1.0}, {"y", 2.0}}));
  primitives::Trajectory t;
  t.phase = {0.0, 1.0};
  t.mean = Eigen::MatrixXd{{1, 2}, {3, 4}};
  t.std = Eigen::MatrixXd{{0.1, 0.2}, {0.3, 0.4}};
  const json j = trajectory_to_json(t, dims);
  EXPECT_EQ(j["phase"], json({0.0, 1.0}));
  EXPECT_EQ(j["mean"]["x"], json({1.0, 3.0}));
  EXPECT_EQ(j["std"]["y"], json({0.2, 0.4}));
}

// A DMP in the library JSON: an exact round trip, and each bad field named by its pointer.
TEST(DMP, RoundTripsThroughLibraryJson) {
  const auto dmp = testing::learned_dmp();
  const nlohmann::json form = primitive_to_json(*dmp);
  EXPECT_EQ(form["type"], "dmp");
  auto back = primitive_from_json(form, {"x", "y"}, "/primitives/reach");
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(primitive_to_json(**back), form);
  EXPECT_LT(((*back)->state(0.3).mean - dmp->state(0.3).mean).cwiseAbs().maxCoeff(), 1e-12);
  // Bad fields are named.
  nlohmann::json bad = form;
  bad["goal"]["cov"][0][0] = -1.0;
  auto e = primitive_from_json(bad, {"x", "y"}, "/primitives/reach");
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error().problems.at(0).where, "/primitives/reach/goal/cov");
  bad = form;
  bad["weights"].erase(0);
  e = primitive_from_json(bad, {"x", "y"}, "/primitives/reach");
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error().problems.at(0).where, "/primitives/reach/weights");
  bad = form;
  bad["gains"]["stiffness"] = 0.0;
  e = primitive_from_json(bad, {"x", "y"}, "/primitives/reach");
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(e.error().problems.at(0).where, "/primitives/reach/gains/stiffness");
}

// A library as loaded is prepared under its content id: the SHA-256 of its canonical text, the id
// the store keeps an upload of it under. The same content gives the same id however it is written
// (here the noise given per dimension, which the canonical form writes as one number); other
// content another.
TEST(LibraryJson, ALoadedLibraryCarriesTheStoresContentId) {
  auto lib = library_from_json(small_library());
  ASSERT_TRUE(lib.has_value()) << lib.error().message;
  EXPECT_EQ((*lib)->content_id, sha256_hex(library_to_json(**lib).dump()));
  EXPECT_EQ((*lib)->content_id, library_content_id(**lib));
  Request upload;
  upload.body = small_library().dump(2);
  auto record = prepare_resource(ResourceKind::library, upload);
  ASSERT_TRUE(record.has_value()) << record.error().message;
  EXPECT_EQ(record->id, (*lib)->content_id);
  EXPECT_EQ(record->library->content_id, record->id);

  json written_otherwise = small_library();
  written_otherwise["primitives"]["reach"]["noise"] = {1e-4, 1e-4};
  auto same = library_from_json(written_otherwise);
  ASSERT_TRUE(same.has_value()) << same.error().message;
  EXPECT_EQ((*same)->content_id, (*lib)->content_id);
  json other = small_library();
  other["primitives"]["reach"]["mean"][0] = 0.5;
  auto different = library_from_json(other);
  ASSERT_TRUE(different.has_value());
  EXPECT_NE((*different)->content_id, (*lib)->content_id);
}

// A library loaded again (a new object) is the same library to the adaptation cache: it meets
// the answers the first load left, and they are its own primitive's answers.
TEST(LibraryJson, AReloadedLibraryMeetsItsAdaptations) {
  primitives::AdaptationCache cache(1 << 20);
  primitives::Point p;
  p.dims = {0, 1};
  p.values = Eigen::Vector2d(0.5, 2.5);
  auto first = library_from_json(small_library());
  ASSERT_TRUE(first.has_value());
  auto conditioned = cache.condition((*first)->key("reach"), (*first)->find("reach"), p, 0.5);
  ASSERT_TRUE(conditioned.has_value());
  first = Error::invalid("dropped");
  auto reloaded = library_from_json(small_library());
  ASSERT_TRUE(reloaded.has_value());
  const auto before = cache.stats();
  auto again = cache.condition((*reloaded)->key("reach"), (*reloaded)->find("reach"), p, 0.5);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(cache.stats().hits, before.hits + 1);
  const auto direct = (*reloaded)->find("reach")->condition(p, 0.5);
  ASSERT_TRUE(direct.has_value());
  const auto* a = dynamic_cast<const primitives::ProMP*>(again->get());
  const auto* b = dynamic_cast<const primitives::ProMP*>(direct->get());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->mean(), b->mean());
  EXPECT_EQ(a->cov(), b->cov());
}

}  // namespace
}  // namespace mpseq::api
