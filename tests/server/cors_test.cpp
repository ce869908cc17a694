// CORS: off without configured origins; an allowed origin gets the Access-Control-* headers (its
// own origin echoed, with Vary), any other origin nothing, and its preflight a 403 problem.
#include "server/http/cors.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/server/http_fixtures.hpp"

namespace mpseq::server {
namespace {

using mpseq::testing::header_of;
using mpseq::testing::http_request;

const std::vector<std::string> kMethods = {"GET", "POST"};

HttpRequest preflight_from(const std::string& origin) {
  return http_request("OPTIONS", "/v1/grammars",
                      {{"Origin", origin}, {"Access-Control-Request-Method", "POST"}});
}

HttpResponse decorated(const CorsPolicy& cors, const mpseq::testing::HeaderList& headers) {
  HttpResponse r;
  cors.decorate(http_request("GET", "/v1/grammars", headers), r);
  return r;
}

TEST(Cors, OffWithoutOriginsAddsNothingAndRefusesPreflights) {
  const CorsPolicy cors({});
  EXPECT_FALSE(cors.enabled());
  EXPECT_TRUE(decorated(cors, {{"Origin", "https://app.example"}}).headers.empty());
  const auto r = cors.preflight(preflight_from("https://app.example"), kMethods, "rid-1");
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(r.content_type, "application/problem+json");
  EXPECT_NE(r.body.find("https://app.example"), std::string::npos) << r.body;
}

TEST(Cors, AnAllowedOriginIsEchoedWithVary) {
  const CorsPolicy cors({"https://app.example"});
  EXPECT_TRUE(cors.allows("https://app.example"));
  EXPECT_FALSE(cors.allows("https://app.example.evil"));
  const auto r = decorated(cors, {{"Origin", "https://app.example"}});
  EXPECT_EQ(header_of(r, "Access-Control-Allow-Origin"), "https://app.example");
  EXPECT_EQ(header_of(r, "Vary"), "Origin");
  const auto exposed = header_of(r, "Access-Control-Expose-Headers");
  ASSERT_TRUE(exposed);
  for (const char* h : {"Location", "ETag", "Retry-After", "X-Request-Id"})
    EXPECT_NE(exposed->find(h), std::string::npos) << h;
}

TEST(Cors, OtherOriginsAndRequestsWithoutOriginGetNothing) {
  const CorsPolicy cors({"https://app.example"});
  EXPECT_TRUE(decorated(cors, {{"Origin", "https://other.example"}}).headers.empty());
  EXPECT_TRUE(decorated(cors, {}).headers.empty());
  const auto r = cors.preflight(preflight_from("https://other.example"), kMethods, "rid-2");
  EXPECT_EQ(r.status, 403);
  EXPECT_FALSE(header_of(r, "Access-Control-Allow-Origin"));
}

TEST(Cors, APreflightFromAnAllowedOriginNamesMethodsHeadersAndMaxAge) {
  const CorsPolicy cors({"https://app.example"});
  const auto r = cors.preflight(preflight_from("https://app.example"), kMethods, "rid-3");
  EXPECT_EQ(r.status, 204);
  EXPECT_TRUE(r.body.empty());
  EXPECT_EQ(header_of(r, "Allow"), "OPTIONS, GET, HEAD, POST");  // GET brings HEAD
  EXPECT_EQ(header_of(r, "Access-Control-Allow-Methods"), "OPTIONS, GET, HEAD, POST");
  EXPECT_EQ(header_of(r, "Access-Control-Allow-Origin"), "https://app.example");
  EXPECT_EQ(header_of(r, "Access-Control-Max-Age"), "600");
  const auto headers = header_of(r, "Access-Control-Allow-Headers");
  ASSERT_TRUE(headers);
  for (const char* h : {"Authorization", "Content-Type", "If-None-Match"})
    EXPECT_NE(headers->find(h), std::string::npos) << h;
}

TEST(Cors, APlainOptionsRequestAnswersAllowOnly) {
  // No Origin, or an Origin without Access-Control-Request-Method: not a preflight, just OPTIONS.
  for (const CorsPolicy& cors : {CorsPolicy({}), CorsPolicy({"https://app.example"})}) {
    auto r = cors.preflight(http_request("OPTIONS", "/v1/grammars"), {"DELETE"}, "rid-4");
    EXPECT_EQ(r.status, 204);
    EXPECT_EQ(header_of(r, "Allow"), "OPTIONS, DELETE");
    EXPECT_FALSE(header_of(r, "Access-Control-Allow-Methods"));
  }
}

TEST(Cors, AWildcardAllowsEveryOriginAndStillEchoesIt) {
  const CorsPolicy cors({"*"});
  const auto r = decorated(cors, {{"Origin", "https://anywhere.example"}});
  EXPECT_EQ(header_of(r, "Access-Control-Allow-Origin"), "https://anywhere.example");
  EXPECT_EQ(cors.preflight(preflight_from("https://anywhere.example"), kMethods, "rid-5").status, 204);
}

}  // namespace
}  // namespace mpseq::server
