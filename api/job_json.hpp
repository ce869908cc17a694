#pragma once
// The documents of an asynchronous job (docs/api.md § GET /v1/sequences/{id}, § GET
// /v1/grammars/induce/{id}): its status and progress while it waits or runs, and the text stored as
// its result once it ends. A transport answers them as they are; the job lifecycle
// (server/jobs/job_lifecycle.hpp) stores them.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "api/handler.hpp"

namespace mpseq::api {

enum class JobKind { sequence, induction };

// What a job has done so far: evaluations of a sequence; proposals and the best score so far of an
// induction (none before its first).
struct JobProgress {
  JobKind kind = JobKind::sequence;
  std::uint64_t count = 0;
  std::optional<double> best_score;
};

// {"id", "progress", "status"}: a job that has not ended ("queued", "running", "cancelling").
std::string job_status_text(const std::string& id, std::string_view status, const JobProgress& progress);
// {"id", "status": "cancelling"}: the answer to a cancel.
std::string job_cancelling_text(const std::string& id);
// {"id", "status": "failed", "error": <problem>}: a job whose request no longer reads.
std::string job_failed_text(const std::string& id, const Response& problem);

// Whether a job whose cancel flag was set (`cancel_asked`) ended because of it: its answer is an
// error (an induction answers 499), or a sequence's search was cut by the flag (200,
// "budget_exhausted" with "bound": "cancelled"). A job that ended before the flag reached it did not.
bool ended_cancelled(JobKind kind, const Response& answer, bool cancel_asked);

// What is stored under `id` for the handler's `answer`: {"id", "status": "cancelled", "progress"}
// when the job ended cancelled (ended_cancelled), else a success is the answer with "id" in front
// (an induction's also with "status": "finished") and a failure is the failed document.
std::string stored_result_text(const std::string& id, const Response& answer, bool cancel_asked,
                               const JobProgress& progress);

// A JSON object's text with "id" added as its first member, without parsing it again: the text can
// be large (trajectories), and parsing it only to add one member would cost more than the evaluation.
std::string with_id(const std::string& object, const std::string& id);

}  // namespace mpseq::api
