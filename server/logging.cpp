#include "server/logging.hpp"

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

void set_log_level(std::string_view level) { json_logger()->set_level(spdlog::level::from_str(std::string(level))); }

void log_event(spdlog::level::level_enum level, std::string_view msg, const nlohmann::json& fields) {
  auto logger = json_logger();
  if (!logger->should_log(level)) return;
  nlohmann::json object = fields.is_object() ? fields : nlohmann::json::object();
  object["msg"] = msg;
  auto text = object.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // Drop the braces: the pattern supplies them around time and level.
  logger->log(level, "{}", std::string_view(text).substr(1, text.size() - 2));
}

}  // namespace mpseq::server
