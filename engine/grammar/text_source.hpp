#pragma once
// A grammar document as lines, checked before any parsing: within the size limits, valid UTF-8,
// no control characters. Shared by the text notation and the NLTK import.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"

namespace mpseq::grammar {

struct SourceLine {
  std::size_t number = 0;  // 1-based
  std::string_view text;   // without the line break (and without a trailing '\r')
};

// "line:column", the column counted in characters (UTF-8 code points) from 1: the line's
// characters before byte_offset, counted from its start.
std::string location(const SourceLine& line, std::size_t byte_offset);

// A document's lines, with the table that names any place of them: the UTF-8 continuation bytes
// before every kBlock-th byte of the document, counted once when the document is split. A reader
// names every symbol's place, so location() here costs at most two blocks of counting wherever the
// place lies (a long line costs its length, not its length times its symbols), from a const text.
class SourceText {
 public:
  const std::vector<SourceLine>& lines() const { return lines_; }
  std::vector<SourceLine>::const_iterator begin() const { return lines_.begin(); }
  std::vector<SourceLine>::const_iterator end() const { return lines_.end(); }

  // The same "line:column" as the free location(), for one of this text's lines.
  std::string location(const SourceLine& line, std::size_t byte_offset) const;

 private:
  friend Expected<SourceText> split_source(std::string_view document);
  static constexpr std::size_t kBlock = 32;
  SourceText(std::string_view document, std::vector<SourceLine> lines);
  std::size_t continuations_before(std::size_t document_offset) const;

  std::string_view document_;
  std::vector<SourceLine> lines_;
  std::vector<std::uint32_t> continuations_;  // [k]: continuation bytes before byte k * kBlock
};

// Refuses a grammar document of more than limits::kMaxDocumentBytes (limit_exceeded, at `where`):
// the only check of that limit, which split_source and the JSON form's reader call before reading.
Expected<void> check_document_size(std::size_t bytes, const std::string& where);

// Splits `document` into lines after skipping a UTF-8 byte-order mark. Fails with located problems
// (line:column) on invalid UTF-8, control characters other than tab, lines longer than
// limits::kMaxLineBytes, or a document over limits::kMaxDocumentBytes.
Expected<SourceText> split_source(std::string_view document);

// The character (a whole UTF-8 sequence) at byte_offset, for messages.
std::string character_at(std::string_view text, std::size_t byte_offset);

}  // namespace mpseq::grammar
