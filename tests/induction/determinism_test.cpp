// The same demonstrations and seed give the same grammar, every probability to the bit (the api suite
// pins the content id of one learned grammar, so a change across machines shows as well).
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

TEST(Determinism, TheSameInputAndSeedGiveTheSameGrammar) {
  for (const auto kind : {SearchKind::beam, SearchKind::mcmc, SearchKind::beam_then_mcmc}) {
    InductionOptions options;
    options.search = kind;
    options.seed = 42;
    const auto first = learn(four_moves_corpus(), options), second = learn(four_moves_corpus(), options);
    EXPECT_EQ(first.grammar, second.grammar) << to_string(kind);
    EXPECT_EQ(first.report.proposals, second.report.proposals);
  }
}

}  // namespace
}  // namespace mpseq::induction::testing
