#pragma once
// `mpseq sequence` and POST /v1/sequences: a sequencing request in, the API.md Sequence response
// out (without "id", which the transport adds with its Location). Malformed requests are 422
// problem+json with a JSON pointer per bad field; unsolvable ones are 200 results saying why.
#include "api/handler.hpp"

namespace mpseq::api {

Response handle_sequence(const Request& request, const Context& context);

}  // namespace mpseq::api
