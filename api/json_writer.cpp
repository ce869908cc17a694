#include "api/json_writer.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace mpseq::api {

void append_json_number(std::string& out, double d) {
  if (!std::isfinite(d)) {
    out += "null";
    return;
  }
  char buf[32];  // the longest shortest form is 24 characters ("-2.2250738585072014e-308")
  const char* end = std::to_chars(buf, buf + sizeof buf, d).ptr;
  const std::string_view text(buf, static_cast<std::size_t>(end - buf));
  out += text;
  if (text.find_first_of(".e") == std::string_view::npos) out += ".0";
}

void append_json_string(std::string& out, std::string_view s) {
  // Names, labels and keys are plain ASCII nearly always: copied as they are. Anything else (escapes,
  // UTF-8 to check) goes through nlohmann's own serializer, so the text is exactly dump()'s.
  bool plain = true;
  for (const char c : s)
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') {
      plain = false;
      break;
    }
  if (plain) {
    out += '"';
    out += s;
    out += '"';
    return;
  }
  nlohmann::detail::serializer<nlohmann::json> serializer(nlohmann::detail::output_adapter<char>(out), ' ',
                                                          nlohmann::json::error_handler_t::replace);
  serializer.dump(nlohmann::json(std::string(s)), false, false, 0);
}

void JsonWriter::key(std::string_view name) {
  separate();
  append_json_string(out_, name);
  out_ += ':';
  comma_ = false;
}

void JsonWriter::null() {
  separate();
  out_ += "null";
}

void JsonWriter::value(bool b) {
  separate();
  out_ += b ? "true" : "false";
}

void JsonWriter::value(double d) {
  separate();
  append_json_number(out_, d);
}

void JsonWriter::value(std::string_view s) {
  separate();
  append_json_string(out_, s);
}

void JsonWriter::raw(std::string_view text) {
  separate();
  out_ += text;
}

}  // namespace mpseq::api
