#pragma once
// `mpseq sequence` and POST /v1/sequences: a sequencing request in, the API.md Sequence response
// out (without "id", which the transport adds with its Location). Malformed requests are 422
// problem+json with a JSON pointer per bad field; unsolvable ones are 200 results saying why.
#include <nlohmann/json.hpp>

#include "api/handler.hpp"

namespace mpseq::api {

Response handle_sequence(const Request& request, const Context& context);

// The same for a caller that holds the request as JSON and wants the answer as JSON (the
// tic-tac-toe move embeds it): no text round trip. `ok` false: `problem` is the 4xx answer.
struct SequenceAnswer {
  bool ok = false;
  nlohmann::json result;
  std::string outcome;
  Response problem;
};
SequenceAnswer answer_sequence(const nlohmann::json& body, const Context& context, const std::string& request_id);

}  // namespace mpseq::api
