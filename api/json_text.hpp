#pragma once
// JSON values as compact text without recursion. nlohmann's dump() recurses once per nesting level
// (two frames each); a derivation or parse tree of 10 000 levels then needs megabytes of stack, and
// overflowed it under AddressSanitizer. Responses that carry trees are written with this instead.
#include <string>

#include <nlohmann/json.hpp>

namespace mpseq::api {

// The same text as j.dump(-1, ' ', false, error_handler_t::replace): compact, invalid UTF-8
// replaced by U+FFFD, object members in the json's own order.
std::string json_text(const nlohmann::json& j);

}  // namespace mpseq::api
