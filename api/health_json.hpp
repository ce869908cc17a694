#pragma once
// The answers of the probes a deployment polls (GET /healthz, GET /readyz): {"status": ...}.
#include <string_view>

#include "api/handler.hpp"

namespace mpseq::api {

// 200 with {"status": `status`} ("ok" from /healthz, "ready" from /readyz).
Response health_response(std::string_view status);

}  // namespace mpseq::api
