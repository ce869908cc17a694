#pragma once
// Reading request bodies: size and nesting limits before anything else looks at them.
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/limits.hpp"
#include "engine/core/expected.hpp"

namespace mpseq::api {

// A request body as parse_json_body reads it: the value the transports hand to the api's readers,
// named here so that they need not name the JSON library.
using JsonBody = nlohmann::json;

// Parses JSON with a nesting limit (so a deeply nested body cannot exhaust the stack) and reports
// the byte offset of a syntax error. NaN/Infinity are not JSON and are refused by the parser. The
// time is linear in the body's size, whatever its shape (bench/json_reader_bench.cpp).
Expected<nlohmann::json> parse_json_body(std::string_view body);

// parse_json_body without its size limit, for text whose size the caller bounds itself (the
// benchmarks read objects of 10^6 members, larger than a body may be).
Expected<nlohmann::json> parse_json_depth_limited(std::string_view text);

// JSON pointer helpers for error locations.
std::string pointer_append(std::string_view base, std::string_view token);
std::string pointer_append(std::string_view base, std::size_t index);

}  // namespace mpseq::api
