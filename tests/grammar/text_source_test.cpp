// A grammar document as lines: every place of every line is named line:column, the column counted
// in characters, the same from the text's table as counted from the line's start.
#include "engine/grammar/text_source.hpp"

#include "engine/grammar/limits.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace mpseq::grammar {
namespace {

// Lines built from characters of 1 to 4 bytes, so the test knows each character's byte offset and
// column without counting bytes the way the text does.
struct BuiltLine {
  std::string text;
  std::vector<std::size_t> starts;  // byte offset of the k-th character, column k + 1
};

BuiltLine build_line(int number) {
  static const std::vector<std::string> characters{"a", "\xC3\xA9", "\xE2\x86\x92", "\xF0\x9D\x84\x9E", " "};
  BuiltLine line;
  const int length = (number * 37) % 90;
  for (int k = 0; k < length; ++k) {
    line.starts.push_back(line.text.size());
    line.text += characters[static_cast<std::size_t>((number + k * k) % 5)];
  }
  return line;
}

TEST(SourceText, NamesEveryCharacterOfALongTextByItsLineAndColumn) {
  std::vector<BuiltLine> built;
  std::string document = "\xEF\xBB\xBF";  // a byte-order mark, skipped
  for (int i = 0; i < 3000; ++i) {
    built.push_back(build_line(i));
    document += built.back().text + (i % 7 == 0 ? "\r\n" : "\n");
  }
  auto text = split_source(document);
  ASSERT_TRUE(text.has_value()) << text.error().message;
  ASSERT_EQ(text->lines().size(), built.size() + 1);  // and the empty line after the last break
  for (std::size_t i = 0; i < built.size(); ++i) {
    const SourceLine& line = text->lines()[i];
    ASSERT_EQ(line.text, built[i].text);
    const std::string number = std::to_string(i + 1) + ":";
    for (std::size_t k = 0; k < built[i].starts.size(); ++k) {
      const std::string expected = number + std::to_string(k + 1);
      ASSERT_EQ(text->location(line, built[i].starts[k]), expected);
      ASSERT_EQ(location(line, built[i].starts[k]), expected);
    }
    // The end of the line, and any place beyond it, is the column after its last character.
    const std::string end = number + std::to_string(built[i].starts.size() + 1);
    EXPECT_EQ(text->location(line, line.text.size()), end);
    EXPECT_EQ(text->location(line, line.text.size() + 5), end);
    EXPECT_EQ(location(line, line.text.size() + 5), end);
  }
}

TEST(SourceText, AnEmptyDocumentIsOneEmptyLine) {
  auto text = split_source("");
  ASSERT_TRUE(text.has_value());
  ASSERT_EQ(text->lines().size(), 1u);
  EXPECT_EQ(text->location(text->lines()[0], 0), "1:1");
}

// The document's size has one check: 8 MiB is read, a byte more refused at the place given, and
// split_source refuses it with exactly that error, at the text's first character.
TEST(SourceText, TheDocumentSizeIsCheckedInOnePlace) {
  EXPECT_TRUE(check_document_size(limits::kMaxDocumentBytes, ""));
  const auto refused = check_document_size(limits::kMaxDocumentBytes + 1, "1:1");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(refused.error().message, "the grammar is " + std::to_string(limits::kMaxDocumentBytes + 1) +
                                         " bytes; the limit is 8388608 bytes (8 MiB)");
  const std::string document(limits::kMaxDocumentBytes + 1, '\n');
  auto split = split_source(document);
  ASSERT_FALSE(split);
  EXPECT_EQ(split.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(split.error().message, refused.error().message);
  ASSERT_EQ(split.error().problems.size(), 1u);
  EXPECT_EQ(split.error().problems[0].where, "1:1");
  EXPECT_EQ(split.error().problems[0].message, "document larger than 8 MiB");
  EXPECT_TRUE(split_source(std::string(limits::kMaxDocumentBytes, '\n')));
}

}  // namespace
}  // namespace mpseq::grammar
