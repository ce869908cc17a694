#include "api/sequence_handler.hpp"

#include <algorithm>

#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sequence_json.hpp"
#include "api/sequence_result_text.hpp"
#include "engine/evaluation/evaluate.hpp"

namespace mpseq::api {

SequenceAnswer answer_sequence(const nlohmann::json& body, const Context& context,
                               const std::string& request_id, JsonWriter* into) {
  auto job = sequence_job_from_json(body, context);
  if (!job) {
    SequenceAnswer answer;
    answer.problem = problem(job.error(), request_id);
    return answer;
  }
  return answer_sequence(*job, context, request_id, into);
}

namespace {

// A checked job's request is not checked again.
Expected<evaluation::Result> evaluate_job(const SequenceJob& job, const evaluation::Request& request,
                                          const Context& context) {
  const evaluation::Control control{context.cancel, context.progress,
                                    job.library_recurs ? context.adaptations : nullptr};
  if (job.checked) return evaluation::evaluate_checked(*job.grammar, *job.library, request, control);
  return evaluation::evaluate(*job.grammar, *job.library, request, control);
}

SequenceAnswer written(const Expected<evaluation::Result>& result, const SequenceJob& job,
                       const Context& context, const std::string& request_id, JsonWriter* into) {
  SequenceAnswer answer;
  if (!result) {
    answer.problem = problem(result.error(), request_id);
    return answer;
  }
  answer.ok = true;
  answer.outcome = evaluation::to_string(result->status);
  if (into)
    write_sequence_result(*into, *result, job, context.text_cache);
  else
    answer.result = sequence_result_text(*result, job, context.text_cache);
  return answer;
}

}  // namespace

SequenceAnswer answer_sequence(const SequenceJob& job, const Context& context, const std::string& request_id,
                               JsonWriter* into) {
  return written(evaluate_job(job, job.request, context), job, context, request_id, into);
}

std::optional<SequenceAnswer> try_answer_sequence(const SequenceJob& job, const Context& context,
                                                  const std::string& request_id, const TrialLimits& limits,
                                                  JsonWriter* into) {
  const evaluation::Options& asked = job.request.options;
  evaluation::Request trial = job.request;
  trial.options.max_evaluations = std::min(asked.max_evaluations, limits.max_evaluations);
  trial.options.deadline_ms = std::min(asked.deadline_ms, limits.max_ms);
  auto result = evaluate_job(job, trial, context);
  // Stopped by a bound of the trial's own, not the request's: the whole evaluation is still to run.
  if (result && result->status == evaluation::Status::budget_exhausted &&
      ((result->bound == evaluation::Bound::max_evaluations &&
        trial.options.max_evaluations < asked.max_evaluations) ||
       (result->bound == evaluation::Bound::deadline && trial.options.deadline_ms < asked.deadline_ms)))
    return std::nullopt;
  return written(result, job, context, request_id, into);
}

Response handle_sequence(const Request& request, const Context& context) {
  auto body = parse_json_body(request.body);
  if (!body) return problem(body.error(), request.request_id);
  return handle_sequence(*body, context, request.request_id);
}

Response handle_sequence(const nlohmann::json& body, const Context& context, const std::string& request_id) {
  auto answer = answer_sequence(body, context, request_id);
  if (!answer.ok) return answer.problem;
  auto response = json_response(200, std::move(answer.result));
  response.outcome = std::move(answer.outcome);
  return response;
}

}  // namespace mpseq::api
