#include "api/induction_handler.hpp"

#include <algorithm>

#include "api/grammar_json.hpp"
#include "api/problem.hpp"
#include "api/resource_handlers.hpp"

namespace mpseq::api {

Response handle_induce(const InductionRequest& request, const Context& context, ResourceStore* store,
                       std::optional<std::chrono::steady_clock::time_point> deadline,
                       const std::string& request_id) {
  const auto started = std::chrono::steady_clock::now();
  std::optional<induction::Connectibility> connectibility;
  if (request.library) {
    std::vector<std::string> terminals;
    for (const auto& s : request.corpus.sequences)
      for (const auto& t : s.terminals)
        if (std::find(terminals.begin(), terminals.end(), t) == terminals.end()) terminals.push_back(t);
    auto table =
        induction::connectibility(*request.library, terminals, request.corpus.terminals, request.reach);
    if (!table) {
      auto error = table.take_error();
      for (auto& p : error.problems) p.where = "/library";
      return problem(error, request_id);
    }
    connectibility = std::move(*table);
  }
  induction::InductionControl control;
  control.cancel = context.cancel;
  control.proposals = context.progress;
  control.best_score = context.best_score;
  control.deadline = deadline;
  auto result = induction::induce(request.corpus, request.options,
                                  connectibility ? &*connectibility : nullptr, control);
  if (!result) {
    if (result.error().code == ErrorCode::cancelled)
      return problem(499, "Client Closed Request", "the induction was cancelled", {}, request_id);
    return problem(result.error(), request_id);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  // The grammar in the form a stored grammar has, its content id included.
  Request upload;
  upload.body = grammar_to_json(result->grammar).dump();
  upload.request_id = request_id;
  auto resource = prepare_resource(ResourceKind::grammar, upload);
  if (!resource) return problem(resource.error(), request_id);
  int status = 200;
  std::vector<std::pair<std::string, std::string>> headers;
  StoredResourcePtr stored = std::make_shared<const StoredResource>(std::move(*resource));
  if (request.store && store) {
    auto put = store->put(*stored);
    if (!put) return problem(put.error(), request_id);
    status = put->created ? 201 : 200;
    stored = put->resource;
    headers.emplace_back("Location", std::string(collection_path(ResourceKind::grammar)) + "/" + stored->id);
  }
  nlohmann::json body = {{"grammar", resource_json(*stored)},
                         {"text", grammar_to_text(result->grammar)},
                         {"stored", request.store && store != nullptr},
                         {"report", induction_report_json(result->report, request, seconds)}};
  Response response = json_response(status, body.dump());
  response.headers = std::move(headers);
  response.outcome = result->report.stopped;
  return response;
}

}  // namespace mpseq::api
