#pragma once
// Path templates ("/v1/grammars/{id}/parse", "/v1/schemas/{name}.json") to handlers, per method.
// The template is also the route's label in metrics and logs, so cardinality stays bounded.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "api/json_body.hpp"
#include "server/http/http_message.hpp"

namespace mpseq::server {

struct RouteMatch;
using RouteHandler = std::function<HttpResponse(const HttpRequest&, const RouteMatch&)>;

struct Route {
  Route(std::string method_, std::string pattern_, RouteHandler handler_, std::vector<std::string> body_types_ = {},
        std::string schema_ = {}, bool public_read_ = false)
      : method(std::move(method_)),
        pattern(std::move(pattern_)),
        handler(std::move(handler_)),
        body_types(std::move(body_types_)),
        schema(std::move(schema_)),
        public_read(public_read_) {}
  std::string method;
  std::string pattern;
  RouteHandler handler;
  std::vector<std::string> body_types;  // accepted request media types; empty: no body
  std::string schema;                   // JSON Schema of the body ("grammar.json"), or empty
  bool public_read = false;             // never needs a token (health, UI, schemas)
};

struct RouteMatch {
  const Route* route = nullptr;
  std::map<std::string, std::string> params;
  std::string request_id;  // set by the service before the handler runs
  // For a route with a schema: the body as parsed and validated, so that its handler need not
  // parse it again (a 929 KB inline sequence request would otherwise be parsed three times). The
  // handler, its only user, may take it.
  std::shared_ptr<api::JsonBody> body;
};

class Router {
 public:
  void add(Route route);
  // The route for method and path (HEAD matches GET), or nothing; `allowed` gets the methods the
  // path has when it exists under another method.
  std::optional<RouteMatch> match(const std::string& method, const std::string& path,
                                  std::vector<std::string>* allowed = nullptr) const;
  const std::vector<Route>& routes() const { return routes_; }

 private:
  // A route's template split once, when added: matching a request splits only its path and
  // allocates nothing until a route matches (three matches per request, ~25 routes).
  struct Template {
    std::vector<std::string> segments;
    int literals = 0;  // segments without a parameter: the more, the more specific
  };
  std::vector<Route> routes_;
  std::vector<Template> templates_;  // templates_[i] is routes_[i]'s
};

}  // namespace mpseq::server
