#pragma once
// Grammar and library resources: upload (content-addressed, idempotent), list, get, delete.
// An id is the SHA-256 of the resource's canonical JSON, so the same content always gets the
// same id on any replica and an upload can be repeated safely.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/handler.hpp"
#include "api/resource_store.hpp"
#include "engine/core/expected.hpp"

namespace mpseq::api {

// Lower-case hex SHA-256 of `data`.
std::string sha256_hex(std::string_view data);
// Whether `text` looks like an id (64 lower-case hex digits).
bool is_content_id(std::string_view text);

// Parses and validates an upload (grammar: JSON or the text notation by Content-Type; library: JSON)
// into a record with id, name, canonical JSON and the immutable model. A client-sent "id" is ignored.
Expected<StoredResource> prepare_resource(ResourceKind kind, const Request& request);
// Rebuilds a record from stored canonical JSON (at start), checking that it still hashes to `id`.
Expected<StoredResource> load_resource(ResourceKind kind, const std::string& id,
                                       const std::string& canonical);

// The resource as clients see it: the canonical JSON with "id" added.
nlohmann::json resource_json(const StoredResource& resource);
// resource_json(resource).dump(), the same bytes, written into the canonical text rather than by
// parsing it again (an upload's answer, a GET).
std::string resource_text(const StoredResource& resource);
// {"id", "name", "url", "created", "bytes"}
nlohmann::json resource_summary(const StoredResource& resource);

// POST /v1/{grammars,libraries}: 201 with Location and ETag, 200 when it existed, 4xx with every problem.
Response handle_upload(ResourceStore& store, ResourceKind kind, const Request& request);
// GET /v1/{grammars,libraries}?limit=&cursor=: a page and, when there is more, Link rel="next".
Response handle_list(const ResourceStore& store, ResourceKind kind, const Request& request);
// GET /v1/{grammars,libraries}/{id}: params["id"] (id or name); ETag / If-None-Match -> 304;
// a grammar in the text notation when the client accepts text/plain (and not JSON).
Response handle_get(const ResourceStore& store, ResourceKind kind, const Request& request);
// DELETE /v1/{grammars,libraries}/{id}: 204 or 404.
Response handle_delete(ResourceStore& store, ResourceKind kind, const Request& request);
// The answer for an id or name the store did not find: 404, or the store's 503 when it cannot be
// asked now (a shared store whose database is away).
Response missing_resource(const ResourceStore& store, ResourceKind kind, std::string_view id_or_name,
                          const std::string& request_id);

// Default and maximum page sizes of a listing.
inline constexpr std::size_t kDefaultPageSize = 100;

}  // namespace mpseq::api
