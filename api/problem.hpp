#pragma once
// RFC 9457 problem details: every error a client sees, over HTTP and on the CLI.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "engine/core/error.hpp"

namespace mpseq::api {

// A problem+json response. `errors` become `errors[]` with {pointer, message}.
Response problem(int status, std::string title, std::string detail, const std::vector<Problem>& errors = {},
                 const std::string& request_id = {});

// The HTTP status an engine error maps to (invalid input 422 or 400, not found 404, limits 413…).
int status_for(const Error& error);
Response problem(const Error& error, const std::string& request_id = {});

// Located problems as a log line carries them: [{"where", "message"}].
nlohmann::json problems_json(const std::vector<Problem>& problems);

// A JSON response with the given status.
Response json_response(int status, std::string body);

}  // namespace mpseq::api
