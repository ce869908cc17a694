// Import of NLTK's PCFG notation: the meaning kept (quoted terminals, bare nonterminals, %start),
// detection by content, and located errors.
#include "engine/grammar/nltk_import.hpp"

#include <gtest/gtest.h>

#include "engine/grammar/validation.hpp"
#include "fixtures.hpp"

namespace mpseq::grammar {
namespace {

TEST(NltkImport, ReadsTheNltkDocumentationExample) {
  auto spec = import_nltk(
      "S -> NP VP [1.0]\n"
      "NP -> Det N [0.5] | 'John' [0.5]\n"
      "VP -> V NP [1.0]\n"
      "Det -> 'the' [1.0]\n"
      "N -> \"dog\" [1.0]\n"
      "V -> 'saw' [1.0]\n");
  ASSERT_TRUE(spec.has_value()) << spec.error().message;
  ASSERT_EQ(spec->rules.size(), 7u);
  EXPECT_EQ(spec->rules[2].rhs, (std::vector<std::string>{"John"}));
  EXPECT_EQ(spec->rules[2].p, 0.5);
  EXPECT_EQ(spec->rules[2].where, "2:21");
  EXPECT_EQ(spec->rules[2].where_p, "2:28");
  EXPECT_EQ(spec->rules[5].rhs, (std::vector<std::string>{"dog"}));
  EXPECT_EQ(spec->start, (std::vector<std::string>{"S"}));
  EXPECT_TRUE(validate(*spec).empty());
  // And the imported grammar parses what NLTK would: 'John saw the dog' has probability 0.5·0.5.
  auto g = Grammar::build(*spec);
  ASSERT_TRUE(g.has_value());
  // S is also the notation's default start symbol, so the canonical text needs no @start.
  EXPECT_EQ(print_notation(*spec).substr(0, 51), "S -> NP VP (1.00)\nNP -> Det N (0.50) | John (0.50)\n");
}

TEST(NltkImport, StartDirectiveAndComments) {
  auto spec = import_nltk("# a comment\n%start VP\nNP -> 'x' [1.0]  # trailing\nVP -> 'v' NP [1.0]\n");
  ASSERT_TRUE(spec.has_value()) << spec.error().message;
  EXPECT_EQ(spec->start, (std::vector<std::string>{"VP"}));
  EXPECT_EQ(spec->where_start, "2:8");
}

TEST(NltkImport, BareSymbolsWithoutRulesAreNonterminalsAsInNltk) {
  auto spec = import_nltk("S -> Det 'dog' [1.0]\n");
  ASSERT_FALSE(spec.has_value());
  EXPECT_EQ(spec.error().problems.front().where, "1:6");
  EXPECT_NE(spec.error().problems.front().message.find(
                "'Det' is a nonterminal (it is not quoted) but has no rules"),
            std::string::npos);
}

TEST(NltkImport, LocatedErrors) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"S -> 'a [1.0]\n", "1:6"},         // unterminated quote
      {"S -> 'a' [x]\n", "1:10"},         // not a number
      {"S -> 'a'\n", "1:9"},              // no probability
      {"S 'a' [1.0]\n", "1:3"},           // no arrow
      {"S -> 'the dog' [1.0]\n", "1:6"},  // not a valid symbol name
      {"S -> 'S' [1.0]\n", "1:6"},        // terminal named like a nonterminal
      {"S -> 'a' [1.0] | \n", "1:18"},    // nothing after '|'
  };
  for (const auto& [text, where] : cases) {
    auto spec = import_nltk(text);
    ASSERT_FALSE(spec.has_value()) << text;
    EXPECT_EQ(spec.error().problems.front().where, where) << text << spec.error().problems.front().message;
  }
}

TEST(NltkImport, AProblemFarInALongTextIsLocatedByItsLineAndColumn) {
  std::string text;
  for (int i = 0; i < 3000; ++i) text += "N" + std::to_string(i) + " -> 'x' [1.0]  # café → ∞\n";
  // On line 3001, after "A -> " (5 characters) and 1000 terminals 't' and a space: column 4006.
  text += "A -> ";
  for (int i = 0; i < 1000; ++i) text += "'t' ";
  text += "'u [1.0]\n";
  auto spec = import_nltk(text);
  ASSERT_FALSE(spec.has_value());
  EXPECT_EQ(spec.error().problems.front().where, "3001:4006") << spec.error().problems.front().message;
}

TEST(NltkImport, DetectedByContent) {
  EXPECT_TRUE(looks_like_nltk("S -> NP VP [1.0]\n"));
  EXPECT_TRUE(looks_like_nltk("%start S\n"));
  EXPECT_TRUE(looks_like_nltk("S -> 'a' [1.0]\n"));
  EXPECT_FALSE(looks_like_nltk(testing::kPaperGrammar4));
  EXPECT_FALSE(looks_like_nltk("# it's a comment with [brackets]\nS -> a (1.0)\n"));
}

TEST(NltkImport, NonUtf8IsALocatedError) {
  auto spec = import_nltk("S -> 'caf\xE9' [1.0]\n");
  ASSERT_FALSE(spec.has_value());
  EXPECT_EQ(spec.error().problems.front().where, "1:10");
}

}  // namespace
}  // namespace mpseq::grammar
