// server::Router: templates split once when added, paths matched per request. Which route wins,
// which parameters come out, and which methods a path has under other methods.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "server/http/router.hpp"

namespace mpseq::server {
namespace {

// A handler that answers with the route's own pattern, so a test sees which route matched.
Route route(std::string method, std::string pattern) {
  const std::string answer = pattern;
  return Route{std::move(method), std::move(pattern), [answer](const HttpRequest&, const RouteMatch&) {
                 HttpResponse r;
                 r.body = answer;
                 return r;
               }};
}

class RouterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    router_.add(route("GET", "/healthz"));
    router_.add(route("GET", "/v1/libraries/{id}"));
    router_.add(route("POST", "/v1/libraries/learn"));  // literal: wins over {id} for POST
    router_.add(route("DELETE", "/v1/libraries/{id}"));
    router_.add(route("POST", "/v1/grammars/{id}/parse"));
    router_.add(route("GET", "/v1/schemas/{name}.json"));
    router_.add(route("GET", "/v1/{kind}/{id}/primitives/{name}"));
  }
  Router router_;
};

TEST_F(RouterTest, LiteralPathsMatchExactly) {
  auto m = router_.match("GET", "/healthz");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->route->pattern, "/healthz");
  EXPECT_TRUE(m->params.empty());
  EXPECT_FALSE(router_.match("GET", "/healthz/"));
  EXPECT_FALSE(router_.match("GET", "/health"));
  EXPECT_FALSE(router_.match("GET", "healthz"));  // not starting with '/'
  EXPECT_FALSE(router_.match("GET", ""));
  EXPECT_FALSE(router_.match("GET", "/"));
}

TEST_F(RouterTest, ParametersAreTheirSegments) {
  auto m = router_.match("POST", "/v1/grammars/abc123/parse");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->route->pattern, "/v1/grammars/{id}/parse");
  EXPECT_EQ(m->params, (std::map<std::string, std::string>{{"id", "abc123"}}));

  auto three = router_.match("GET", "/v1/libraries/lib/primitives/pick");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->params,
            (std::map<std::string, std::string>{{"kind", "libraries"}, {"id", "lib"}, {"name", "pick"}}));
  EXPECT_FALSE(router_.match("POST", "/v1/grammars//parse")) << "an empty segment is no parameter value";
}

TEST_F(RouterTest, SuffixedParameterKeepsItsStem) {
  auto m = router_.match("GET", "/v1/schemas/grammar.json");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->params.at("name"), "grammar");
  EXPECT_FALSE(router_.match("GET", "/v1/schemas/.json")) << "the stem must not be empty";
  EXPECT_FALSE(router_.match("GET", "/v1/schemas/grammar.yaml"));
}

TEST_F(RouterTest, LiteralRouteWinsOverTemplateWhateverTheOrder) {
  auto learn = router_.match("POST", "/v1/libraries/learn");
  ASSERT_TRUE(learn);
  EXPECT_EQ(learn->route->pattern, "/v1/libraries/learn");
  EXPECT_TRUE(learn->params.empty());
  // GET has only the template: "learn" is an id there.
  auto get = router_.match("GET", "/v1/libraries/learn");
  ASSERT_TRUE(get);
  EXPECT_EQ(get->route->pattern, "/v1/libraries/{id}");
  EXPECT_EQ(get->params.at("id"), "learn");

  Router reversed;  // the literal added after the template
  reversed.add(route("POST", "/v1/things/{id}"));
  reversed.add(route("POST", "/v1/things/special"));
  auto special = reversed.match("POST", "/v1/things/special");
  ASSERT_TRUE(special);
  EXPECT_EQ(special->route->pattern, "/v1/things/special");
}

TEST_F(RouterTest, HeadMatchesGet) {
  auto m = router_.match("HEAD", "/v1/libraries/x");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->route->method, "GET");
  EXPECT_FALSE(router_.match("HEAD", "/v1/grammars/x/parse"));
}

TEST_F(RouterTest, OtherMethodsOfAPathAreListedOnce) {
  std::vector<std::string> allowed;
  EXPECT_FALSE(router_.match("PUT", "/v1/libraries/x", &allowed));
  EXPECT_EQ(allowed, (std::vector<std::string>{"GET", "DELETE"}));

  allowed.clear();
  EXPECT_FALSE(router_.match("PUT", "/v1/libraries/learn", &allowed));
  EXPECT_EQ(allowed, (std::vector<std::string>{"GET", "POST", "DELETE"}));

  allowed.clear();
  EXPECT_FALSE(router_.match("GET", "/nowhere", &allowed));
  EXPECT_TRUE(allowed.empty());
}

TEST_F(RouterTest, MatchedHandlerIsTheRoutesOwn) {
  auto m = router_.match("DELETE", "/v1/libraries/abc");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->route->handler(HttpRequest{}, *m).body, "/v1/libraries/{id}");
}

}  // namespace
}  // namespace mpseq::server
