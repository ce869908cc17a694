#include "api/sequence_submission.hpp"

namespace mpseq::api {

using nlohmann::json;

bool sequence_waits(const json& body) {
  return !(body.contains("wait") && body["wait"].is_boolean() && !body["wait"].get<bool>());
}

void prepare_sequence_body(json& body, int deadline_ms) {
  if (!body.is_object()) return;
  body.erase("wait");
  auto& options = body["options"];
  if (!options.is_object()) options = json::object();
  if (!options.contains("deadline_ms") || !options["deadline_ms"].is_number() ||
      options["deadline_ms"].get<double>() > deadline_ms)
    options["deadline_ms"] = deadline_ms;
}

}  // namespace mpseq::api
