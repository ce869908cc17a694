#pragma once
// Requests and responses of the server's own HTTP types, written in a line, for in-process tests of
// the screen, CORS, the router and the service.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/http/http_message.hpp"

namespace mpseq::testing {

using HeaderList = std::vector<std::pair<std::string, std::string>>;

// A request as the transport hands it over: header names lower-case, in the order given.
server::HttpRequest http_request(std::string method, std::string path, const HeaderList& headers = {},
                                 std::string body = {});

// The first value of a response header, its name compared without case; nothing when absent.
std::optional<std::string> header_of(const server::HttpResponse& response, std::string_view name);

}  // namespace mpseq::testing
