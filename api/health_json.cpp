#include "api/health_json.hpp"

#include <nlohmann/json.hpp>

#include "api/problem.hpp"

namespace mpseq::api {

Response health_response(std::string_view status) {
  return json_response(200, nlohmann::json{{"status", status}}.dump());
}

}  // namespace mpseq::api
