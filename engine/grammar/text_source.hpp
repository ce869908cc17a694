#pragma once
// A grammar document as lines, checked before any parsing: within the size limits, valid UTF-8,
// no control characters. Shared by the text notation and the NLTK import.
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"

namespace mpseq::grammar {

struct SourceLine {
  std::size_t number = 0;  // 1-based
  std::string_view text;   // without the line break (and without a trailing '\r')
};

// Splits `document` into lines after skipping a UTF-8 byte-order mark. Fails with located problems
// (line:column) on invalid UTF-8, control characters other than tab, lines longer than
// limits::kMaxLineBytes, or a document over limits::kMaxDocumentBytes.
Expected<std::vector<SourceLine>> split_source(std::string_view document);

// "line:column", the column counted in characters (UTF-8 code points) from 1.
std::string location(const SourceLine& line, std::size_t byte_offset);

// location() for the many places of one line a reader names (every symbol's), each counted on
// from the place asked before it, forwards or backwards, rather than from the line's start: a long
// line costs its length, not its length times its symbols.
class LineLocator {
 public:
  LineLocator() = default;
  explicit LineLocator(const SourceLine& line) : number_(line.number), text_(line.text) {}
  std::string operator()(std::size_t byte_offset);

 private:
  std::size_t number_ = 0;
  std::string_view text_;
  std::size_t offset_ = 0;  // the bytes before it are counted
  std::size_t column_ = 1;  // the column at offset_
};

// The character (a whole UTF-8 sequence) at byte_offset, for messages.
std::string character_at(std::string_view text, std::size_t byte_offset);

}  // namespace mpseq::grammar
