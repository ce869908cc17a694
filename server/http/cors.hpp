#pragma once
// CORS is off unless origins are configured (--cors-origin, repeatable; "*" for any). Allowed
// origins get the Access-Control-* headers; a preflight from any other origin is refused.
#include <string>
#include <vector>

#include "server/http/http_message.hpp"

namespace mpseq::server {

class CorsPolicy {
 public:
  explicit CorsPolicy(std::vector<std::string> origins) : origins_(std::move(origins)) {}
  bool enabled() const { return !origins_.empty(); }
  bool allows(const std::string& origin) const;
  // Adds the response headers for a simple (non-preflight) request from an allowed origin.
  void decorate(const HttpRequest& request, HttpResponse& response) const;
  // OPTIONS: 204 with Allow (and the preflight headers for an allowed origin), 403 for others.
  HttpResponse preflight(const HttpRequest& request, const std::vector<std::string>& methods,
                         const std::string& request_id) const;

 private:
  std::vector<std::string> origins_;
};

}  // namespace mpseq::server
