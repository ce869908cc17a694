#include "api/sequence_handler.hpp"

#include <algorithm>
#include <utility>

#include "api/problem.hpp"
#include "api/sequence_result_text.hpp"
#include "engine/evaluation/evaluate.hpp"

namespace mpseq::api {

namespace {

// A checked request is not checked again.
Expected<evaluation::Result> evaluate_resolved(const SequenceRequest& resolved,
                                               const evaluation::Request& request, const Context& context) {
  const evaluation::Control control{context.cancel, context.progress,
                                    resolved.library_recurs ? context.adaptations : nullptr};
  if (resolved.checked)
    return evaluation::evaluate_checked(*resolved.grammar, *resolved.library, request, control);
  return evaluation::evaluate(*resolved.grammar, *resolved.library, request, control);
}

// The request's own bounds, tightened to the trial's.
evaluation::Request within(const evaluation::Request& asked, const TrialLimits& limits) {
  evaluation::Request trial = asked;
  trial.options.max_evaluations = std::min(asked.options.max_evaluations, limits.max_evaluations);
  trial.options.deadline_ms = std::min(asked.options.deadline_ms, limits.max_ms);
  return trial;
}

// Stopped by a bound of the trial's own, not the request's: the whole evaluation is still to run.
bool beyond_trial(const evaluation::Result& result, const evaluation::Request& trial,
                  const evaluation::Request& asked) {
  if (result.status != evaluation::Status::budget_exhausted) return false;
  return (result.bound == evaluation::Bound::max_evaluations &&
          trial.options.max_evaluations < asked.options.max_evaluations) ||
         (result.bound == evaluation::Bound::deadline &&
          trial.options.deadline_ms < asked.options.deadline_ms);
}

}  // namespace

std::optional<Response> answer_sequence(const SequenceRequest& resolved, const Context& context,
                                        const std::string& request_id, const SequenceAnswerOptions& options) {
  std::optional<evaluation::Request> trial;
  if (options.trial) trial = within(resolved.request, *options.trial);
  auto result = evaluate_resolved(resolved, trial ? *trial : resolved.request, context);
  if (trial && result && beyond_trial(*result, *trial, resolved.request)) return std::nullopt;
  if (!result) return problem(result.error(), request_id);
  Response response = json_response(200, "");
  response.outcome = evaluation::to_string(result->status);
  if (options.into)
    write_sequence_result(*options.into, *result, resolved, context.text_cache);
  else
    response.body = sequence_result_text(*result, resolved, context.text_cache);
  return response;
}

Response answer_sequence_body(const nlohmann::json& body, const Context& context,
                              const std::string& request_id) {
  auto resolved = sequence_request_from_json(body, context);
  if (!resolved) return problem(resolved.error(), request_id);
  return *answer_sequence(*resolved, context, request_id);
}

}  // namespace mpseq::api
