// valijson reports errors by exception only when asked; otherwise it aborts.
#define VALIJSON_USE_EXCEPTIONS 1
#include "api/schema_validation.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "api/schema_registry.hpp"

namespace mpseq::api {
namespace {

// valijson's remote-document hooks are plain function pointers: they serve the embedded files.
const nlohmann::json* fetch_embedded(const std::string& uri) {
  std::string file = uri;
  if (const auto slash = file.find_last_of('/'); slash != std::string::npos) file = file.substr(slash + 1);
  const auto text = embedded_schema(file);
  if (!text) return nullptr;
  return new nlohmann::json(nlohmann::json::parse(*text));
}

void free_embedded(const nlohmann::json* doc) { delete doc; }

struct CompiledSchemas {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const valijson::Schema>, std::less<>> by_file;
};

CompiledSchemas& compiled() {
  static CompiledSchemas instance;
  return instance;
}

// Parsed on first use and kept: a valijson::Schema is read-only during validation.
Expected<std::shared_ptr<const valijson::Schema>> schema_for(std::string_view file) {
  auto& cache = compiled();
  std::lock_guard lock(cache.mutex);
  if (auto it = cache.by_file.find(file); it != cache.by_file.end()) return it->second;
  const auto text = embedded_schema(file);
  if (!text) return Error{ErrorCode::internal, "no schema named " + std::string(file), {}};
  try {
    const auto document = nlohmann::json::parse(*text);
    auto schema = std::make_shared<valijson::Schema>();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(document);
    parser.populateSchema(adapter, *schema, fetch_embedded, free_embedded);
    cache.by_file.emplace(std::string(file), schema);
    return std::shared_ptr<const valijson::Schema>(schema);
  } catch (const std::exception& e) {
    return Error{ErrorCode::internal, "schema " + std::string(file) + " is broken: " + e.what(), {}};
  }
}

// valijson names places as "<root>", "[rules]", "[3]"; a JSON pointer is "/rules/3".
std::string to_pointer(const std::vector<std::string>& context) {
  std::string pointer;
  for (const auto& part : context) {
    if (part == "<root>") continue;
    std::string token = part;
    if (token.size() >= 2 && token.front() == '[' && token.back() == ']') token = token.substr(1, token.size() - 2);
    if (token.size() >= 2 && token.front() == '"' && token.back() == '"') token = token.substr(1, token.size() - 2);
    std::string escaped;
    for (char c : token) {
      if (c == '~') escaped += "~0";
      else if (c == '/') escaped += "~1";
      else escaped += c;
    }
    pointer += "/" + escaped;
  }
  return pointer;
}

}  // namespace

Expected<void> validate_against_schema(std::string_view schema_file, const nlohmann::json& document) {
  auto schema = schema_for(schema_file);
  if (!schema) return schema.take_error();
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(document);
  bool ok = false;
  try {
    ok = validator.validate(**schema, adapter, &results);
  } catch (const std::exception&) {
    return Error{ErrorCode::internal, "schema validation failed unexpectedly", {}};
  }
  if (ok) return {};
  // valijson reports a failing oneOf/allOf parent after its children; keep the most specific
  // message per place, and at most a bounded number, so a huge wrong body gives a readable answer.
  std::vector<Problem> problems;
  std::map<std::string, bool> seen;
  valijson::ValidationResults::Error error;
  constexpr std::size_t kMaxProblems = 100;
  while (results.popError(error) && problems.size() < kMaxProblems) {
    auto pointer = to_pointer(error.context);
    if (seen.count(pointer + "\n" + error.description)) continue;
    seen[pointer + "\n" + error.description] = true;
    problems.push_back(Problem{pointer, error.description});
  }
  std::string summary = "the body does not match the schema " + std::string(schema_file);
  if (!problems.empty())
    summary += ": " + (problems.front().where.empty() ? "" : problems.front().where + ": ") + problems.front().message;
  return Error{ErrorCode::invalid_input, std::move(summary), std::move(problems)};
}

Expected<void> check_embedded_schemas() {
  for (const auto& s : embedded_schemas()) {
    if (s.file == "openapi.json") continue;  // OpenAPI, not a JSON Schema
    auto schema = schema_for(s.file);
    if (!schema) return schema.take_error();
  }
  return {};
}

}  // namespace mpseq::api
