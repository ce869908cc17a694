#pragma once
// The transport-independent shape of an operation: the CLI and the HTTP server both turn their
// input into a Request, call one handler, and write out the Response unchanged.
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::primitives {
class AdaptationCache;
}

namespace mpseq::api {

class ArrayTextCache;

struct Request {
  std::string body;
  std::string content_type = "application/json";
  std::string accept = "application/json";
  std::map<std::string, std::string> params;  // path parameters: id, name
  std::map<std::string, std::string> query;
  std::string request_id;
  // Other request headers a handler may need (names lower-case), e.g. "if-none-match".
  std::map<std::string, std::string> headers;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  // For metrics: what an evaluation came to ("solved", "unsolvable", "budget_exhausted"), set by
  // the handlers that evaluate, so the transport need not parse the body to find out.
  std::string outcome;
};

// Resolves stored grammars and libraries by id or name. The server backs it with the store; the
// CLI with the files a command names, parsed once, each under its path. A null pointer: there is no
// such resource; an `unavailable` error: the store cannot say now (a shared store away), so a
// request naming it is answered 503 + Retry-After rather than a final 422.
class Catalog {
 public:
  virtual ~Catalog() = default;
  virtual Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view id_or_name) const = 0;
  virtual Expected<std::shared_ptr<const primitives::Library>> library(std::string_view id_or_name) const = 0;
};

struct Context {
  const Catalog* catalog = nullptr;            // may be null
  const std::atomic<bool>* cancel = nullptr;   // set by the transport when the client is gone
  std::atomic<std::uint64_t>* progress = nullptr;  // evaluations so far, for job status; may be null
  ArrayTextCache* text_cache = nullptr;  // a server's shared text of recurring arrays; may be null
  primitives::AdaptationCache* adaptations = nullptr;  // a server's shared adaptations; may be null
  std::atomic<double>* best_score = nullptr;  // an induction's best score so far, for job status; may be null
};

}  // namespace mpseq::api
