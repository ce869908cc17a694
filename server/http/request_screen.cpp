#include "server/http/request_screen.hpp"

#include <array>
#include <charconv>

#include "server/limits.hpp"

namespace mpseq::server {
namespace {

bool has_control(std::string_view text) {
  for (unsigned char c : text)
    if ((c < 0x20 && c != '\t') || c == 0x7f) return true;
  return false;
}

bool method_has_body(const std::string& method) { return method == "POST" || method == "PUT" || method == "PATCH"; }

std::optional<std::size_t> parse_length(std::string_view v) {
  if (v.empty() || v.size() > 19) return std::nullopt;
  std::size_t n = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (ec != std::errc() || end != v.data() + v.size()) return std::nullopt;
  return n;
}

}  // namespace

std::size_t declared_length(const HttpRequest& head) {
  const auto v = head.header("content-length");
  if (!v) return 0;
  return parse_length(*v).value_or(0);
}

// No route needs more (names are at most 128 bytes, ids 64). httplib 0.11.4 routes with
// std::regex_match(".*"), whose libstdc++ executor recurses once per character, ~0.7 KiB of stack a
// byte: an 8 KiB path (its URI limit) touches ~5 MiB of a connection thread's stack, and those pages
// stay resident, so 64 threads would hold hundreds of MiB. The screen runs before routing.
using limits::kMaxPathBytes;

std::optional<Rejection> screen_head(const HttpRequest& head, std::size_t max_body_bytes) {
  if (head.path.size() > kMaxPathBytes)
    return Rejection{414, "URI Too Long",
                     "the path of " + std::to_string(head.path.size()) + " bytes exceeds the limit of " +
                         std::to_string(kMaxPathBytes),
                     "/path"};
  for (const auto& [name, value] : head.headers) {
    if (has_control(name) || has_control(value))
      return Rejection{400, "Bad Request", "header " + name + " contains control characters (CR, LF, …)",
                       "/headers/" + name};
  }
  for (const char* internal : {"remote_addr", "remote_port", "local_addr", "local_port"})
    if (head.header_count(internal) > 0)
      return Rejection{400, "Bad Request", std::string("the header ") + internal + " is reserved and may not be sent",
                       std::string("/headers/") + internal};
  if (head.header_count("transfer-encoding") > 0)
    return Rejection{411, "Length Required",
                     "Transfer-Encoding is not accepted; send the body with a Content-Length", "/headers/transfer-encoding"};
  const auto lengths = head.header_count("content-length");
  if (lengths > 1)
    return Rejection{400, "Bad Request", "more than one Content-Length", "/headers/content-length"};
  std::size_t length = 0;
  if (lengths == 1) {
    const auto parsed = parse_length(*head.header("content-length"));
    if (!parsed) return Rejection{400, "Bad Request", "Content-Length is not a number", "/headers/content-length"};
    length = *parsed;
    if (length > max_body_bytes)
      return Rejection{413, "Content Too Large",
                       "the body of " + std::to_string(length) + " bytes exceeds the limit of " +
                           std::to_string(max_body_bytes) + " bytes",
                       "/headers/content-length"};
  } else if (method_has_body(head.method)) {
    return Rejection{411, "Length Required", head.method + " needs a Content-Length", "/headers/content-length"};
  }
  if (length > 0 && !method_has_body(head.method))
    return Rejection{400, "Bad Request", head.method + " requests take no body", "/headers/content-length"};
  if (head.header_count("content-encoding") > 0)
    return Rejection{415, "Unsupported Media Type", "Content-Encoding is not accepted; send the body uncompressed",
                     "/headers/content-encoding"};
  if (head.header_count("content-type") > 1)
    return Rejection{400, "Bad Request", "more than one Content-Type", "/headers/content-type"};
  if (length > 0) {
    const auto type = head.header("content-type");
    if (!type) return Rejection{415, "Unsupported Media Type", "a body needs a Content-Type", "/headers/content-type"};
    const auto media = media_type(*type);
    if (media != "application/json" && media != "text/plain")
      return Rejection{415, "Unsupported Media Type", "Content-Type " + media + " is not accepted", "/headers/content-type"};
    // Only UTF-8: a charset parameter, when given, must say so.
    const auto lowered = lower(*type);
    if (const auto p = lowered.find("charset="); p != std::string::npos) {
      auto charset = lowered.substr(p + 8);
      charset = charset.substr(0, charset.find(';'));
      if (!charset.empty() && charset.front() == '"') charset = charset.substr(1, charset.find('"', 1) - 1);
      if (charset != "utf-8")
        return Rejection{415, "Unsupported Media Type", "only charset=utf-8 is accepted", "/headers/content-type"};
    }
  }
  return std::nullopt;
}

}  // namespace mpseq::server
