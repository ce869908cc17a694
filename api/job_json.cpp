#include "api/job_json.hpp"

#include <nlohmann/json.hpp>

namespace mpseq::api {
namespace {

using nlohmann::json;

json progress_json(const JobProgress& progress) {
  if (progress.kind == JobKind::sequence) return {{"evaluations", progress.count}};
  return {{"proposals", progress.count},
          {"best_score", progress.best_score ? json(*progress.best_score) : json(nullptr)}};
}

bool succeeded(const Response& answer) {
  return answer.status >= 200 && answer.status < 300;
}

}  // namespace

std::string job_status_text(const std::string& id, std::string_view status, const JobProgress& progress) {
  return json{{"id", id}, {"status", status}, {"progress", progress_json(progress)}}.dump();
}

std::string job_cancelling_text(const std::string& id) {
  return json{{"id", id}, {"status", "cancelling"}}.dump();
}

std::string job_failed_text(const std::string& id, const Response& problem) {
  return json{{"id", id}, {"status", "failed"}, {"error", json::parse(problem.body, nullptr, false)}}.dump();
}

bool ended_cancelled(JobKind kind, const Response& answer, bool cancel_asked) {
  if (!cancel_asked) return false;
  if (!succeeded(answer)) return true;
  // A budget_exhausted result's first member is its bound (members are written in byte order,
  // api/sequence_result_text.cpp), so the prefix says exactly which bound stopped it.
  static constexpr std::string_view cut = R"({"bound":"cancelled",)";
  return kind == JobKind::sequence && answer.outcome == "budget_exhausted" &&
         std::string_view(answer.body).substr(0, cut.size()) == cut;
}

std::string stored_result_text(const std::string& id, const Response& answer, bool cancel_asked,
                               const JobProgress& progress) {
  if (ended_cancelled(progress.kind, answer, cancel_asked)) return job_status_text(id, "cancelled", progress);
  if (succeeded(answer)) {
    if (progress.kind == JobKind::induction)
      return with_id("{\"status\":\"finished\"," + answer.body.substr(1), id);
    if (!answer.body.empty() && answer.body.front() == '{') return with_id(answer.body, id);
  }
  return job_failed_text(id, answer);
}

std::string with_id(const std::string& object, const std::string& id) {
  const std::string member = "\"id\":" + json(id).dump();
  if (object.size() < 2 || object.front() != '{') return "{" + member + "}";
  const bool empty = object.find_first_not_of(" \t\r\n", 1) == object.size() - 1;
  return "{" + member + (empty ? "" : ",") + object.substr(1);
}

}  // namespace mpseq::api
