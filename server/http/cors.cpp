#include "server/http/cors.hpp"

#include "api/problem.hpp"

namespace mpseq::server {

bool CorsPolicy::allows(const std::string& origin) const {
  for (const auto& o : origins_)
    if (o == "*" || o == origin) return true;
  return false;
}

void CorsPolicy::decorate(const HttpRequest& request, HttpResponse& response) const {
  const auto origin = request.header("origin");
  if (!enabled() || !origin || !allows(*origin)) return;
  response.headers.emplace_back("Access-Control-Allow-Origin", *origin);
  response.headers.emplace_back("Vary", "Origin");
  response.headers.emplace_back("Access-Control-Expose-Headers", "Location, ETag, Link, Retry-After, X-Request-Id");
}

HttpResponse CorsPolicy::preflight(const HttpRequest& request, const std::vector<std::string>& methods,
                                   const std::string& request_id) const {
  std::string allow = "OPTIONS";
  for (const auto& m : methods) {
    allow += ", " + m;
    if (m == "GET") allow += ", HEAD";
  }
  const auto origin = request.header("origin");
  if (origin && request.header("access-control-request-method")) {
    if (!enabled() || !allows(*origin))
      return api::problem(403, "Forbidden", "cross-origin requests from " + *origin + " are not allowed", {},
                          request_id);
  }
  HttpResponse r;
  r.status = 204;
  r.content_type.clear();
  r.headers.emplace_back("Allow", allow);
  if (origin && enabled() && allows(*origin)) {
    r.headers.emplace_back("Access-Control-Allow-Origin", *origin);
    r.headers.emplace_back("Vary", "Origin");
    r.headers.emplace_back("Access-Control-Allow-Methods", allow);
    r.headers.emplace_back("Access-Control-Allow-Headers", "Authorization, Content-Type, If-None-Match, X-Request-Id");
    r.headers.emplace_back("Access-Control-Max-Age", "600");
  }
  return r;
}

}  // namespace mpseq::server
