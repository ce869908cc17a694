#include "api/json_writer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/compile.h>

#include <nlohmann/json.hpp>

#include "api/array_text_cache.hpp"

namespace mpseq::api {

// fmt's "{}" (dragonbox, through fmt's public API) is std::to_chars's shortest text except where
// the two pick fixed or scientific notation differently; only those cases are rewritten.
// With n significant digits and exponent E (d.ddd × 10^E), to_chars takes fixed when it is no
// longer than scientific: always for 0 <= E < n - 1; for E < 0 when E >= -4 (E >= -3 if n = 1);
// fmt takes fixed for E in [-4, 16). So a non-integral value differs only at n = 1, E = -4, and an
// integral one gets this writer's own rule: ".0" after the fixed text, or scientific when that is
// strictly shorter (the same text as to_chars's fixed text and ".0", or its scientific text).
// tests/api/json_number_test.cpp compares the result with that std::to_chars code.
//
// Non-integral values (every trajectory sample) and integral ones below 10^15 skip fmt's layout
// code (its padding, grouping and locale hooks took more time than the digits): dragonbox's
// shortest digits are laid out here by the same rule. The digits come from
// fmt::detail::dragonbox::to_decimal, an exported function of the shared library that fmt 9 and 10 declare
// alike; other versions take fmt's public "{}" for every number.
namespace {

#if FMT_VERSION >= 90000 && FMT_VERSION < 110000
constexpr bool kOwnLayout = true;

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Writes the two digits of v < 100 at p.
inline void two_digits(char* p, std::uint32_t v) {
  std::memcpy(p, kDigitPairs + 2 * v, 2);
}

// Writes the eight digits of v < 10^8 at p, leading zeros included: two independent halves, so the
// divisions do not wait on each other.
inline void eight_digits(char* p, std::uint32_t v) {
  const std::uint32_t high = v / 10000;
  const std::uint32_t low = v % 10000;
  two_digits(p, high / 100);
  two_digits(p + 2, high % 100);
  two_digits(p + 4, low / 100);
  two_digits(p + 6, low % 100);
}

constexpr std::uint64_t kPowersOfTen[] = {1,
                                          10,
                                          100,
                                          1000,
                                          10000,
                                          100000,
                                          1000000,
                                          10000000,
                                          100000000,
                                          1000000000,
                                          10000000000,
                                          100000000000,
                                          1000000000000,
                                          10000000000000,
                                          100000000000000,
                                          1000000000000000,
                                          10000000000000000,
                                          100000000000000000,
                                          1000000000000000000,
                                          10000000000000000000U};

// The number of decimal digits of v > 0: log10 from the bit length, then one comparison.
inline int digit_count(std::uint64_t v) {
  const int bits = 64 - std::countl_zero(v);
  const int guess = (bits * 1233) >> 12;  // floor(bits × log10(2)), at most one too small
  return guess + (v >= kPowersOfTen[guess] ? 1 : 0);
}

// Writes the n decimal digits of v at p (v < 10^n, n <= 20).
inline void write_digits(char* p, std::uint64_t v, int n) {
  char* end = p + n;
  while (v >= 100000000) {
    end -= 8;
    eight_digits(end, static_cast<std::uint32_t>(v % 100000000));
    v /= 100000000;
  }
  auto small = static_cast<std::uint32_t>(v);
  while (small >= 100) {
    end -= 2;
    two_digits(end, small % 100);
    small /= 100;
  }
  if (small >= 10)
    two_digits(end - 2, small);
  else
    end[-1] = static_cast<char>('0' + small);
}

// "e-05", "e+14", "e-324".
inline char* write_exponent(char* o, char sign, int magnitude) {
  o[0] = 'e';
  o[1] = sign;
  o += 2;
  if (magnitude >= 100) *o++ = static_cast<char>('0' + magnitude / 100);
  two_digits(o, static_cast<std::uint32_t>(magnitude % 100));
  return o + 2;
}

// d.ddd from the n digits v (n >= 1): the first digit, and the point only when more follow.
inline char* write_mantissa(char* o, std::uint64_t v, int n) {
  write_digits(o + 1, v, n);
  o[0] = o[1];
  if (n == 1) return o + 1;
  o[1] = '.';
  return o + n + 1;
}

// A finite, non-zero, non-integral magnitude a, with to_chars's choice of fixed or scientific
// (see above: fixed for E >= 0, and for E >= -4 unless n = 1 at E = -4).
char* write_non_integral(char* o, bool negative, double a) {
  auto decimal = fmt::detail::dragonbox::to_decimal(a);
  std::uint64_t significand = decimal.significand;
  int exponent = decimal.exponent;
  while (significand % 10 == 0) {  // dragonbox removes them already; kept cheap and certain
    significand /= 10;
    ++exponent;
  }
  const int n = digit_count(significand);
  const int e = n - 1 + exponent;  // d.ddd × 10^e

  if (negative) *o++ = '-';
  if (e >= 0) {  // "12.375": the value is not integral, so digits follow the point (e < 16)
    write_digits(o + 1, significand, n);
    for (int i = 0; i <= e; ++i) o[i] = o[i + 1];
    o[e + 1] = '.';
    o += n + 1;
  } else if (e >= -3 || (e == -4 && n > 1)) {  // "0.00012"
    std::memcpy(o, "0.000", 5);
    o += 1 - e;
    write_digits(o, significand, n);
    o += n;
  } else {  // "1.2e-05", "5e-324"
    o = write_mantissa(o, significand, n);
    o = write_exponent(o, '-', -e);
  }
  return o;
}

// An integral magnitude v < 10^15: its digits and ".0" ("100.0"), or scientific when strictly
// shorter ("1e+03", "1.25e+14").
char* write_small_integral(char* o, bool negative, std::uint64_t v) {
  if (negative) *o++ = '-';
  if (v == 0) {
    std::memcpy(o, "0.0", 3);
    return o + 3;
  }
  const int length = digit_count(v);
  int n = length;  // significant digits
  std::uint64_t significant = v;
  while (significant % 10 == 0) {
    significant /= 10;
    --n;
  }
  if (length + 2 <= n + (n > 1 ? 1 : 0) + 4) {
    write_digits(o, v, length);
    std::memcpy(o + length, ".0", 2);
    o += length + 2;
  } else {
    o = write_mantissa(o, significant, n);
    o = write_exponent(o, '+', length - 1);
  }
  return o;
}
#else
constexpr bool kOwnLayout = false;
char* write_non_integral(char* o, bool, double) {
  return o;
}
char* write_small_integral(char* o, bool, std::uint64_t) {
  return o;
}
#endif

}  // namespace

char* write_json_number(char* o, double d) {
  if (!std::isfinite(d)) {
    std::memcpy(o, "null", 4);
    return o + 4;
  }
  const double a = std::fabs(d);
  const bool integral = a >= 0x1p52 || static_cast<double>(static_cast<std::int64_t>(a)) == a;
  if constexpr (kOwnLayout) {
    if (!integral) return write_non_integral(o, std::signbit(d), a);
    if (a < 1e15) return write_small_integral(o, std::signbit(d), static_cast<std::uint64_t>(a));
  }
  // fmt's "{}" and the rewrites: every number without the own layout, the large integers with it.
  char buf[32];  // fmt's longest: "-1.2345678901234567e-308", "-0.00012345678901234567"
  char* end = fmt::format_to(buf, FMT_COMPILE("{}"), d);
  char* const s = buf + (buf[0] == '-');  // the magnitude's text
  const auto copy = [&o](const char* from, std::size_t n) {
    std::memcpy(o, from, n);
    o += n;
  };
  if (!integral) {
    if (end - s == 6 && std::memcmp(s, "0.000", 5) == 0) {  // "0.0001" is "1e-04" for to_chars
      s[0] = s[5];
      end = std::copy_n("e-04", 4, s + 1);
    }
    copy(buf, static_cast<std::size_t>(end - buf));
    return o;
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
      copy(buf, static_cast<std::size_t>(end - buf));
      copy(".0", 2);
      return o;
    }
    copy(buf, static_cast<std::size_t>(s + 1 - buf));  // "1e+03", "1.25e+15"
    if (n > 1) {
      copy(".", 1);
      copy(s + 1, static_cast<std::size_t>(n - 1));
    }
    const char exponent[4] = {'e', '+', static_cast<char>('0' + e / 10), static_cast<char>('0' + e % 10)};
    copy(exponent, 4);
    return o;
  }
  // fmt wrote scientific ("1.152921504606847e+18"); to_chars's fixed form is the exact integer
  // ("1152921504606846976"), taken with ".0" when no longer than this.
  const char* const mark = std::find(s, end, 'e');
  const int n = static_cast<int>(mark - s) - (mark - s > 1 ? 1 : 0);
  int e = 0;
  for (const char* p = mark + 2; p != end; ++p) e = e * 10 + (*p - '0');
  if (e + 1 + 2 <= scientific_length(n, e)) {  // e <= 19: below 10^20
    char* t = s;
    t = a < 0x1p64 ? std::to_chars(t, buf + sizeof buf, static_cast<std::uint64_t>(a)).ptr
                   : std::to_chars(t, buf + sizeof buf, a).ptr;  // exact there too
    end = std::copy_n(".0", 2, t);
  }
  copy(buf, static_cast<std::size_t>(end - buf));
  return o;
}

void append_json_number(std::string& out, double d) {
  char text[kJsonNumberRoom];
  out.append(text, static_cast<std::size_t>(write_json_number(text, d) - text));
}

void append_json_numbers(std::string& out, const double* values, std::size_t n) {
  // One resize for the whole array, the text written in place, then cut to its length: no
  // per-number append (its capacity check and copy would be a sixth of a number's cost).
  const std::size_t start = out.size();
  out.resize(start + 2 + n * (kJsonNumberRoom + 1));
  char* const begin = out.data() + start;
  char* o = begin;
  *o++ = '[';
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) *o++ = ',';
    o = write_json_number(o, values[i]);
  }
  *o++ = ']';
  out.resize(start + static_cast<std::size_t>(o - begin));
}

namespace {

// Printable ASCII without '"' or '\\': written as it is (names, labels and keys nearly always are).
bool plain(std::string_view s) {
  for (const char c : s)
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') return false;
  return true;
}

// A plain string of at most kShort bytes, with the separator before it and `after` (':' for a key,
// or nothing) in one append: the separate appends of each piece cost more than the copy.
constexpr std::size_t kShort = 56;
void append_short(std::string& out, bool comma, std::string_view s, bool colon) {
  char text[kShort + 4];
  char* o = text;
  *o = ',';
  o += comma ? 1 : 0;
  *o++ = '"';
  std::memcpy(o, s.data(), s.size());
  o += s.size();
  *o++ = '"';
  *o = ':';
  o += colon ? 1 : 0;
  out.append(text, static_cast<std::size_t>(o - text));
}

}  // namespace

void append_json_string(std::string& out, std::string_view s) {
  // Anything not plain (escapes, UTF-8 to check) goes through nlohmann's own serializer, so the
  // text is exactly dump()'s.
  if (plain(s)) {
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
  if (name.size() <= kShort && plain(name)) {
    append_short(out_, comma_, name, true);
  } else {
    separate();
    append_json_string(out_, name);
    out_ += ':';
  }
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
  if (s.size() <= kShort && plain(s)) {
    append_short(out_, comma_, s, false);
    comma_ = true;
    return;
  }
  separate();
  append_json_string(out_, s);
}

void JsonWriter::numbers(const double* values, std::size_t n) {
  separate();
  append_json_numbers(out_, values, n);
}

void JsonWriter::numbers(const double* values, std::size_t n, ArrayTextCache& cache) {
  separate();
  cache.append(out_, values, n);
}

void JsonWriter::raw(std::string_view text) {
  separate();
  out_ += text;
}

}  // namespace mpseq::api
