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

// A request ready to evaluate: its resources resolved and its fields read.
struct SequenceJob {
  std::shared_ptr<const grammar::Grammar> grammar;
  std::shared_ptr<const primitives::Library> library;
  evaluation::Request request;
  bool report_elapsed = true;  // options.report_elapsed: false leaves elapsed_ms out (byte-identical output)
  AnswerParts parts = AnswerParts::defaults();  // "include"
  bool trajectory_std = true;                   // options.trajectory.std: false leaves "std" out
  // options.trajectory's duration and rate: the time of each phase, in seconds (written as "time").
  std::vector<double> trajectory_time;
  // The library outlives the request (stored, or compiled in), so its adaptations can recur and are
  // worth keeping (Context::adaptations); an inline library's are not, and would only crowd the cache.
  bool library_recurs = false;
  // Set by checked_job once the grammar, library and request are known to fit: the evaluation then
  // does not check them again.
  bool checked = false;
};

// Reads a request body (already parsed). Problems carry JSON pointers into it ("/targets/stone/0/point/x").
Expected<SequenceJob> sequence_job_from_json(const nlohmann::json& body, const Context& context);

// For a job built in code (the tic-tac-toe move), the parts of sequence_job_from_json that are
// not about its resources and points: a request's "options" object read into the job (problems at
// /options/...), and the checks that end every job (the grammar and library against each other,
// the request against both; trajectories the answer's parts leave out are not computed).
Expected<void> read_job_options(const nlohmann::json& options, SequenceJob& job);
Expected<SequenceJob> checked_job(SequenceJob job);

}  // namespace mpseq::api
