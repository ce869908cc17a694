#include "api/resource_handlers.hpp"

#include <openssl/evp.h>

#include <charconv>

#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/schema_validation.hpp"

#include "api/grammar_json.hpp"
#include "api/library_json.hpp"
#include "engine/primitives/preparation.hpp"

namespace mpseq::api {
namespace {

bool is_text_notation(std::string_view content_type) {
  const auto semicolon = content_type.find(';');
  const auto media = content_type.substr(0, semicolon);
  return media == "text/plain";
}

// A JSON body: parsed with the size and depth limits, "id" dropped, checked against its schema.
Expected<nlohmann::json> json_upload(ResourceKind kind, std::string_view body) {
  auto json = parse_json_body(body);
  if (!json) return json.take_error();
  if (json->is_object()) json->erase("id");
  auto valid =
      validate_against_schema(kind == ResourceKind::grammar ? "grammar.json" : "library.json", *json);
  if (!valid) return valid.error();
  return json;
}

Expected<StoredResource> finish(ResourceKind kind, std::string name, std::string canonical) {
  StoredResource r;
  r.kind = kind;
  r.name = std::move(name);
  r.canonical = std::move(canonical);
  r.id = sha256_hex(r.canonical);
  return r;
}

Expected<StoredResource> grammar_record(Expected<std::shared_ptr<const grammar::Grammar>> grammar) {
  if (!grammar) return grammar.take_error();
  auto record = finish(
      ResourceKind::grammar, (*grammar)->name(),
      grammar_to_json((*grammar)->spec()).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  if (record) record->grammar = *grammar;
  return record;
}

Expected<StoredResource> build_grammar(std::string_view document) {
  return grammar_record(load_grammar(document));
}

// The library prepared under the record's id (its content id): the canonical form is built once.
Expected<StoredResource> build_library(const nlohmann::json& json) {
  auto model = library_model_from_json(json);
  if (!model) return model.take_error();
  auto record = finish(ResourceKind::library, model->name, canonical_library_text(*model));
  if (record) record->library = primitives::prepare(std::move(model).value(), record->id);
  return record;
}

std::string etag_for(const StoredResource& r, bool text) {
  return "\"" + r.id + (text ? "-text" : "") + "\"";
}

// If-None-Match: a comma-separated list of entity tags (weak ones compare weakly), or "*".
bool none_match(const Request& request, const std::string& etag) {
  auto it = request.headers.find("if-none-match");
  if (it == request.headers.end()) return false;
  std::string_view list = it->second;
  while (!list.empty()) {
    const auto comma = list.find(',');
    auto tag = list.substr(0, comma);
    while (!tag.empty() && (tag.front() == ' ' || tag.front() == '\t')) tag.remove_prefix(1);
    while (!tag.empty() && (tag.back() == ' ' || tag.back() == '\t')) tag.remove_suffix(1);
    if (tag.starts_with("W/")) tag.remove_prefix(2);
    if (tag == "*" || tag == etag) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

std::string param(const Request& request, const char* name) {
  const auto it = request.params.find(name);
  return it == request.params.end() ? std::string() : it->second;
}

bool wants_text(const Request& request) {
  const auto& accept = request.accept;
  return accept.find("text/plain") != std::string::npos &&
         accept.find("application/json") == std::string::npos;
}

}  // namespace

Response missing_resource(const ResourceStore& store, ResourceKind kind, std::string_view id_or_name,
                          const std::string& request_id) {
  // A shared store that cannot be asked now does not know that the resource is absent: the client
  // retries (503 + Retry-After) instead of concluding from a 404 that the upload was lost.
  if (auto reachable = store.check(); !reachable) return problem(reachable.error(), request_id);
  return problem(404, "Not Found",
                 std::string("no ") + to_string(kind) + " with id or name '" + std::string(id_or_name) + "'",
                 {Problem{"", std::string("unknown ") + to_string(kind)}}, request_id);
}

std::string sha256_hex(std::string_view data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(data.data(), data.size(), digest, &length, EVP_sha256(), nullptr);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(length * 2);
  for (unsigned int i = 0; i < length; ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 15];
  }
  return out;
}

bool is_content_id(std::string_view text) {
  if (text.size() != 64) return false;
  for (char c : text)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

Expected<StoredResource> prepare_resource(ResourceKind kind, const Request& request) {
  if (kind == ResourceKind::grammar) {
    if (is_text_notation(request.content_type)) {
      if (request.body.size() > limits::kMaxBodyBytes)
        return Error{
            ErrorCode::limit_exceeded, "grammar larger than the limit", {Problem{"", "body too large"}}};
      return build_grammar(request.body);
    }
    auto json = json_upload(kind, request.body);
    if (!json) return json.take_error();
    return grammar_record(grammar_from_json(*json));  // the document read once, not dumped and read again
  }
  auto json = json_upload(kind, request.body);
  if (!json) return json.take_error();
  return build_library(*json);
}

Expected<StoredResource> load_resource(ResourceKind kind, const std::string& id,
                                       const std::string& canonical) {
  if (sha256_hex(canonical) != id)
    return Error{ErrorCode::internal, "stored content does not hash to its id " + id, {}};
  Expected<StoredResource> record = Error{ErrorCode::internal, "", {}};
  if (kind == ResourceKind::grammar) {
    record = build_grammar(canonical);
  } else {
    auto json = parse_json_body(canonical);
    if (!json) return json.take_error();
    record = build_library(*json);
  }
  if (!record) return record;
  if (record->id != id)
    return Error{ErrorCode::internal,
                 "stored " + std::string(to_string(kind)) + " " + id +
                     " no longer canonicalises to itself (format changed?)",
                 {}};
  return record;
}

nlohmann::json resource_json(const StoredResource& resource) {
  auto json = nlohmann::json::parse(resource.canonical, nullptr, false);
  if (!json.is_object()) json = nlohmann::json::object();
  json["id"] = resource.id;
  return json;
}

std::string resource_text(const StoredResource& resource) {
  // The canonical text is an object's dump, keys sorted: "id" goes before the first top-level key
  // that sorts after it. Found by a scan that skips strings and nested values; a key with an
  // escape (none of the canonical forms has one) takes the long way.
  const std::string& c = resource.canonical;
  const std::string member = "\"id\":\"" + resource.id + "\"";
  if (c.size() < 2 || c.front() != '{' || c.back() != '}') return resource_json(resource).dump();
  std::size_t i = 1;
  while (i < c.size() - 1) {
    // At a key.
    if (c[i] != '"') return resource_json(resource).dump();
    const std::size_t close = c.find('"', i + 1);
    if (close == std::string::npos) return resource_json(resource).dump();
    const std::string_view key(c.data() + i + 1, close - i - 1);
    if (key == "id" || key.find('\\') != std::string_view::npos) return resource_json(resource).dump();
    if (key > "id") return c.substr(0, i) + member + "," + c.substr(i);
    // Past the value: to the comma or the closing brace at depth 1.
    int depth = 0;
    bool in_string = false;
    for (i = close + 1; i < c.size(); ++i) {
      const char ch = c[i];
      if (in_string) {
        if (ch == '\\')
          ++i;
        else if (ch == '"')
          in_string = false;
      } else if (ch == '"') {
        in_string = true;
      } else if (ch == '{' || ch == '[') {
        ++depth;
      } else if (ch == '}' || ch == ']') {
        if (depth == 0) break;
        --depth;
      } else if (ch == ',' && depth == 0) {
        break;
      }
    }
    if (i >= c.size()) return resource_json(resource).dump();
    if (c[i] == '}') break;
    ++i;  // past the comma
  }
  return c.substr(0, c.size() - 1) + (c.size() > 2 ? "," : "") + member + "}";
}

nlohmann::json resource_summary(const StoredResource& resource) {
  return {{"id", resource.id},
          {"name", resource.name},
          {"url", std::string(collection_path(resource.kind)) + "/" + resource.id},
          {"created", resource.created},
          {"bytes", resource.canonical.size()}};
}

Response handle_upload(ResourceStore& store, ResourceKind kind, const Request& request) {
  auto record = prepare_resource(kind, request);
  if (!record) return problem(record.error(), request.request_id);
  auto outcome = store.put(std::move(*record));
  if (!outcome) return problem(outcome.error(), request.request_id);
  const auto& stored = *outcome->resource;
  Response r = json_response(outcome->created ? 201 : 200, resource_text(stored));
  r.headers.emplace_back("Location", std::string(collection_path(kind)) + "/" + stored.id);
  r.headers.emplace_back("ETag", etag_for(stored, false));
  return r;
}

Response handle_list(const ResourceStore& store, ResourceKind kind, const Request& request) {
  std::size_t limit = kDefaultPageSize;
  std::int64_t after = 0;
  std::vector<Problem> problems;
  if (auto it = request.query.find("limit"); it != request.query.end()) {
    const auto& v = it->second;
    std::size_t parsed = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), parsed);
    if (ec != std::errc() || end != v.data() + v.size() || parsed < 1 || parsed > limits::kMaxPageSize)
      problems.push_back(
          {"/query/limit", "limit must be an integer from 1 to " + std::to_string(limits::kMaxPageSize)});
    else
      limit = parsed;
  }
  if (auto it = request.query.find("cursor"); it != request.query.end()) {
    const auto& v = it->second;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), after);
    if (ec != std::errc() || end != v.data() + v.size() || after < 0)
      problems.push_back({"/query/cursor", "cursor must be a value from a previous page's \"next\""});
  }
  if (!problems.empty())
    return problem(400, "Bad Request", problems.front().message, problems, request.request_id);
  // A shared store that is away would list only what this replica holds: a partial page read as whole.
  if (auto reachable = store.check(); !reachable) return problem(reachable.error(), request.request_id);
  const auto page = store.list(kind, after, limit);
  nlohmann::json items = nlohmann::json::array();
  for (const auto& r : page.items) items.push_back(resource_summary(*r));
  nlohmann::json body = {{"items", std::move(items)}, {"next", nullptr}};
  Response r;
  if (page.next) {
    const auto cursor = std::to_string(*page.next);
    body["next"] = cursor;
    r.headers.emplace_back("Link", "<" + std::string(collection_path(kind)) + "?limit=" +
                                       std::to_string(limit) + "&cursor=" + cursor + ">; rel=\"next\"");
  }
  r.status = 200;
  r.body = body.dump();
  return r;
}

Response handle_get(const ResourceStore& store, ResourceKind kind, const Request& request) {
  const std::string id = param(request, "id");
  const auto resource = store.find(kind, id);
  if (!resource) return missing_resource(store, kind, id, request.request_id);
  const bool text = kind == ResourceKind::grammar && wants_text(request);
  const auto etag = etag_for(*resource, text);
  Response r;
  r.headers.emplace_back("ETag", etag);
  r.headers.emplace_back("Vary", "Accept");
  r.headers.emplace_back("Cache-Control", "no-cache");
  if (none_match(request, etag)) {
    r.status = 304;
    r.content_type.clear();
    return r;
  }
  r.status = 200;
  if (text) {
    r.content_type = "text/plain; charset=utf-8";
    r.body = grammar_to_text(resource->grammar->spec());
  } else {
    r.body = resource_text(*resource);
  }
  return r;
}

Response handle_delete(ResourceStore& store, ResourceKind kind, const Request& request) {
  const std::string id = param(request, "id");
  const auto resource = store.find(kind, id);
  if (!resource) return missing_resource(store, kind, id, request.request_id);
  auto removed = store.remove(kind, resource->id);
  if (!removed) return problem(removed.error(), request.request_id);
  if (!*removed) return missing_resource(store, kind, id, request.request_id);
  Response r;
  r.status = 204;
  r.content_type.clear();
  return r;
}

}  // namespace mpseq::api
