#include "server/evaluation_outcome.hpp"

namespace mpseq::server {

std::string evaluation_outcome(const api::Response& answer) {
  if (answer.status == 503) return "rejected";
  if (answer.status == 499) return "cancelled";
  if (answer.status >= 500) return "error";
  if (answer.status >= 400) return "invalid";
  return answer.outcome.empty() ? "ok" : answer.outcome;
}

}  // namespace mpseq::server
