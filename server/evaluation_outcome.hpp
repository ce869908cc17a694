#pragma once
// The outcome label of an evaluation's answer in the metrics (Metrics::observe_evaluation), for an
// evaluation that waited and for a job alike.
#include <string>

#include "api/handler.hpp"

namespace mpseq::server {

// By status: 503 rejected, 499 cancelled, other 5xx error, 4xx invalid; otherwise what the handler
// says the evaluation came to ("ok" when it says nothing), never a parse of the body.
std::string evaluation_outcome(const api::Response& answer);

}  // namespace mpseq::server
