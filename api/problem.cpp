#include "api/problem.hpp"

#include <utility>

#include <nlohmann/json.hpp>

namespace mpseq::api {

Response problem(int status, std::string title, std::string detail, const std::vector<Problem>& errors,
                 const std::string& request_id) {
  nlohmann::json body = {{"type", "about:blank"}, {"title", std::move(title)}, {"status", status},
                         {"detail", std::move(detail)}};
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : errors) list.push_back({{"pointer", e.where}, {"message", e.message}});
  body["errors"] = std::move(list);
  if (!request_id.empty()) body["request_id"] = request_id;
  Response r;
  r.status = status;
  r.content_type = "application/problem+json";
  r.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

int status_for(const Error& error) {
  switch (error.code) {
    case ErrorCode::invalid_input: return 422;
    case ErrorCode::malformed: return 400;
    case ErrorCode::not_found: return 404;
    case ErrorCode::limit_exceeded: return 413;
    case ErrorCode::unsolvable: return 422;
    case ErrorCode::budget_exhausted: return 422;
    case ErrorCode::cancelled: return 499;
    case ErrorCode::unavailable: return 503;
    case ErrorCode::internal: return 500;
  }
  return 500;
}

static const char* title_for(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 404: return "Not Found";
    case 413: return "Content Too Large";
    case 422: return "Unprocessable Content";
    case 499: return "Client Closed Request";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

Response problem(const Error& error, const std::string& request_id) {
  const int status = status_for(error);
  auto r = problem(status, title_for(status), error.message, error.problems, request_id);
  if (status == 503) r.headers.emplace_back("Retry-After", "1");  // the store reconnects by itself
  return r;
}

nlohmann::json problems_json(const std::vector<Problem>& problems) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : problems) list.push_back({{"where", p.where}, {"message", p.message}});
  return list;
}

Response json_response(int status, std::string body) {
  Response r;
  r.status = status;
  r.body = std::move(body);
  return r;
}

}  // namespace mpseq::api
