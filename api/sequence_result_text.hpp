#pragma once
// A sequencing result as JSON text (docs/api.md § POST /v1/sequences), written directly from the engine's
// types. It is the value a nlohmann::json tree of the result holds, with its member order
// (nlohmann's std::map: sorted by name), so the text of a given result is stable; only the digits
// of doubles may differ from dump()'s (see append_json_number), never their values.
#include <string>

#include "api/json_writer.hpp"
#include "api/sequence_json.hpp"
#include "engine/evaluation/result.hpp"

namespace mpseq::api {

// The response body without "id" (the transport adds it): status, seed, sequences, reason,
// failures and stats. No recursion: parse trees of any depth are written with an explicit stack.
// With a cache, the trajectories' arrays come from it when written before (the same text).
void write_sequence_result(JsonWriter& out, const evaluation::Result& result, const SequenceRequest& resolved,
                           ArrayTextCache* cache = nullptr);
std::string sequence_result_text(const evaluation::Result& result, const SequenceRequest& resolved,
                                 ArrayTextCache* cache = nullptr);

}  // namespace mpseq::api
