#include "api/json_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/compile.h>

#include <nlohmann/json.hpp>

namespace mpseq::api {

// fmt's "{}" (dragonbox, through fmt's public API) is std::to_chars's shortest text except where
// the two pick fixed or scientific notation differently; only those cases are rewritten.
// With n significant digits and exponent E (d.ddd × 10^E), to_chars takes fixed when it is no
// longer than scientific: always for 0 <= E < n - 1; for E < 0 when E >= -4 (E >= -3 if n = 1);
// fmt takes fixed for E in [-4, 16). So a non-integral value differs only at n = 1, E = -4, and an
// integral one gets this writer's own rule: ".0" after the fixed text, or scientific when that is
// strictly shorter (as before: to_chars's fixed text and ".0", or its scientific text).
// tests/api/json_number_test.cpp compares the result with that std::to_chars code.
void append_json_number(std::string& out, double d) {
  if (!std::isfinite(d)) {
    out += "null";
    return;
  }
  char buf[32];  // fmt's longest: "-1.2345678901234567e-308", "-0.00012345678901234567"
  char* end = fmt::format_to(buf, FMT_COMPILE("{}"), d);
  char* const s = buf + (buf[0] == '-');  // the magnitude's text
  const double a = std::fabs(d);
  const bool integral = a >= 0x1p52 || static_cast<double>(static_cast<std::int64_t>(a)) == a;
  if (!integral) {
    if (end - s == 6 && std::memcmp(s, "0.000", 5) == 0) {  // "0.0001" is "1e-04" for to_chars
      s[0] = s[5];
      end = std::copy_n("e-04", 4, s + 1);
    }
    out.append(buf, static_cast<std::size_t>(end - buf));
    return;
  }
  // Scientific lengths (without the sign) against the fixed text with ".0".
  const auto scientific_length = [](int n, int e) { return n + (n > 1 ? 1 : 0) + (e >= 100 ? 5 : 4); };
  if (a < 1e16) {
    // fmt wrote every digit, zeros padded ("1234500", "0"); below 10^16 those are the exact integer.
    const int length = static_cast<int>(end - s);
    int n = length;
    while (n > 1 && s[n - 1] == '0') --n;
    const int e = length - 1;
    if (length + 2 <= scientific_length(n, e)) {
      out.append(buf, static_cast<std::size_t>(end - buf));
      out += ".0";
      return;
    }
    out.append(buf, static_cast<std::size_t>(s + 1 - buf));  // "1e+03", "1.25e+15"
    if (n > 1) {
      out += '.';
      out.append(s + 1, static_cast<std::size_t>(n - 1));
    }
    out += "e+";
    out += static_cast<char>('0' + e / 10);
    out += static_cast<char>('0' + e % 10);
    return;
  }
  // fmt wrote scientific ("1.152921504606847e+18"); to_chars's fixed form is the exact integer
  // ("1152921504606846976"), taken with ".0" when no longer than this.
  const char* const mark = std::find(s, end, 'e');
  const int n = static_cast<int>(mark - s) - (mark - s > 1 ? 1 : 0);
  int e = 0;
  for (const char* p = mark + 2; p != end; ++p) e = e * 10 + (*p - '0');
  if (e + 1 + 2 <= scientific_length(n, e)) {  // e <= 19: below 10^20
    char* o = s;
    o = a < 0x1p64 ? std::to_chars(o, buf + sizeof buf, static_cast<std::uint64_t>(a)).ptr
                   : std::to_chars(o, buf + sizeof buf, a).ptr;  // exact there too
    end = std::copy_n(".0", 2, o);
  }
  out.append(buf, static_cast<std::size_t>(end - buf));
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
