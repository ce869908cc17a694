#pragma once
// `mpseq sequence` and POST /v1/sequences: a resolved sequence request (api/sequence_json.hpp reads
// one from a body) in, the sequence response of docs/api.md § POST /v1/sequences out (without "id",
// which the transport adds with its Location). A request that does not fit its grammar and library
// is refused there, with a JSON pointer per bad field; unsolvable ones are 200 results saying why.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "api/json_writer.hpp"
#include "api/sequence_json.hpp"

namespace mpseq::api {

// Small bounds for a first attempt, for a transport that answers short evaluations where the
// request arrived and hands longer ones to its pool.
struct TrialLimits {
  std::uint64_t max_evaluations = 64;  // a tic-tac-toe move takes 11 to 17
  double max_ms = 2.0;
};

// How the caller takes the answer.
struct SequenceAnswerOptions {
  // The result written here as its next value (nothing is written on failure), and the response's
  // body left empty: a caller that embeds the answer in its own (the tic-tac-toe move) does not copy
  // a 54 KB text into it.
  JsonWriter* into = nullptr;
  // A first attempt within these bounds: the answer the request gets without them, byte for byte,
  // when the evaluation ends within them (a result is the same whatever bounds it did not reach);
  // nothing, and nothing written `into`, when it would need more.
  std::optional<TrialLimits> trial;
};

// The one sequencing handler: 200 with the result (its outcome in Response::outcome), or the
// evaluation's error as problem+json (api/problem.hpp). Without a trial there is always an answer.
std::optional<Response> answer_sequence(const SequenceRequest& resolved, const Context& context,
                                        const std::string& request_id,
                                        const SequenceAnswerOptions& options = {});

// A body as a transport answers it: read into a resolved request (its resources found through the
// context's catalog; a refusal is its problem+json), then answered by answer_sequence.
Response answer_sequence_body(const nlohmann::json& body, const Context& context,
                              const std::string& request_id);

}  // namespace mpseq::api
