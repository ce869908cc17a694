#pragma once
// Reading request bodies: size and nesting limits before anything else looks at them.
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/core/expected.hpp"

namespace mpseq::api {

inline constexpr std::size_t kMaxBodyBytes = 8u << 20;  // 8 MiB, documented in README
inline constexpr int kMaxJsonDepth = 64;

// Parses JSON with a nesting limit (so a deeply nested body cannot exhaust the stack) and reports
// the byte offset of a syntax error. NaN/Infinity are not JSON and are refused by the parser.
Expected<nlohmann::json> parse_json_body(std::string_view body);

// JSON pointer helpers for error locations.
std::string pointer_append(std::string_view base, std::string_view token);
std::string pointer_append(std::string_view base, std::size_t index);

}  // namespace mpseq::api
