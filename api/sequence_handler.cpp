#include "api/sequence_handler.hpp"

#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sequence_json.hpp"
#include "engine/evaluation/evaluate.hpp"

namespace mpseq::api {

Response handle_sequence(const Request& request, const Context& context) {
  auto body = parse_json_body(request.body);
  if (!body) return problem(body.error(), request.request_id);
  auto job = sequence_job_from_json(*body, context);
  if (!job) return problem(job.error(), request.request_id);
  const evaluation::Control control{context.cancel, context.progress};
  auto result = evaluation::evaluate(*job->grammar, *job->library, job->request, control);
  if (!result) return problem(result.error(), request.request_id);
  const auto json = sequence_result_to_json(*result, *job);
  return json_response(200, json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

}  // namespace mpseq::api
