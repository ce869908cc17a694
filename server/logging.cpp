#include "server/logging.hpp"

#include <algorithm>
#include <atomic>

#include <spdlog/sinks/stdout_sinks.h>

namespace mpseq::server {

std::shared_ptr<spdlog::logger> json_logger() {
  static const std::shared_ptr<spdlog::logger> logger = [] {
    auto sink = std::make_shared<spdlog::sinks::stdout_sink_mt>();
    auto l = std::make_shared<spdlog::logger>("mpseq", sink);
    // The message is the rest of a JSON object; time in UTC with milliseconds.
    l->set_pattern(R"({"ts":"%Y-%m-%dT%H:%M:%S.%eZ","level":"%l",%v})", spdlog::pattern_time_type::utc);
    l->flush_on(spdlog::level::trace);  // line by line: a supervisor (or test) reads it as it comes
    return l;
  }();
  return logger;
}

namespace {
std::atomic<int> configured_level{spdlog::level::info};
}

// The logger itself passes everything from info up; log_event applies the configured level, so
// log_lifecycle can write its lines at info under a stricter one.
void set_log_level(std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  configured_level = parsed;
  json_logger()->set_level(std::min(parsed, spdlog::level::info));
}

static void write_event(spdlog::level::level_enum level, std::string_view msg, const nlohmann::json& fields) {
  nlohmann::json object = fields.is_object() ? fields : nlohmann::json::object();
  object["msg"] = msg;
  auto text = object.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // Drop the braces: the pattern supplies them around time and level.
  json_logger()->log(level, "{}", std::string_view(text).substr(1, text.size() - 2));
}

void log_lifecycle(std::string_view msg, const nlohmann::json& fields) {
  if (configured_level == spdlog::level::off) return;
  write_event(spdlog::level::info, msg, fields);
}

bool log_enabled(spdlog::level::level_enum level) {
  return level >= configured_level && configured_level != spdlog::level::off;
}

void log_event(spdlog::level::level_enum level, std::string_view msg, const nlohmann::json& fields) {
  if (!log_enabled(level)) return;
  write_event(level, msg, fields);
}

}  // namespace mpseq::server
