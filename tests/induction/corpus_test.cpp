// Reading demonstrations: the text form, every problem at its line, and the limits that keep every
// accepted input to a bounded run.
#include "engine/induction/limits.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

TEST(Corpus, TheTextFormSkipsCommentsAndBlankLinesAndKeepsTerminalDeclarations) {
  auto corpus = parse_sequences_text(
      "# two moves\n\npick_far close place_left open home   # the first\n"
      "@terminal pick_far keywords=stone\n\tpick_near  close place_right open home\n");
  ASSERT_TRUE(corpus) << corpus.error().message;
  ASSERT_EQ(corpus->sequences.size(), 2u);
  EXPECT_EQ(corpus->sequences[0].terminals, words("pick_far close place_left open home"));
  EXPECT_EQ(corpus->sequences[0].where, "3");
  EXPECT_EQ(corpus->sequences[1].terminals.front(), "pick_near");
  ASSERT_EQ(corpus->terminals.count("pick_far"), 1u);
  EXPECT_EQ(corpus->terminals["pick_far"].keywords, std::vector<std::string>{"stone"});
  // The learned grammar keeps the declaration.
  const auto result = learn(*corpus);
  ASSERT_EQ(result.grammar.terminals.count("pick_far"), 1u);
  EXPECT_NE(text(result.grammar).find("@terminal pick_far keywords=stone"), std::string::npos);
}

TEST(Corpus, TextProblemsNameTheirLine) {
  const auto expect_problem = [](const std::string& text, const std::string& where,
                                 const std::string& words) {
    auto corpus = parse_sequences_text(text);
    ASSERT_FALSE(corpus) << text;
    ASSERT_FALSE(corpus.error().problems.empty());
    EXPECT_EQ(corpus.error().problems.front().where, where) << corpus.error().message;
    EXPECT_NE(corpus.error().message.find(words), std::string::npos) << corpus.error().message;
  };
  expect_problem("", "", "no demonstrations");
  expect_problem("# only a comment\n\n", "", "no demonstrations");
  expect_problem("a b\nc d@e f\n", "2:3", "'d@e'");
  expect_problem("a b\n@start S\n", "2:1", "only '@terminal'");
  expect_problem("a b\n@terminal a color=red\n", "2:13", "unknown terminal attribute");
  std::string long_line;
  for (int k = 0; k < 10'000; ++k) long_line += "pick ";
  expect_problem("a b\n" + long_line + "\n", "2", "at most 200");
}

// A place far into a long text, after thousands of lines and on a line of 20 000 two-byte characters,
// is named by its line and its column counted in characters, as the grammar readers name theirs.
TEST(Corpus, AProblemFarIntoALongTextNamesItsLineAndCharacterColumn) {
  std::string text;
  for (int k = 0; k < 3000; ++k) text += "a b\n";
  std::string line = "x";  // one word of 1 + 20 000 characters, none of them a name character but the first
  for (int k = 0; k < 20'000; ++k) line += "\xC3\xA9";
  line += " ";
  for (int k = 0; k < 100; ++k) line += "ok ";
  line += "b@c";
  auto corpus = parse_sequences_text(text + line + "\n");
  ASSERT_FALSE(corpus);
  const auto& problems = corpus.error().problems;
  ASSERT_EQ(problems.size(), 2u) << corpus.error().message;
  EXPECT_EQ(problems[0].where, "3001:1");
  // 1 + 20 000 characters, a blank, 100 times "ok " before it.
  EXPECT_EQ(problems[1].where, "3001:" + std::to_string(1 + 20'000 + 1 + 100 * 3 + 1));
  EXPECT_NE(problems[1].message.find("'b@c'"), std::string::npos) << problems[1].message;
}

void expect_same_error(const Error& got, const Error& expected) {
  EXPECT_EQ(got.code, expected.code);
  EXPECT_EQ(got.message, expected.message);
  ASSERT_EQ(got.problems.size(), expected.problems.size()) << got.message;
  for (std::size_t k = 0; k < got.problems.size(); ++k) {
    EXPECT_EQ(got.problems[k].where, expected.problems[k].where);
    EXPECT_EQ(got.problems[k].message, expected.problems[k].message);
  }
}

// Each limit of a corpus has one check: the limit itself is accepted, one more refused at the place
// given, and check_corpus and the text form refuse with exactly that error.
TEST(Corpus, EachLimitIsCheckedInOnePlace) {
  EXPECT_TRUE(check_demonstration_count(limits::kMaxSequences, ""));
  EXPECT_TRUE(check_demonstration_length(limits::kMaxSequenceSymbols, "/x"));
  EXPECT_EQ(count_defect(1), "");
  EXPECT_EQ(count_defect(limits::kMaxCount), "");
  const std::string range = "must be an integer from 1 to " + std::to_string(limits::kMaxCount);
  EXPECT_EQ(count_defect(0), range);
  EXPECT_EQ(count_defect(limits::kMaxCount + 1), range);

  const auto too_many = check_demonstration_count(limits::kMaxSequences + 1, "");
  ASSERT_FALSE(too_many);
  EXPECT_EQ(too_many.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(too_many.error().message,
            "more than " + std::to_string(limits::kMaxSequences) + " demonstrations");
  const auto too_long = check_demonstration_length(limits::kMaxSequenceSymbols + 1, "/x");
  ASSERT_FALSE(too_long);
  EXPECT_EQ(too_long.error().code, ErrorCode::limit_exceeded);
  EXPECT_EQ(too_long.error().message,
            "/x: a demonstration of " + std::to_string(limits::kMaxSequenceSymbols + 1) +
                " terminals; at most " + std::to_string(limits::kMaxSequenceSymbols) + " are learned from");
  ASSERT_EQ(too_long.error().problems.size(), 1u);
  EXPECT_EQ(too_long.error().problems[0].where, "/x");

  SequenceCorpus corpus;
  corpus.sequences.push_back({std::vector<std::string>(limits::kMaxSequenceSymbols + 1, "a"), 1, "/x"});
  expect_same_error(check_corpus(corpus).error(), too_long.error());
  corpus.sequences = {{{"a"}, 0, "/y"}};
  const auto zero = check_corpus(corpus);
  ASSERT_FALSE(zero);
  ASSERT_EQ(zero.error().problems.size(), 1u);
  EXPECT_EQ(zero.error().problems[0].where, "/y");
  EXPECT_EQ(zero.error().problems[0].message, "count " + range);
  corpus.sequences.assign(limits::kMaxSequences + 1, {{"a"}, 1, ""});
  expect_same_error(check_corpus(corpus).error(), too_many.error());

  // The text form stops at the first line beyond the limit, named by its number.
  std::string text;
  for (std::size_t k = 0; k <= limits::kMaxSequences; ++k) text += "a\n";
  const std::string line = std::to_string(limits::kMaxSequences + 1);
  expect_same_error(parse_sequences_text(text).error(),
                    check_demonstration_count(limits::kMaxSequences + 1, line).error());
  EXPECT_EQ(parse_sequences_text(text).error().message,
            line + ": more than " + std::to_string(limits::kMaxSequences) + " demonstrations");
}

TEST(Corpus, ASingleSymbolDemonstrationIsLearnedAsIs) {
  const auto result = learn(corpus_of(std::vector<std::string>{"home", "home", "pick place home"}));
  const auto g = build(result.grammar);
  ASSERT_TRUE(g);
  EXPECT_TRUE(accepts(*g, words("home")));
  EXPECT_TRUE(accepts(*g, words("pick place home")));
}

TEST(Corpus, TheLargestAcceptedInputsEndInABoundedRun) {
  // 100 000 demonstrations (the limit) over 1 000 distinct ones (the distinct limit) of 200
  // terminals (the largest terminal set: 97 + 11, and the longest demonstration) stop at the
  // deadline with the best grammar so far; one more demonstration is refused at once.
  SequenceCorpus corpus;
  for (std::size_t k = 0; k < limits::kMaxSequences; ++k) {
    const auto d = k % limits::kMaxDistinctSequences;
    std::vector<std::string> terminals = {"t" + std::to_string(d % 97), "u" + std::to_string(d / 97)};
    if (d == 0) terminals.resize(limits::kMaxSequenceSymbols, "home");
    corpus.sequences.push_back({terminals, 1, ""});
  }
  InductionControl control;
  control.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  auto result = induce(corpus, {}, nullptr, control);
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->report.stopped, "deadline");
  EXPECT_EQ(result->report.distinct, limits::kMaxDistinctSequences);
  corpus.sequences.push_back({{"a"}, 1, ""});
  auto refused = induce(corpus);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::limit_exceeded);
}

TEST(Corpus, ACancelledRunStopsWithCancelled) {
  std::atomic<bool> cancel{true};
  InductionControl control;
  control.cancel = &cancel;
  auto result = induce(corpus_of(std::vector<std::string>{"a b", "a b a b"}), {}, nullptr, control);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::cancelled);
}

}  // namespace
}  // namespace mpseq::induction::testing
