// api::json_text against nlohmann's own dump(): the same text, without recursion.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "api/json_text.hpp"
#include "engine/core/random.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

std::string reference(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

json random_value(Random& rng, int depth) {
  const double u = rng.uniform();
  if (depth <= 0 || u < 0.35) {
    switch (static_cast<int>(rng.uniform() * 6)) {
      case 0:
        return nullptr;
      case 1:
        return rng.uniform() < 0.5;
      case 2:
        return static_cast<std::int64_t>(rng.uniform() * 2e6) - 1000000;
      case 3:
        return rng.normal() * 1e3;
      case 4:
        return std::string("a\"b\\c\n\x01 \xc3\xa9");
      default:
        return std::string("x") + std::to_string(static_cast<int>(rng.uniform() * 100));
    }
  }
  json out = u < 0.7 ? json::array() : json::object();
  const int n = static_cast<int>(rng.uniform() * 4);
  for (int i = 0; i < n; ++i) {
    if (out.is_array())
      out.push_back(random_value(rng, depth - 1));
    else
      out["k" + std::to_string(static_cast<int>(rng.uniform() * 10)) + "\t\"q\""] =
          random_value(rng, depth - 1);
  }
  return out;
}

TEST(JsonText, MatchesDumpOnRandomValues) {
  Random rng(7);
  for (int i = 0; i < 500; ++i) {
    const json v = random_value(rng, 6);
    EXPECT_EQ(json_text(v), reference(v)) << reference(v);
  }
  for (const json& v : {json(nullptr), json::array(), json::object(), json(1.5), json("s"),
                       json::parse(R"({"a":[],"b":{},"c":[{}],"d":-0.0,"e":1e300})")})
    EXPECT_EQ(json_text(v), reference(v));
}

TEST(JsonText, InvalidUtf8IsReplacedAsDumpDoes) {
  const json v = {{"bad\xff", std::string("\xc3\x28 tail")}};
  EXPECT_EQ(json_text(v), reference(v));
  EXPECT_NE(json_text(v).find("\xef\xbf\xbd"), std::string::npos);
}

TEST(JsonText, AHundredThousandLevelsNeedNoStack) {
  json deep = json::array();
  for (int i = 0; i < 100000; ++i) deep = json::array({std::move(deep), i});
  const std::string text = json_text(deep);
  std::size_t expected = 2;  // "[]" innermost, then "[" inner "," i "]" per level
  for (int i = 0; i < 100000; ++i) expected += 3 + std::to_string(i).size();
  EXPECT_EQ(text.size(), expected);
  EXPECT_EQ(text.substr(0, 3), "[[[");
  EXPECT_EQ(text.substr(text.size() - 7), ",99999]");
}

}  // namespace
}  // namespace mpseq::api
