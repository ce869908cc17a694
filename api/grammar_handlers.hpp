#pragma once
// The grammar operations, shared by the CLI and HTTP: validate a document, parse a sequence,
// sample sentences. Each takes an already-resolved grammar (or document) so both transports can
// call it the same way.
#include <string_view>

#include "api/handler.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::api {

// 200 {"valid": true, "format", "name", "start", "counts": {…}, "grammar": <canonical JSON>,
// "text": <canonical notation>}, or 422 problem+json listing every problem (syntax, validation, and
// with a library, every terminal whose primitive it lacks).
Response handle_validate(std::string_view grammar_document, const primitives::Library* library_or_null);

// Body {"sequence": ["pick_far", …]} -> {"probability", "log_probability", "best": {"probability",
// "log_probability", "tree"} | null}. log_probability is null when the probability is 0.
Response handle_parse(const grammar::Grammar& grammar, const Request& request);

// Body {"n": N = 1, "seed": S = 0, "max_depth": D = 64} (all optional) ->
// {"seed": S, "samples": [{"terminals": […], "probability", "log_probability", "tree"}]}.
Response handle_sample(const grammar::Grammar& grammar, const Request& request);

}  // namespace mpseq::api
