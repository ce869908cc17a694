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
  if (text.find_first_of(".e") != std::string_view::npos) {
    out += text;
    return;
  }
  // An integral value. Fixed notation spells out every digit ("852273870066328272896"): the
  // exponent form is taken when it is shorter than that with ".0".
  char sci[32];
  const char* sci_end = std::to_chars(sci, sci + sizeof sci, d, std::chars_format::scientific).ptr;
  if (sci_end - sci < end - buf + 2) {
    out.append(sci, static_cast<std::size_t>(sci_end - sci));
    return;
  }
  out += text;
  out += ".0";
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
