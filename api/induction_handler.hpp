#pragma once
// `mpseq induce` and POST /v1/grammars/induce: demonstrations in, a learned grammar out.
#include <chrono>
#include <optional>
#include <string>

#include "api/handler.hpp"
#include "api/induction_json.hpp"
#include "api/resource_store.hpp"

namespace mpseq::api {

// 200 {"grammar": <the grammar as GET /v1/grammars/{id} answers it, id included>, "text": <its
// notation>, "report": {…}}; with request.store and a store, the grammar is also stored: 201 with
// Location (200 when the same grammar was stored before). A run cut by `deadline` answers the best
// grammar found so far, its report saying "stopped": "deadline"; a cancelled one is 499.
Response handle_induce(const InductionRequest& request, const Context& context, ResourceStore* store,
                       std::optional<std::chrono::steady_clock::time_point> deadline,
                       const std::string& request_id);

}  // namespace mpseq::api
