#include "api/json_body.hpp"

#include <string>

namespace mpseq::api {

Expected<nlohmann::json> parse_json_body(std::string_view body) {
  if (body.size() > kMaxBodyBytes)
    return Error{ErrorCode::limit_exceeded,
                 "body of " + std::to_string(body.size()) + " bytes exceeds the limit of " +
                     std::to_string(kMaxBodyBytes) + " bytes",
                 {Problem{"", "body too large"}}};
  int depth = 0;
  bool too_deep = false;
  auto guard = [&](int d, nlohmann::json::parse_event_t event, nlohmann::json&) {
    if (event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) {
      depth = d;
      if (d >= kMaxJsonDepth) too_deep = true;
    }
    return !too_deep;
  };
  try {
    auto json = nlohmann::json::parse(body.begin(), body.end(), guard, /*allow_exceptions=*/true);
    if (too_deep)
      return Error{ErrorCode::limit_exceeded,
                   "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels",
                   {Problem{"", "nesting too deep"}}};
    return json;
  } catch (const nlohmann::json::parse_error& e) {
    if (too_deep)
      return Error{ErrorCode::limit_exceeded,
                   "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels",
                   {Problem{"", "nesting too deep"}}};
    Error error = Error::at("", std::string("malformed JSON at byte ") + std::to_string(e.byte) + ": " +
                                    (e.id == 101 ? "syntax error" : "parse error"));
    error.code = ErrorCode::malformed;
    return error;
  } catch (const nlohmann::json::exception& e) {
    Error error = Error::at("", std::string("malformed JSON: ") + e.what());
    error.code = ErrorCode::malformed;
    return error;
  }
  (void)depth;
}

static std::string escape_token(std::string_view token) {
  std::string out;
  for (char c : token) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string pointer_append(std::string_view base, std::string_view token) {
  return std::string(base) + "/" + escape_token(token);
}

std::string pointer_append(std::string_view base, std::size_t index) {
  return std::string(base) + "/" + std::to_string(index);
}

}  // namespace mpseq::api
