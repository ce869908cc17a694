#pragma once
// Transport rules checked on the request head, before the body is read (cpp-httplib's
// pre-routing hook). Debian's cpp-httplib 0.11.4 lacks later upstream fixes, so these stop:
// - Transfer-Encoding: chunked bodies bypass the payload limit in this version (and TE + CL is the
//   classic request-smuggling pair);
// - a body without Content-Length, a duplicate or malformed Content-Length (smuggling), a
//   Content-Length over the limit (413 before reading it);
// - Content-Encoding (a small gzip body decompresses past the limit);
// - Content-Types the API does not take;
// - CR, LF or other control characters in header values (0.11.4 percent-decodes some values, so
//   "%0d%0a" turns into a line break that would split a header we echo);
// - paths over 1 KiB (414): routing a path costs stack in proportion to its length (see the .cpp);
// - client-sent REMOTE_ADDR / LOCAL_ADDR (and _PORT): 0.11.4 adds these as ordinary headers after
//   the client's, so a handler reading the header would believe the client.
#include <optional>
#include <string>

#include "server/http/http_message.hpp"

namespace mpseq::server {

struct Rejection {
  int status;
  std::string title;
  std::string detail;
  std::string where;  // the header at fault, as "/headers/<name>"
};

// `head` has no body yet. The adapter removes the REMOTE_*/LOCAL_* headers httplib itself added,
// so any left were sent by the client.
std::optional<Rejection> screen_head(const HttpRequest& head, std::size_t max_body_bytes);

// The declared body length (0 when none).
std::size_t declared_length(const HttpRequest& head);

}  // namespace mpseq::server
