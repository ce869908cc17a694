// The same demonstrations and seed give the same grammar, byte for byte: in one process, across
// runs, and on every machine (the content id below is pinned; a change in it is a change in results).
#include "api/resource_handlers.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

SequenceCorpus task() {
  std::vector<std::string> lines;
  const char* moves[] = {"pick_far close place_left open home", "pick_near close place_right open home",
                         "pick_far close place_right open home",
                         "pick_near close place_left open pick_far close place_right open home"};
  for (int k = 0; k < 40; ++k) lines.push_back(moves[(k * 7) % 4]);
  return corpus_of(lines);
}

std::string canonical_text(const InductionResult& r) {
  return api::grammar_to_json(r.grammar).dump();
}

TEST(Determinism, TheSameInputAndSeedGiveTheSameGrammar) {
  for (const auto kind : {SearchKind::beam, SearchKind::mcmc, SearchKind::beam_then_mcmc}) {
    InductionOptions options;
    options.search = kind;
    options.seed = 42;
    const auto first = learn(task(), options), second = learn(task(), options);
    EXPECT_EQ(canonical_text(first), canonical_text(second)) << to_string(kind);
    EXPECT_EQ(first.report.proposals, second.report.proposals);
  }
}

TEST(Determinism, TheLearnedGrammarIsPinnedByItsContentId) {
  InductionOptions options;
  options.seed = 7;
  const auto result = learn(task(), options);
  EXPECT_EQ(api::sha256_hex(canonical_text(result)),
            "972b8f181e7ab9aca131955a710b93bc8ad9bff2c47512c5ebafe292eb887113")
      << text(result.grammar);
}

}  // namespace
}  // namespace mpseq::induction::testing
