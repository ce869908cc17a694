#pragma once
// What a transport takes from a sequence request before the handler reads it: "wait" (whether the
// caller waits for the answer, a transport's matter that never reaches the engine) and a deadline no
// longer than the transport's own.
#include <nlohmann/json.hpp>

namespace mpseq::api {

// Whether the caller waits for the answer: unless "wait" is false.
bool sequence_waits(const nlohmann::json& body);
// Removes "wait" and caps options.deadline_ms at `deadline_ms`, in place: the request stays a JSON
// value up to the handler. A body that is not an object is left for the handler to refuse.
void prepare_sequence_body(nlohmann::json& body, int deadline_ms);

}  // namespace mpseq::api
