// The service over a real loopback socket, in-process: unknown paths are 404 and wrong methods 405
// (with Allow), refusals are problem+json with a request id, bodies are screened and validated
// before a handler runs, readiness gates writes, the token guards them, and the web UI is served
// beside the API.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "support/server/in_process_server.hpp"

namespace mpseq::testing {
namespace {

using nlohmann::json;

// The problem+json of a response, checked to be one.
json problem_of(const httplib::Result& r, int status) {
  EXPECT_TRUE(r);
  if (!r) return {};
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json") << r->body;
  EXPECT_FALSE(r->get_header_value("X-Request-Id").empty());
  auto body = json::parse(r->body, nullptr, false);
  EXPECT_TRUE(body.is_object()) << r->body;
  if (body.is_object()) {
    EXPECT_EQ(body["status"], status);
  }
  return body;
}

TEST(ServiceRouting, AnUnknownPathIsA404Problem) {
  InProcessServer server;
  auto c = server.client();
  const auto body = problem_of(c.Get("/v1/nothing"), 404);
  EXPECT_NE(body["detail"].get<std::string>().find("/v1/nothing"), std::string::npos);
  problem_of(c.Get("/no-such-page.html"), 404);
}

TEST(ServiceRouting, AKnownPathUnderAnotherMethodIsA405WithAllow) {
  InProcessServer server;
  auto c = server.client();
  auto r = c.Delete("/healthz");
  problem_of(r, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "GET, HEAD");
  r = c.Put("/v1/sequences", "{}", "application/json");
  problem_of(r, 405);
  EXPECT_NE(r->get_header_value("Allow").find("POST"), std::string::npos);
}

TEST(ServiceRouting, TheRequestIdIsTheClientsWhenItSendsOne) {
  InProcessServer server;
  auto c = server.client();
  auto r = c.Get("/healthz", {{"X-Request-Id", "trace-42"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("X-Request-Id"), "trace-42");
  EXPECT_EQ(problem_of(c.Get("/v1/nothing", {{"X-Request-Id", "trace-43"}}), 404)["request_id"], "trace-43");
}

TEST(ServiceRouting, BadBodiesAreRefusedBeforeAnyHandlerRuns) {
  InProcessServer server;
  auto c = server.client();
  problem_of(c.Post("/v1/sequences", "{\"grammar\":", "application/json"), 400);
  const auto invalid = problem_of(c.Post("/v1/sequences", R"({"grammar": 5})", "application/json"), 422);
  ASSERT_TRUE(invalid["errors"].is_array());
  ASSERT_FALSE(invalid["errors"].empty());
  bool names_grammar = false;
  for (const auto& e : invalid["errors"])
    names_grammar |= e["pointer"].get<std::string>().starts_with("/grammar");
  EXPECT_TRUE(names_grammar) << invalid.dump();
  const auto html = c.Post("/v1/sequences", "<p>", "text/html");
  problem_of(html, 415);
  // A route that takes JSON only: the grammar route's text/plain is not the sequence route's.
  problem_of(c.Post("/v1/sequences", "grammar", "text/plain"), 415);
}

TEST(ServiceRouting, WhileStartingOnlyThePublicRoutesAnswer) {
  InProcessServer server;
  auto c = server.client();
  server.service().set_readiness(server::Readiness::starting);
  auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  problem_of(c.Get("/readyz"), 503);
  r = c.Post("/v1/grammars", "START -> a (1.00)\n", "text/plain");
  problem_of(r, 503);
  EXPECT_EQ(r->get_header_value("Retry-After"), "1");
  server.service().set_readiness(server::Readiness::ready);
  r = c.Get("/readyz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST(ServiceRouting, WhileDrainingWritesAreRefusedAndReadsAnswer) {
  InProcessServer server;
  auto c = server.client();
  server.service().set_readiness(server::Readiness::draining);
  auto r = c.Post("/v1/grammars", "START -> a (1.00)\n", "text/plain");
  problem_of(r, 503);
  EXPECT_EQ(r->get_header_value("Retry-After"), "5");
  r = c.Get("/v1/grammars");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  problem_of(c.Get("/readyz"), 503);
}

TEST(ServiceRouting, WithATokenWritesNeedItAndReadsDoNot) {
  InProcessServer server([](server::ServerConfig& config) { config.api_token = "s3cret"; });
  auto c = server.client();
  auto r = c.Post("/v1/grammars", "START -> a (1.00)\n", "text/plain");
  problem_of(r, 401);
  EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"mpseq\"");
  problem_of(c.Post("/v1/grammars", {{"Authorization", "Bearer wrong"}}, "START -> a (1.00)\n", "text/plain"),
             401);
  r = c.Post("/v1/grammars", {{"Authorization", "Bearer s3cret"}}, "START -> a (1.00)\n", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201) << r->body;
  r = c.Get("/v1/grammars");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST(ServiceRouting, AnUploadIsStoredAndFoundByItsLocation) {
  InProcessServer server;
  auto c = server.client();
  auto r = c.Post("/v1/grammars", "@name tiny\nSTART -> a (1.00)\n", "text/plain");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const auto location = r->get_header_value("Location");
  ASSERT_TRUE(location.starts_with("/v1/grammars/")) << location;
  EXPECT_EQ(server.store().count(api::ResourceKind::grammar), 1u);
  r = c.Post("/v1/grammars", "@name tiny\nSTART -> a (1.00)\n", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << "the same content again";
  for (const std::string& path : {location, std::string("/v1/grammars/tiny")}) {
    r = c.Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << path;
    EXPECT_EQ(json::parse(r->body)["name"], "tiny");
  }
}

TEST(ServiceRouting, TheWebUiIsServedBesideTheApi) {
  InProcessServer server;
  auto c = server.client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(r->body, source_file("server/web/index.html"));
  problem_of(c.Get("/v1/index.html"), 404);  // nothing under /v1/ is a file
}

}  // namespace
}  // namespace mpseq::testing
