#include "http_fixtures.hpp"

namespace mpseq::testing {

server::HttpRequest http_request(std::string method, std::string path, const HeaderList& headers,
                                 std::string body) {
  server::HttpRequest r;
  r.method = std::move(method);
  r.path = std::move(path);
  for (const auto& [name, value] : headers) r.headers.emplace(server::lower(name), value);
  r.body = std::move(body);
  r.remote_addr = "127.0.0.1";
  return r;
}

std::optional<std::string> header_of(const server::HttpResponse& response, std::string_view name) {
  const auto wanted = server::lower(name);
  for (const auto& [n, v] : response.headers)
    if (server::lower(n) == wanted) return v;
  return std::nullopt;
}

}  // namespace mpseq::testing
