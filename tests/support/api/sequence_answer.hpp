#pragma once
// A sequence request answered as a transport answers it: the body read (its grammar and library
// resolved through the context's catalog), then answered by the one sequence handler. For the
// in-process tests of the handlers. Header-only: its users link mpseq_api.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sequence_handler.hpp"
#include "api/sequence_json.hpp"

namespace mpseq::testing {

inline api::Response answer_sequence_body(const nlohmann::json& body, const api::Context& context,
                                          const std::string& request_id = "test") {
  return api::answer_sequence_body(body, context, request_id);
}

// The same from the body's text, which may not be JSON at all (400).
inline api::Response answer_sequence_text(std::string_view text, const api::Context& context,
                                          const std::string& request_id = "test") {
  auto body = api::parse_json_body(text);
  if (!body) return api::problem(body.error(), request_id);
  return testing::answer_sequence_body(*body, context, request_id);
}

}  // namespace mpseq::testing
