// The IJRR restriction: with a primitive library, no learned grammar puts two primitives next to
// each other when the second cannot start where the first ends; without the library it may.
#include "engine/induction/connectibility.hpp"
#include "induction/fixtures.hpp"
#include "support/primitives/promp_builder.hpp"

namespace mpseq::induction::testing {
namespace {

// One dimension x: each pick goes from home (0) to its stone, its place from that stone back; the
// sweep place_x starts anywhere between the stones (its start spread is wide).
primitives::Library stones_library() {
  primitives::Library library;
  library.name = "stones";
  library.dims = {"x"};
  const auto add = [&](const std::string& name, double from, double to, double sd_start = 0.02) {
    library.primitives[name] = mpseq::testing::make_promp({{from, to, sd_start, 0.02}});
  };
  add("pick_a", 0.0, 0.2);
  add("place_a", 0.2, 0.0);
  add("pick_b", 0.0, 0.5);
  add("place_b", 0.5, 0.0);
  add("pick_c", 0.0, 0.8);
  add("place_c", 0.8, 0.0);
  add("place_x", 0.5, 0.0, 0.3);
  return library;
}

SequenceCorpus demonstrations() {
  std::vector<std::string> lines;
  for (const char* s : {"a", "b", "c"})
    for (int k = 0; k < 5; ++k) {
      lines.push_back(std::string("pick_") + s + " place_" + s);
      lines.push_back(std::string("pick_") + s + " place_x");
    }
  return corpus_of(lines);
}

bool produces_unconnectible(const grammar::Grammar& g, const Connectibility& table) {
  for (const auto& s : sample_sentences(g, 2000, 5))
    for (std::size_t k = 0; k + 1 < s.size(); ++k)
      if (!table.allows(s[k], s[k + 1])) return true;
  return false;
}

TEST(Connectibility, TheTableIsTheTransitionReachability) {
  const auto library = stones_library();
  const std::vector<std::string> terminals = {"pick_a", "place_a", "pick_b", "place_b",
                                              "pick_c", "place_c", "place_x"};
  auto table = connectibility(library, terminals, {});
  ASSERT_TRUE(table) << table.error().message;
  for (const char* s : {"a", "b", "c"}) {
    EXPECT_TRUE(table->allows(std::string("pick_") + s, std::string("place_") + s));
    for (const char* t : {"a", "b", "c"})
      EXPECT_TRUE(table->allows(std::string("place_") + s, std::string("pick_") + t));
  }
  EXPECT_FALSE(table->allows("pick_a", "place_b"));
  EXPECT_FALSE(table->allows("pick_c", "place_a"));
  EXPECT_FALSE(table->allows("pick_a", "pick_b"));
  EXPECT_TRUE(table->allows("pick_a", "place_x"));
  EXPECT_TRUE(table->allows("pick_c", "place_x"));
}

TEST(Connectibility, ATerminalWhosePrimitiveIsMissingIsNamed) {
  const auto library = stones_library();
  std::map<std::string, grammar::TerminalAttributes> declared;
  declared["grab"] = {"pick_z", {}};
  auto table = connectibility(library, {"pick_a", "grab"}, declared);
  ASSERT_FALSE(table);
  EXPECT_NE(table.error().message.find("'grab' runs primitive 'pick_z'"), std::string::npos)
      << table.error().message;
}

TEST(Connectibility, WithTheLibraryNoLearnedGrammarProducesAnUnconnectiblePair) {
  const auto library = stones_library();
  const auto corpus = demonstrations();
  const std::vector<std::string> terminals = {"pick_a", "place_a", "pick_b", "place_b",
                                              "pick_c", "place_c", "place_x"};
  const auto table = connectibility(library, terminals, {});
  ASSERT_TRUE(table);

  // Without it, the search generalises across stones and places a stone where another was picked.
  const auto free = learn(corpus);
  const auto free_grammar = build(free.grammar);
  ASSERT_TRUE(free_grammar);
  EXPECT_TRUE(produces_unconnectible(*free_grammar, *table)) << text(free.grammar);

  // With it, under every search and seed tried, never — and the demonstrations still parse.
  for (const auto kind : {SearchKind::beam, SearchKind::mcmc, SearchKind::beam_then_mcmc})
    for (std::uint64_t seed : {0u, 1u, 2u}) {
      InductionOptions options;
      options.search = kind;
      options.seed = seed;
      const auto restricted = learn(corpus, options, &*table);
      const auto g = build(restricted.grammar);
      ASSERT_TRUE(g);
      EXPECT_FALSE(produces_unconnectible(*g, *table)) << to_string(kind) << " seed " << seed << "\n"
                                                       << text(restricted.grammar);
      for (const auto& s : corpus.sequences) EXPECT_TRUE(accepts(*g, s.terminals));
      // What generalising may still do: the sweep after any pick stays learned.
      EXPECT_TRUE(accepts(*g, words("pick_b place_x")));
      EXPECT_GT(restricted.report.unconnectible, 0u);
    }
}

}  // namespace
}  // namespace mpseq::induction::testing
