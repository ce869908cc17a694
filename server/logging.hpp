#pragma once
// Structured logs: one JSON object per line on stdout (spdlog), with time and level, so a log
// collector needs no parsing rules. Request lines carry id, method, route, status and duration —
// never bodies or tokens.
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace mpseq::server {

// The process-wide JSON logger ("mpseq"), created on first use.
std::shared_ptr<spdlog::logger> json_logger();
void set_log_level(std::string_view level);

// Logs `fields` (an object) with "msg" at `level`.
void log_event(spdlog::level::level_enum level, std::string_view msg, const nlohmann::json& fields = nlohmann::json::object());
// Whether log_event writes at this level: a caller on every request checks before it builds fields.
bool log_enabled(spdlog::level::level_enum level);

// The lifecycle lines (config, listening, ready, draining, stopped) at info whatever the configured
// level, except "off": supervisors and scripts wait for "ready" even when requests log at warn.
void log_lifecycle(std::string_view msg, const nlohmann::json& fields = nlohmann::json::object());

}  // namespace mpseq::server
