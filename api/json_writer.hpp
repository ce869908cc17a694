#pragma once
// JSON text written straight from engine types, without building a nlohmann::json tree first.
// The sequence response (~2000 trajectory doubles in a tic-tac-toe move) cost four times its
// evaluation when built as a tree and dumped: the tree's allocations and grisu2 dominated.
//
// The writer is flat (no recursion, no stack): callers nest begin/end themselves, iteratively where
// the nesting follows data (parse trees of 10 000+ levels). Object members come out in the order
// written; callers that must match nlohmann's default std::map write them sorted.
#include <charconv>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mpseq::api {

class ArrayTextCache;

class JsonWriter {
 public:
  JsonWriter() = default;
  explicit JsonWriter(std::size_t reserve) { out_.reserve(reserve); }
  // Room for `more` bytes beyond what is written.
  void reserve(std::size_t more) { out_.reserve(out_.size() + more); }

  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }
  // A member name; the next call writes its value.
  void key(std::string_view name);

  void null();
  void value(bool b);
  void value(double d);
  void value(std::string_view s);
  void value(const char* s) { value(std::string_view(s)); }
  void value(const std::string& s) { value(std::string_view(s)); }
  template <std::integral T>
    requires(!std::same_as<T, bool>)
  void value(T v) {
    separate();
    char buf[24];
    out_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  }
  // An array of doubles, [a,b,...], each as append_json_number writes it.
  void numbers(const double* values, std::size_t n);
  // The same array, its text from `cache` when these exact numbers were written before.
  void numbers(const double* values, std::size_t n, ArrayTextCache& cache);
  // A complete JSON value already written as text (e.g. by another JsonWriter).
  void raw(std::string_view text);

  const std::string& text() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  void separate() {
    if (comma_) out_ += ',';
    comma_ = true;
  }
  void open(char c) {
    separate();
    out_ += c;
    comma_ = false;
  }
  void close(char c) {
    out_ += c;
    comma_ = true;
  }

  std::string out_;
  bool comma_ = false;  // a value was written at this level: the next one needs a ','
};

// A double as JSON text, appended: the shortest text that reads back as the same bits, byte for
// byte what std::to_chars writes, with ".0" when it has neither '.' nor an exponent so it stays a
// floating-point number, as nlohmann's dump() does; NaN and ±inf as null, as dump() does. The
// digits may differ from dump()'s grisu2 output (where the exponent form starts, and rarely a last
// digit where grisu2 is not shortest): the text differs, the value parsed back is the same, bit for
// bit. Written with fmt's dragonbox: ~18 % less time per number than with std::to_chars
// (BM_JsonNumber), a little from fmt, most from integral values needing no second conversion.
void append_json_number(std::string& out, double d);

// The longest number text write_json_number writes ("-1.2345678901234567e-308" is 24), with room.
inline constexpr std::size_t kJsonNumberRoom = 32;
// The same text written at `out`, which has kJsonNumberRoom bytes of room; returns its end.
char* write_json_number(char* out, double d);
// An array of doubles appended as "[a,b,...]", each number as append_json_number writes it.
void append_json_numbers(std::string& out, const double* values, std::size_t n);

// A string as a JSON string literal, appended: the same text as nlohmann's dump() with
// error_handler_t::replace (escapes as dump() writes them, invalid UTF-8 replaced by U+FFFD).
void append_json_string(std::string& out, std::string_view s);

}  // namespace mpseq::api
