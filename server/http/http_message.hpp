#pragma once
// The server's own view of an HTTP exchange, independent of cpp-httplib, so routing, screening and
// every handler can be tested in-process without sockets.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/handler.hpp"

namespace mpseq::server {

struct HttpRequest {
  std::string method;  // "GET", "POST", …
  std::string path;    // decoded, without the query
  std::multimap<std::string, std::string> headers;  // names lower-case, in arrival order
  std::map<std::string, std::string> query;         // the first value of each parameter
  std::string body;
  std::string remote_addr;
  // True once the client has gone away (closed its side); may be empty (never gone).
  std::function<bool()> client_gone;

  std::optional<std::string> header(std::string_view name) const;  // the first value; name lower-case
  std::size_t header_count(std::string_view name) const;
};

using HttpResponse = api::Response;

// Lower-cases ASCII.
std::string lower(std::string_view text);
// The media type of a Content-Type value, lower-case and without parameters ("application/json").
std::string media_type(std::string_view content_type);

}  // namespace mpseq::server
