#include "engine/grammar/text_source.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "engine/grammar/limits.hpp"

namespace mpseq::grammar {
namespace {

// Length of the valid UTF-8 sequence at s[i], or 0 when it is not one (overlong forms,
// surrogates and code points above U+10FFFF are invalid too).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n;
  std::uint32_t cp;
  if (c >= 0xC2 && c <= 0xDF)
    n = 2, cp = c & 0x1F;
  else if (c >= 0xE0 && c <= 0xEF)
    n = 3, cp = c & 0x0F;
  else if (c >= 0xF0 && c <= 0xF4)
    n = 4, cp = c & 0x07;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  return n;
}

// UTF-8 continuation bytes (10xxxxxx) in text[from, to): a column is the bytes before a place less
// these, plus one.
std::size_t continuations(std::string_view text, std::size_t from, std::size_t to) {
  std::size_t n = 0;
  for (std::size_t i = from; i < to; ++i) n += (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80;
  return n;
}

std::string line_column(std::size_t line, std::size_t column) {
  return std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace

std::string location(const SourceLine& line, std::size_t byte_offset) {
  const std::size_t at = std::min(byte_offset, line.text.size());
  return line_column(line.number, at + 1 - continuations(line.text, 0, at));
}

SourceText::SourceText(std::string_view document, std::vector<SourceLine> lines)
    : document_(document), lines_(std::move(lines)) {
  continuations_.reserve(document_.size() / kBlock + 1);
  std::size_t before = 0;
  for (std::size_t start = 0; start <= document_.size(); start += kBlock) {
    continuations_.push_back(static_cast<std::uint32_t>(before));
    before += continuations(document_, start, std::min(start + kBlock, document_.size()));
  }
}

std::size_t SourceText::continuations_before(std::size_t document_offset) const {
  const std::size_t block = document_offset / kBlock;
  return continuations_[block] + continuations(document_, block * kBlock, document_offset);
}

std::string SourceText::location(const SourceLine& line, std::size_t byte_offset) const {
  const std::size_t at = std::min(byte_offset, line.text.size());
  const auto start = static_cast<std::size_t>(line.text.data() - document_.data());
  return line_column(line.number, at + 1 - (continuations_before(start + at) - continuations_before(start)));
}

std::string character_at(std::string_view text, std::size_t byte_offset) {
  if (byte_offset >= text.size()) return "end of line";
  std::size_t n = utf8_length(text, byte_offset);
  return std::string(text.substr(byte_offset, n == 0 ? 1 : n));
}

Expected<void> check_document_size(std::size_t bytes, const std::string& where) {
  if (bytes <= limits::kMaxDocumentBytes) return {};
  return Error{ErrorCode::limit_exceeded,
               "the grammar is " + std::to_string(bytes) + " bytes; the limit is " +
                   std::to_string(limits::kMaxDocumentBytes) + " bytes (8 MiB)",
               {Problem{where, "document larger than 8 MiB"}}};
}

Expected<SourceText> split_source(std::string_view document) {
  if (auto size = check_document_size(document.size(), "1:1"); !size) return size.error();
  if (document.substr(0, 3) == "\xEF\xBB\xBF") document.remove_prefix(3);

  std::vector<SourceLine> lines;
  // One allocation: 8 MiB of line breaks are 8 million lines, and growing the vector to them took
  // 23 reallocations into fresh memory, half the time of reading such a document.
  lines.reserve(static_cast<std::size_t>(std::count(document.begin(), document.end(), '\n')) + 1);
  std::vector<Problem> problems;
  bool too_long = false;
  std::size_t start = 0;
  std::size_t number = 1;
  while (start <= document.size()) {
    std::size_t end = document.find('\n', start);
    if (end == std::string_view::npos) end = document.size();
    std::string_view text = document.substr(start, end - start);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    SourceLine line{number, text};
    if (text.size() > limits::kMaxLineBytes) {
      problems.push_back({location(line, limits::kMaxLineBytes),
                          "line is longer than " + std::to_string(limits::kMaxLineBytes) + " bytes"});
      too_long = true;
    } else {
      for (std::size_t i = 0; i < text.size();) {
        std::size_t n = utf8_length(text, i);
        if (n == 0) {
          char hex[8];
          std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[i]));
          problems.push_back({location(line, i), std::string("byte ") + hex + " is not valid UTF-8"});
          ++i;
          continue;
        }
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (n == 1 && (c < 0x20 || c == 0x7F) && c != '\t') {
          char hex[8];
          std::snprintf(hex, sizeof hex, "0x%02X", c);
          problems.push_back(
              {location(line, i), std::string("control character ") + hex + " is not allowed"});
        }
        i += n;
      }
    }
    if (problems.size() >= limits::kMaxProblems) break;
    lines.push_back(line);
    if (end == document.size()) break;
    start = end + 1;
    ++number;
  }
  if (!problems.empty()) {
    const auto code = too_long ? ErrorCode::limit_exceeded : ErrorCode::invalid_input;
    std::string message = problems.size() == 1
                              ? problems.front().where + ": " + problems.front().message
                              : "the grammar text has " + std::to_string(problems.size()) +
                                    " encoding problems, the first at " + problems.front().where;
    return Error{code, std::move(message), std::move(problems)};
  }
  return SourceText(document, std::move(lines));
}

}  // namespace mpseq::grammar
