// The request screen: every transport rule it holds on the head, each refused with its status and
// the header at fault, and the heads it lets through.
#include "server/http/request_screen.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/server/http_fixtures.hpp"

namespace mpseq::server {
namespace {

using mpseq::testing::http_request;

constexpr std::size_t kLimit = 1000;

// The status and the place of the refusal, or "ok".
std::string verdict(const HttpRequest& head) {
  const auto r = screen_head(head, kLimit);
  return r ? std::to_string(r->status) + " " + r->where : "ok";
}

HttpRequest post(const mpseq::testing::HeaderList& headers) {
  return http_request("POST", "/v1/sequences", headers);
}

TEST(RequestScreen, OrdinaryRequestsPass) {
  EXPECT_EQ(verdict(http_request("GET", "/v1/grammars")), "ok");
  EXPECT_EQ(verdict(http_request("DELETE", "/v1/grammars/x", {{"Content-Length", "0"}})), "ok");
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}, {"Content-Type", "application/json"}})), "ok");
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}, {"Content-Type", "text/plain; charset=utf-8"}})), "ok");
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}, {"Content-Type", "Application/JSON; charset=\"UTF-8\""}})),
            "ok");
  EXPECT_EQ(verdict(post({{"Content-Length", "0"}})), "ok");  // an empty body needs no type
  EXPECT_EQ(verdict(post({{"Content-Length", std::to_string(kLimit)}, {"Content-Type", "application/json"}})),
            "ok");  // the limit itself is allowed
  EXPECT_EQ(verdict(http_request("GET", "/", {{"User-Agent", "a\tb"}})), "ok");  // a tab is no control
}

TEST(RequestScreen, PathsOverOneKibibyteAre414) {
  EXPECT_EQ(verdict(http_request("GET", "/" + std::string(1023, 'a'))), "ok");
  EXPECT_EQ(verdict(http_request("GET", "/" + std::string(1024, 'a'))), "414 /path");
}

TEST(RequestScreen, ControlCharactersInHeadersAre400AtTheirHeader) {
  EXPECT_EQ(verdict(http_request("GET", "/", {{"X-Request-Id", "a\r\nSet-Cookie: x"}})),
            "400 /headers/x-request-id");
  EXPECT_EQ(verdict(http_request("GET", "/", {{"Accept", std::string("a\0b", 3)}})), "400 /headers/accept");
  EXPECT_EQ(verdict(http_request("GET", "/", {{"Accept", "a\x7f"}})), "400 /headers/accept");
}

TEST(RequestScreen, ClientSentConnectionAddressesAreRefused) {
  for (const char* name : {"remote_addr", "remote_port", "local_addr", "local_port"}) {
    EXPECT_EQ(verdict(http_request("GET", "/", {{name, "10.0.0.1"}})), std::string("400 /headers/") + name);
  }
}

TEST(RequestScreen, ChunkedBodiesAre411) {
  EXPECT_EQ(verdict(post({{"Transfer-Encoding", "chunked"}})), "411 /headers/transfer-encoding");
  // With a Content-Length as well: the smuggling pair is refused just the same.
  EXPECT_EQ(verdict(post({{"Transfer-Encoding", "chunked"}, {"Content-Length", "2"}})),
            "411 /headers/transfer-encoding");
}

TEST(RequestScreen, ContentLengthMustBeOneNumberWithinTheLimit) {
  EXPECT_EQ(verdict(post({})), "411 /headers/content-length");
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}, {"Content-Length", "2"}})), "400 /headers/content-length");
  for (const char* bad : {"", "12a", "-1", "+2", " 2", "0x10", "99999999999999999999"})
    EXPECT_EQ(verdict(post({{"Content-Length", bad}, {"Content-Type", "application/json"}})),
              "400 /headers/content-length")
        << "'" << bad << "'";
  EXPECT_EQ(
      verdict(post({{"Content-Length", std::to_string(kLimit + 1)}, {"Content-Type", "application/json"}})),
      "413 /headers/content-length");
  const auto r = screen_head(post({{"Content-Length", "5000"}}), kLimit);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->title, "Content Too Large");
  EXPECT_NE(r->detail.find("5000"), std::string::npos) << r->detail;
}

TEST(RequestScreen, MethodsWithoutABodyMayNotSendOne) {
  EXPECT_EQ(verdict(http_request("GET", "/v1/grammars", {{"Content-Length", "3"}})),
            "400 /headers/content-length");
  EXPECT_EQ(verdict(http_request("DELETE", "/v1/grammars/x", {{"Content-Length", "3"}})),
            "400 /headers/content-length");
}

TEST(RequestScreen, CompressedBodiesAre415) {
  EXPECT_EQ(
      verdict(post(
          {{"Content-Length", "2"}, {"Content-Type", "application/json"}, {"Content-Encoding", "gzip"}})),
      "415 /headers/content-encoding");
}

TEST(RequestScreen, OnlyJsonAndPlainTextInUtf8AreTaken) {
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}})), "415 /headers/content-type");
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}, {"Content-Type", "text/html"}})),
            "415 /headers/content-type");
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}, {"Content-Type", "application/x-www-form-urlencoded"}})),
            "415 /headers/content-type");
  EXPECT_EQ(verdict(post({{"Content-Length", "2"}, {"Content-Type", "application/json; charset=latin1"}})),
            "415 /headers/content-type");
  EXPECT_EQ(
      verdict(post(
          {{"Content-Length", "2"}, {"Content-Type", "application/json"}, {"Content-Type", "text/plain"}})),
      "400 /headers/content-type");
}

TEST(RequestScreen, DeclaredLengthReadsTheHeader) {
  EXPECT_EQ(declared_length(post({{"Content-Length", "42"}})), 42u);
  EXPECT_EQ(declared_length(post({})), 0u);
  EXPECT_EQ(declared_length(post({{"Content-Length", "4x"}})), 0u);
}

}  // namespace
}  // namespace mpseq::server
