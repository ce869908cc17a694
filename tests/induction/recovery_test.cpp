// Recovers known grammars from their own samples: precision (sentences sampled from the learned
// grammar that the true grammar accepts) and recall (held-out sentences of the true grammar that
// the learned one parses), with the project's sampler and parser as the judges.
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

const char* kGrammar4 = R"(
START -> MOVE (1.00)
MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47) | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
)";

TEST(Recovery, PaperGrammar4FromSixtySamplesHasExactlyItsFourSentences) {
  const auto truth = load(kGrammar4);
  const auto demos = sample_sentences(*truth, 60, 4);
  const auto result = learn(corpus_of(demos));
  const auto learned = build(result.grammar);
  ASSERT_TRUE(learned);
  EXPECT_DOUBLE_EQ(precision(*learned, *truth), 1.0) << text(result.grammar);
  std::set<Sentence> all;
  for (const auto& s : sample_sentences(*truth, 500, 9)) all.insert(s);
  ASSERT_EQ(all.size(), 4u);
  const std::vector<Sentence> four(all.begin(), all.end());
  EXPECT_DOUBLE_EQ(recall(*learned, four), 1.0) << text(result.grammar);
  // Exactly four sentences: the probabilities of the four sum to 1 and each is near the truth.
  double total = 0.0;
  for (const auto& s : four) {
    total += probability(*learned, s);
    EXPECT_NEAR(probability(*learned, s), probability(*truth, s), 0.1) << text(result.grammar);
  }
  EXPECT_NEAR(total, 1.0, 1e-6) << text(result.grammar);
}

TEST(Recovery, IndependentChoicesProduceTheUndemonstratedCombinations) {
  // 2 × 3 × 2 = 12 combinations; the demonstrations leave out four of them.
  const std::vector<std::string> first = {"pick_a", "pick_b"}, second = {"move_x", "move_y", "move_z"},
                                 third = {"place_l", "place_r"};
  std::vector<Sentence> demos, unseen;
  std::size_t k = 0;
  for (const auto& a : first)
    for (const auto& b : second)
      for (const auto& c : third) {
        const Sentence s{a, "close", b, c, "open", "home"};
        if (k++ % 3 == 1)
          unseen.push_back(s);
        else
          for (int rep = 0; rep < 5; ++rep) demos.push_back(s);
      }
  ASSERT_EQ(unseen.size(), 4u);
  const auto result = learn(corpus_of(demos));
  const auto learned = build(result.grammar);
  ASSERT_TRUE(learned);
  EXPECT_DOUBLE_EQ(recall(*learned, unseen), 1.0) << text(result.grammar);
  const auto truth = load(
      "START -> A close B C open home (1.00)\nA -> pick_a (0.5) | pick_b (0.5)\n"
      "B -> move_x (0.34) | move_y (0.33) | move_z (0.33)\nC -> place_l (0.5) | place_r (0.5)\n");
  EXPECT_DOUBLE_EQ(precision(*learned, *truth), 1.0) << text(result.grammar);
}

TEST(Recovery, RepetitionDemonstratedUpToThreeTimesGeneralisesToFourAndFive) {
  std::vector<std::string> lines;
  for (int k = 1; k <= 3; ++k) {
    std::string line;
    for (int i = 0; i < k; ++i) line += "pick place ";
    line += "home";
    for (int rep = 0; rep < 10; ++rep) lines.push_back(line);
  }
  const auto result = learn(corpus_of(lines));
  const auto learned = build(result.grammar);
  ASSERT_TRUE(learned);
  EXPECT_TRUE(accepts(*learned, words("pick place pick place pick place pick place home")))
      << text(result.grammar);
  EXPECT_TRUE(accepts(*learned, words("pick place pick place pick place pick place pick place home")))
      << text(result.grammar);
  const auto truth = load("START -> R home (1.00)\nR -> pick place (0.5) | pick place R (0.5)\n");
  EXPECT_DOUBLE_EQ(precision(*learned, *truth), 1.0) << text(result.grammar);
}

TEST(Recovery, AnBnDemonstratedUpToFourGeneralisesToFiveAndSix) {
  std::vector<std::string> lines;
  for (int n = 1; n <= 4; ++n) {
    std::string line;
    for (int i = 0; i < n; ++i) line += "a ";
    for (int i = 0; i < n; ++i) line += "b ";
    for (int rep = 0; rep < 10; ++rep) lines.push_back(line);
  }
  const auto result = learn(corpus_of(lines));
  const auto learned = build(result.grammar);
  ASSERT_TRUE(learned);
  EXPECT_TRUE(accepts(*learned, words("a a a a a b b b b b"))) << text(result.grammar);
  EXPECT_TRUE(accepts(*learned, words("a a a a a a b b b b b b"))) << text(result.grammar);
  const auto truth = load("START -> A (1.00)\nA -> a b (0.7) | a A b (0.3)\n");
  EXPECT_DOUBLE_EQ(precision(*learned, *truth), 1.0) << text(result.grammar);
}

}  // namespace
}  // namespace mpseq::induction::testing
