#pragma once
// JSON -> sequencing requests (docs/api.md § POST /v1/sequences); results are written by
// api/sequence_result_text.hpp.
// The grammar and library are an id or name resolved through the catalog, or given inline (the
// grammar as JSON or as a notation string, the library as JSON). Every bad field is a located problem.
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/answer_parts.hpp"
#include "api/handler.hpp"
#include "engine/core/expected.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::api {

// A sequence request (schemas/sequence_request.json) resolved: its grammar and library found or
// read, its fields read into the engine's request and the answer's shape, all checked. What the one
// sequence handler (api/sequence_handler.hpp) answers, and what the answer writer reads.
struct SequenceRequest {
  std::shared_ptr<const grammar::Grammar> grammar;
  std::shared_ptr<const primitives::Library> library;
  evaluation::Request request;
  bool report_elapsed = true;  // options.report_elapsed: false leaves elapsed_ms out (byte-identical output)
  AnswerParts parts = AnswerParts::defaults();  // "include"
  bool trajectory_std = true;                   // options.trajectory.std: false leaves "std" out
  // options.trajectory's duration and rate: the time of each phase, in seconds (written as "time").
  std::vector<double> trajectory_time;
  // The library outlives the request (found through the catalog, or compiled in), so its adaptations
  // can recur and are worth keeping (Context::adaptations); an inline library's are not, and would
  // only crowd the cache.
  bool library_recurs = false;
  // Set by checked_sequence_request once the grammar, library and request are known to fit: the
  // evaluation then does not check them again.
  bool checked = false;
};

// Reads a request body (already parsed), its grammar and library resolved through
// context.catalog. Problems carry JSON pointers into it ("/targets/stone/0/point/x").
Expected<SequenceRequest> sequence_request_from_json(const nlohmann::json& body, const Context& context);

// For a request built in code (the tic-tac-toe move), the parts of sequence_request_from_json that
// are not about its resources and points: a request's "options" object read into it (problems at
// /options/...), and the checks that end every reading (the grammar and library against each other,
// the request against both; trajectories the answer's parts leave out are not computed).
Expected<void> read_sequence_options(const nlohmann::json& options, SequenceRequest& resolved);
Expected<SequenceRequest> checked_sequence_request(SequenceRequest resolved);

}  // namespace mpseq::api
