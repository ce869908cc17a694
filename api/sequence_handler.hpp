#pragma once
// `mpseq sequence` and POST /v1/sequences: a sequencing request in, the API.md Sequence response
// out (without "id", which the transport adds with its Location). Malformed requests are 422
// problem+json with a JSON pointer per bad field; unsolvable ones are 200 results saying why.
#include <nlohmann/json.hpp>

#include "api/handler.hpp"

namespace mpseq::api {

Response handle_sequence(const Request& request, const Context& context);

// The same for a caller that holds the request as JSON and embeds the answer in its own (the
// tic-tac-toe move): no text round trip of the request. `ok` false: `problem` is the 4xx answer.
struct SequenceAnswer {
  bool ok = false;
  std::string result;  // JSON text (api/sequence_result_text.hpp)
  std::string outcome;
  Response problem;
};
SequenceAnswer answer_sequence(const nlohmann::json& body, const Context& context, const std::string& request_id);

}  // namespace mpseq::api
