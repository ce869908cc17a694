#include "api/sequence_handler.hpp"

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

SequenceAnswer answer_sequence(const SequenceJob& job, const Context& context, const std::string& request_id,
                               JsonWriter* into) {
  SequenceAnswer answer;
  const evaluation::Control control{context.cancel, context.progress,
                                    job.library_recurs ? context.adaptations : nullptr};
  auto result = evaluation::evaluate(*job.grammar, *job.library, job.request, control);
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
