#include "server/preload.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "api/problem.hpp"
#include "api/resource_handlers.hpp"
#include "server/logging.hpp"

namespace mpseq::server {
namespace {

std::optional<api::ResourceKind> preload_kind(const std::filesystem::path& file) {
  const auto name = file.filename().string();
  const auto ext = file.extension().string();
  if (ext == ".txt" || ext == ".grammar") return api::ResourceKind::grammar;
  if (ext == ".json" && name.starts_with("grammar")) return api::ResourceKind::grammar;
  if (ext == ".json" && name.starts_with("library")) return api::ResourceKind::library;
  return std::nullopt;
}

}  // namespace

void preload(api::ResourceStore& store, const std::string& dir) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_regular_file()) files.push_back(entry.path());
  if (ec) {
    log_event(spdlog::level::err, "preload directory unreadable", {{"dir", dir}, {"error", ec.message()}});
    return;
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    const auto kind = preload_kind(file);
    if (!kind) continue;
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    api::Request request;
    request.body = text.str();
    request.content_type = file.extension() == ".json" ? "application/json" : "text/plain";
    auto record = api::prepare_resource(*kind, request);
    if (!record) {
      log_event(spdlog::level::err, "preload failed",
                {{"file", file.string()},
                 {"error", record.error().message},
                 {"problems", api::problems_json(record.error().problems)}});
      continue;
    }
    auto outcome = store.put(std::move(*record));
    if (!outcome) {
      log_event(spdlog::level::err, "preload failed",
                {{"file", file.string()}, {"error", outcome.error().message}});
      continue;
    }
    log_event(spdlog::level::info, "preloaded",
              {{"file", file.string()},
               {"kind", api::to_string(*kind)},
               {"id", outcome->resource->id},
               {"name", outcome->resource->name},
               {"created", outcome->created}});
  }
}

}  // namespace mpseq::server
