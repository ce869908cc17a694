#pragma once
// Request bodies are checked against their JSON Schema (draft 7, valijson) before any handler
// sees them, so every structural problem comes back at once with a JSON pointer.
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/expected.hpp"

namespace mpseq::api {

// Validates `document` against the embedded schema `schema_file` ("grammar.json"). Success, or an
// invalid_input Error with one Problem per violation (pointer into the document, message).
// An unknown schema name is an internal error (a programming mistake, not the client's).
Expected<void> validate_against_schema(std::string_view schema_file, const nlohmann::json& document);

// The same answer, faster for a document with large covariances: those that are arrays of arrays
// of numbers (all the schemas ask of them) are moved out while the rest is checked, and back
// before it returns, so `document` is as it was.
Expected<void> validate_against_schema(std::string_view schema_file, nlohmann::json& document);

// Parses all embedded schemas once (cross-file $refs resolved); false with a message on a broken
// schema, so the server can refuse to start rather than accept everything.
Expected<void> check_embedded_schemas();

}  // namespace mpseq::api
