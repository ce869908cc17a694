// parse_json_body: the nesting limit, the located syntax errors and the values it builds, as the
// callback parser it replaced (issue 21) answered them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "api/json_body.hpp"
#include "engine/core/random.hpp"

namespace mpseq::api {
namespace {

using nlohmann::json;

std::string nested_arrays(int depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

std::string nested_objects(int depth) {
  std::string s;
  for (int i = 0; i < depth; ++i) s += "{\"a\":";
  return s + "1" + std::string(depth, '}');
}

void expect_malformed(std::string_view body, const std::string& message) {
  const auto j = parse_json_body(body);
  ASSERT_FALSE(j) << body;
  EXPECT_EQ(j.error().code, ErrorCode::malformed) << body;
  EXPECT_EQ(j.error().message, message) << body;
  ASSERT_EQ(j.error().problems.size(), 1u);
  EXPECT_EQ(j.error().problems[0].where, "");
  EXPECT_EQ(j.error().problems[0].message, message);
}

void expect_too_deep(std::string_view body) {
  const auto j = parse_json_body(body);
  ASSERT_FALSE(j) << body.substr(0, 80);
  EXPECT_EQ(j.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(j.error().message, "JSON nested deeper than 64 levels");
  ASSERT_EQ(j.error().problems.size(), 1u);
  EXPECT_EQ(j.error().problems[0].message, "nesting too deep");
}

// The reader before issue 21, the reference: json::parse with a callback that refuses a container
// opened inside 64 others (quadratic in the members of one container, fine for small texts). One
// difference, on purpose: it answered a number beyond a double found after the 65th level as
// malformed (its catch of that exception forgot the depth); the SAX reader stops at that level, so
// the depth is the answer, as it is for a syntax error found there.
std::string reference_answer(std::string_view body) {
  bool too_deep = false;
  auto guard = [&](int d, json::parse_event_t event, json&) {
    if (event == json::parse_event_t::object_start || event == json::parse_event_t::array_start)
      too_deep = too_deep || d >= limits::kMaxJsonDepth;
    return !too_deep;
  };
  try {
    const json j = json::parse(body.begin(), body.end(), guard, /*allow_exceptions=*/true);
    return too_deep ? "too deep" : "ok " + j.dump();
  } catch (const json::parse_error& e) {
    if (too_deep) return "too deep";
    return "malformed JSON at byte " + std::to_string(e.byte) + ": " +
           (e.id == 101 ? "syntax error" : "parse error");
  } catch (const json::exception& e) {
    if (too_deep) return "too deep";
    return std::string("malformed JSON: ") + e.what();
  }
}

std::string answer(std::string_view body) {
  const auto j = parse_json_body(body);
  if (j) return "ok " + j->dump();
  if (j.error().code == ErrorCode::limit_exceeded) return "too deep";
  EXPECT_EQ(j.error().code, ErrorCode::malformed);
  return j.error().message;
}

// Texts near the limits: values up to 70 levels deep (half of them 58 or more), then up to two
// edits (a byte removed, inserted or replaced, or the text cut short).
std::string random_text(Random& rng) {
  const int depth = static_cast<int>(rng.below(2) ? 58 + rng.below(13) : rng.below(71));
  std::string s, closing;
  for (int i = 0; i < depth; ++i) {
    const bool array = rng.below(2) == 0;
    s += array ? "[1, " : "{\"k\": ";
    closing.insert(closing.begin(), array ? ']' : '}');
  }
  static const char* const kLeaves[] = {"0", "-1.5e3", "\"s\\u00e9\"", "true", "null", "[]", "{}", "1e400"};
  s += kLeaves[rng.below(std::size(kLeaves))] + closing;
  static const char kBytes[] = "[]{},:\" 0-e.x\\";
  const int edits = static_cast<int>(rng.below(3));
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng.below(s.size());
    const char byte = kBytes[rng.below(sizeof kBytes - 1)];
    switch (rng.below(4)) {
      case 0:
        s.erase(at, 1);
        break;
      case 1:
        s.insert(at, 1, byte);
        break;
      case 2:
        s[at] = byte;
        break;
      default:
        s.resize(at);
        break;
    }
  }
  return s;
}

TEST(JsonBody, AnswersAsTheCallbackParserDidOnRandomTexts) {
  Random rng(21);
  int ok = 0, deep = 0, malformed = 0;
  for (int i = 0; i < 3000; ++i) {
    const std::string text = random_text(rng);
    const std::string expected = reference_answer(text);
    EXPECT_EQ(answer(text), expected) << text;
    (expected.starts_with("ok") ? ok : expected == "too deep" ? deep : malformed)++;
  }
  // Each kind of answer is exercised.
  EXPECT_GT(ok, 300);
  EXPECT_GT(deep, 300);
  EXPECT_GT(malformed, 300);
}

TEST(JsonBody, BuildsTheSameValueAsNlohmann) {
  const std::string text =
      R"({"name": "g", "rules": [{"lhs": "S", "rhs": ["a", "b"], "p": 0.5}, {"lhs": "S", "rhs": ["c"], "p": 5e-1}],)"
      R"( "n": [0, -1, 18446744073709551615, -9223372036854775808, 1.5, 1e300, -0.0], "t": true, "f": false,)"
      R"( "z": null, "s": "\u00e9\ud83d\ude00\n", "e": {}, "a": [], "deep": [[[{"x": [{}]}]]]})";
  const auto j = parse_json_body(text);
  ASSERT_TRUE(j) << j.error().message;
  EXPECT_EQ(*j, json::parse(text));
  EXPECT_TRUE((*j)["n"][2].is_number_unsigned());
  EXPECT_TRUE((*j)["n"][3].is_number_integer());
  EXPECT_TRUE((*j)["n"][4].is_number_float());
  EXPECT_TRUE(std::signbit((*j)["n"][6].get<double>()));
}

TEST(JsonBody, ScalarsAtTheTop) {
  EXPECT_EQ(*parse_json_body("3"), json(3));
  EXPECT_EQ(*parse_json_body(" \"x\" "), json("x"));
  EXPECT_EQ(*parse_json_body("null"), json(nullptr));
  EXPECT_EQ(*parse_json_body("[]"), json::array());
}

TEST(JsonBody, ARepeatedKeyKeepsTheLastValue) {
  const auto j = parse_json_body(R"({"a": 1, "b": {"c": 2}, "a": [3], "b": 4})");
  ASSERT_TRUE(j);
  EXPECT_EQ(*j, json::parse(R"({"a": [3], "b": 4})"));
}

TEST(JsonBody, SixtyFourLevelsAreReadAndTheSixtyFifthIsRefused) {
  EXPECT_TRUE(parse_json_body(nested_arrays(64)));
  EXPECT_TRUE(parse_json_body(nested_objects(64)));
  expect_too_deep(nested_arrays(65));
  expect_too_deep(nested_objects(65));
  expect_too_deep("[" + nested_objects(64) + "]");
  // Refused at the sixty-fifth level, whatever follows it (the rest is not read).
  expect_too_deep(std::string(65, '[') + "x");
  expect_too_deep(std::string(100000, '['));
}

TEST(JsonBody, ASyntaxErrorBeforeTheDepthLimitIsReportedAtItsByte) {
  expect_malformed(std::string(10, '[') + "x" + std::string(100, '['),
                   "malformed JSON at byte 11: syntax error");
}

TEST(JsonBody, SyntaxErrorsCarryTheirByteOffset) {
  expect_malformed(R"({"rules": [)", "malformed JSON at byte 12: syntax error");
  expect_malformed(R"({"a": 1} x)", "malformed JSON at byte 10: syntax error");
  expect_malformed(R"({"a": 1,})", "malformed JSON at byte 9: syntax error");
  expect_malformed(R"({"a": NaN})", "malformed JSON at byte 7: syntax error");
  expect_malformed("{\"a\": \"\xff\"}", "malformed JSON at byte 8: syntax error");
  expect_malformed(R"({"a": "\ud800"})", "malformed JSON at byte 14: syntax error");
  expect_malformed("", "malformed JSON at byte 1: syntax error");
}

TEST(JsonBody, ANumberBeyondADoubleIsMalformed) {
  expect_malformed(R"({"a":1e400})",
                   "malformed JSON: [json.exception.out_of_range.406] number overflow parsing '1e400'");
  expect_malformed(R"({"a":-1e400})",
                   "malformed JSON: [json.exception.out_of_range.406] number overflow parsing '-1e400'");
}

TEST(JsonBody, TheSizeLimitComesFirst) {
  const std::string body(limits::kMaxBodyBytes + 1, '[');
  const auto j = parse_json_body(body);
  ASSERT_FALSE(j);
  EXPECT_EQ(j.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(j.error().problems.at(0).message, "body too large");
  // Without it, the same text is refused for its depth.
  const auto unbounded = parse_json_depth_limited(body);
  ASSERT_FALSE(unbounded);
  EXPECT_EQ(unbounded.error().message, "JSON nested deeper than 64 levels");
}

}  // namespace
}  // namespace mpseq::api
