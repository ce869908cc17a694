#pragma once
// `mpseq sequence` and POST /v1/sequences: a sequencing request in, the sequence response of
// docs/api.md § POST /v1/sequences out (without "id", which the transport adds with its Location).
// Malformed requests are 422 problem+json with a JSON pointer per bad field; unsolvable ones are 200
// results saying why.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "api/json_writer.hpp"
#include "api/sequence_json.hpp"

namespace mpseq::api {

Response handle_sequence(const Request& request, const Context& context);
// The same for a body already parsed (the HTTP service parses it once to validate it).
Response handle_sequence(const nlohmann::json& body, const Context& context, const std::string& request_id);

// The same for a caller that embeds the answer in its own (the tic-tac-toe move, from a job it
// built: the second overload). `ok` false: `problem` is the 4xx answer. With `into`, the answer is
// written there as its next value (nothing is written on failure) and `result` stays empty: a
// 54 KB answer is not copied into the caller's text.
struct SequenceAnswer {
  bool ok = false;
  std::string result;  // JSON text (api/sequence_result_text.hpp), unless written `into`
  std::string outcome;
  Response problem;
};
SequenceAnswer answer_sequence(const nlohmann::json& body, const Context& context, const std::string& request_id,
                               JsonWriter* into = nullptr);
// The same for a job already read (or built in code and checked: api/sequence_json.hpp).
SequenceAnswer answer_sequence(const SequenceJob& job, const Context& context, const std::string& request_id,
                               JsonWriter* into = nullptr);

// A first attempt within small bounds, for a transport that answers short evaluations where the
// request arrived and hands longer ones to its pool: the answer answer_sequence gives, byte for byte,
// when the evaluation ends within `limits` (a result is the same whatever bounds it did not reach);
// nothing, and nothing written `into`, when it would need more.
struct TrialLimits {
  std::uint64_t max_evaluations = 64;  // a tic-tac-toe move takes 11 to 17
  double max_ms = 2.0;
};
std::optional<SequenceAnswer> try_answer_sequence(const SequenceJob& job, const Context& context,
                                                  const std::string& request_id, const TrialLimits& limits,
                                                  JsonWriter* into = nullptr);

}  // namespace mpseq::api
