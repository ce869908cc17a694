// The learned grammar's content id is pinned: the same demonstrations and seed give the same grammar
// byte for byte across runs and on every machine, so a change of this id is a change in results.
#include "api/grammar_json.hpp"
#include "api/resource_handlers.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

std::string canonical_text(const InductionResult& r) {
  return api::grammar_to_json(r.grammar).dump();
}

TEST(Determinism, TheLearnedGrammarIsPinnedByItsContentId) {
  InductionOptions options;
  options.seed = 7;
  const auto result = learn(four_moves_corpus(), options);
  EXPECT_EQ(api::sha256_hex(canonical_text(result)),
            "972b8f181e7ab9aca131955a710b93bc8ad9bff2c47512c5ebafe292eb887113")
      << text(result.grammar);
}

}  // namespace
}  // namespace mpseq::induction::testing
