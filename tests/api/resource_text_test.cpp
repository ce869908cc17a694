// resource_text: the bytes resource_json(resource).dump() gives, without parsing the canonical text.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/resource_handlers.hpp"

namespace mpseq::api {
namespace {

std::string read(const std::string& relative) {
  std::ifstream in(std::string(MPSEQ_SOURCE_DIR) + "/" + relative, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

StoredResource upload(ResourceKind kind, std::string body, std::string content_type) {
  Request request;
  request.body = std::move(body);
  request.content_type = std::move(content_type);
  auto record = prepare_resource(kind, request);
  EXPECT_TRUE(record) << record.error().message;
  return record ? std::move(*record) : StoredResource{};
}

TEST(ResourceText, TheSameBytesAsTheParsedAndDumpedResource) {
  const StoredResource resources[] = {
      upload(ResourceKind::grammar, read("examples/tictactoe/grammar.txt"), "text/plain"),
      upload(ResourceKind::grammar, read("examples/anbncn/anbncn.txt"), "text/plain"),  // "attributes" < "id"
      upload(ResourceKind::grammar, read("examples/grammars/nltk_toy.pcfg"), "text/plain"),
      upload(ResourceKind::grammar, R"({"name": "q", "rules": [{"lhs": "S", "rhs": ["a", "b"], "p": 1}]})",
             "application/json"),
      upload(ResourceKind::library, read("examples/tictactoe/library.json"), "application/json"),
  };
  for (const auto& r : resources) {
    ASSERT_FALSE(r.canonical.empty());
    EXPECT_EQ(resource_text(r), resource_json(r).dump()) << r.canonical.substr(0, 200);
  }
}

TEST(ResourceText, AnyObjectTheCanonicalTextMightBe) {
  StoredResource r;
  r.id = "abc";
  for (const char* canonical :
       {"{}", R"({"a":1})", R"({"z":[1,{"id":2}],"a":"}"})", R"({"a":{"b":"\"}"},"j":[]})",
        R"({"i":1,"ie":2,"z":3})", R"({"id":"old","z":1})", R"({"\u0069d":1})"}) {
    r.canonical = nlohmann::json::parse(canonical).dump();
    EXPECT_EQ(resource_text(r), resource_json(r).dump()) << canonical;
  }
}

}  // namespace
}  // namespace mpseq::api
