// The JSON form: exact round trips with the text notation, located errors (JSON pointers),
// loading by content, and derivation trees as JSON.
#include "api/grammar_json.hpp"
#include "api/json_text.hpp"

#include <gtest/gtest.h>

#include "engine/derivation/sampler.hpp"
#include "engine/grammar/parser.hpp"
#include "engine/grammar/validation.hpp"
#include "grammar/fixtures.hpp"

namespace mpseq::api {
namespace {

using grammar::GrammarSpec;
using nlohmann::json;

const json kApiExample = json::parse(R"({"name": "tictactoe", "start": ["START"],
 "rules": [{"lhs": "START", "rhs": ["MOVE"], "p": 1.0},
           {"lhs": "MOVE", "rhs": ["pick_near", "TO"], "p": 0.4},
           {"lhs": "MOVE", "rhs": ["pick_far", "TO"], "p": 0.6},
           {"lhs": "TO", "rhs": ["home"], "p": 1.0}],
 "terminals": {"pick_near": {"primitive": "pick_near", "keywords": ["stone"]}}})");

TEST(GrammarJson, TheApiExampleRoundTripsThroughTextExactly) {
  auto spec = grammar_spec_from_json(kApiExample);
  ASSERT_TRUE(spec.has_value()) << spec.error().message;
  EXPECT_EQ(grammar_to_json(*spec), kApiExample);
  const std::string text = grammar_to_text(*spec);
  EXPECT_EQ(text,
            "@name tictactoe\n\nSTART -> MOVE (1.00)\nMOVE -> pick_near TO (0.40) | pick_far TO (0.60)\n"
            "TO -> home (1.00)\n\n@terminal pick_near keywords=stone\n");
  auto back = grammar::parse_notation(text);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(grammar_to_json(*back), kApiExample);
}

TEST(GrammarJson, PaperGrammarsTextToJsonToTextExactly) {
  for (const char* text : {grammar::testing::kPaperGrammar2, grammar::testing::kPaperGrammar4}) {
    auto spec = grammar::parse_notation(text);
    ASSERT_TRUE(spec.has_value());
    const std::string canonical = grammar_to_text(*spec);
    auto from_json = grammar_spec_from_json(json::parse(grammar_to_json(*spec).dump()));
    ASSERT_TRUE(from_json.has_value());
    EXPECT_EQ(grammar_to_text(*from_json), canonical);
  }
}

TEST(GrammarJson, RandomSpecsRoundTripBothWays) {
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    GrammarSpec spec = grammar::testing::random_spec(seed);
    Random r(seed);
    if (r.uniform() < 0.5) spec.name = "n" + std::to_string(seed);
    if (r.uniform() < 0.5) spec.terminals["a"] = {"prim.a", {"k1", "k2"}};
    const json j = grammar_to_json(spec);
    // JSON -> text -> JSON
    auto via_text = grammar::parse_notation(grammar_to_text(*grammar_spec_from_json(j)));
    ASSERT_TRUE(via_text.has_value());
    EXPECT_EQ(grammar_to_json(*via_text), j);
    // text -> JSON -> text, through serialised JSON
    const std::string text = grammar_to_text(spec);
    auto via_json = grammar_spec_from_json(json::parse(j.dump()));
    ASSERT_TRUE(via_json.has_value());
    EXPECT_EQ(grammar_to_text(*via_json), text);
    EXPECT_EQ(*via_json, spec);
  }
}

TEST(GrammarJson, StartLeftOutMeansTheDefaultAndIsWrittenResolved) {
  auto spec = grammar_spec_from_json(json::parse(R"({"rules": [{"lhs": "A", "rhs": ["x"]}]})"));
  ASSERT_TRUE(spec.has_value());
  EXPECT_EQ(spec->start, (std::vector<std::string>{"A"}));
  EXPECT_EQ(spec->rules[0].p, 1.0);
  EXPECT_EQ(grammar_to_json(*spec)["start"], json::array({"A"}));
}

TEST(GrammarJson, EveryStructuralProblemAtItsPointer) {
  const json bad = json::parse(R"({"name": "has space", "start": "START", "extra": 1,
    "rules": [{"lhs": "A", "rhs": []}, {"lhs": "B", "rhs": ["x", 3], "p": "0.5"}, 7, {"lhs": "C", "rhs": ["y"], "prob": 1}],
    "terminals": {"x": {"keywords": "stone"}, "y": {"primitive": ""}, "bad name": {}}})");
  auto spec = grammar_spec_from_json(bad);
  ASSERT_FALSE(spec.has_value());
  std::vector<std::string> where;
  for (const auto& p : spec.error().problems) where.push_back(p.where);
  EXPECT_EQ(where,
            (std::vector<std::string>{"/extra", "/name", "/rules/0/rhs", "/rules/1/rhs/1", "/rules/1/p",
                                      "/rules/2", "/rules/3/prob", "/start", "/terminals/bad name",
                                      "/terminals/x/keywords", "/terminals/y/primitive"}));
  EXPECT_FALSE(grammar_spec_from_json(json::array()).has_value());
  EXPECT_EQ(grammar_spec_from_json(json::object()).error().problems.front().where, "/rules");
}

TEST(GrammarJson, ValidationProblemsOfJsonCarryPointers) {
  auto g = grammar_from_json(json::parse(R"({"rules": [{"lhs": "START", "rhs": ["A"], "p": 1},
    {"lhs": "A", "rhs": ["a"], "p": 0.5}, {"lhs": "A", "rhs": ["b"], "p": -0.5}],
    "terminals": {"zzz": {}}})"));
  ASSERT_FALSE(g.has_value());
  std::vector<std::string> where;
  for (const auto& p : g.error().problems) where.push_back(p.where);
  EXPECT_EQ(where, (std::vector<std::string>{"/rules/2/p", "/terminals/zzz"}));
}

TEST(GrammarJson, TheSummaryCountsTheProblemsItCarries) {
  auto one = load_grammar("S -> S (1.0)\n");
  ASSERT_FALSE(one.has_value());
  ASSERT_EQ(one.error().problems.size(), 1u);
  EXPECT_EQ(one.error().message.rfind("the grammar has a problem: 1:", 0), 0u) << one.error().message;
  auto two = load_grammar("S -> a (0.5) | b (-0.5)\n@terminal zzz\n");
  ASSERT_FALSE(two.has_value());
  const auto n = two.error().problems.size();
  ASSERT_GE(n, 2u);
  EXPECT_EQ(two.error().message.rfind("the grammar has " + std::to_string(n) + " problems: ", 0), 0u)
      << two.error().message;
}

TEST(GrammarJson, LoadGrammarTellsTheFormatsApartByContent) {
  const std::string text = grammar::testing::kPaperGrammar4;
  const std::string nltk = "S -> 'pick_far' T [1.0]\nT -> 'home' [1.0]\n";
  const std::string as_json = grammar_to_json(*grammar::parse_notation(text)).dump(2);
  EXPECT_EQ(detect_grammar_format(text), GrammarFormat::text);
  EXPECT_EQ(detect_grammar_format(nltk), GrammarFormat::nltk);
  EXPECT_EQ(detect_grammar_format("\n  " + as_json), GrammarFormat::json);
  auto a = load_grammar(text);
  auto b = load_grammar(as_json);
  auto c = load_grammar(nltk);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(grammar_to_json((*a)->spec()), grammar_to_json((*b)->spec()));
  EXPECT_EQ((*c)->rules().size(), 2u);
  // Explicitly NLTK: a text-notation document is then an error, not silently another format.
  EXPECT_FALSE(load_grammar(text, GrammarFormat::nltk).has_value());
}

// A document over 8 MiB is refused before its format is even detected, with grammar::
// check_document_size's error located at the whole document (the JSON pointer "").
TEST(GrammarJson, ADocumentOverTheSizeLimitIsRefusedWhateverItsFormat) {
  const std::size_t bytes = grammar::limits::kMaxDocumentBytes + 1;
  const std::string message =
      "the grammar is " + std::to_string(bytes) + " bytes; the limit is 8388608 bytes (8 MiB)";
  std::string json_form = "{\"rules\": []";
  json_form += std::string(bytes - json_form.size() - 1, ' ') + "}";
  ASSERT_EQ(json_form.size(), bytes);
  for (const std::string& document : {json_form, std::string(bytes, '\n')}) {
    auto spec = read_grammar_spec(document, GrammarFormat::automatic, nullptr);
    ASSERT_FALSE(spec);
    EXPECT_EQ(spec.error().code, ErrorCode::limit_exceeded);
    EXPECT_EQ(spec.error().message, message);
    ASSERT_EQ(spec.error().problems.size(), 1u);
    EXPECT_EQ(spec.error().problems[0].where, "");
    EXPECT_EQ(spec.error().problems[0].message, "document larger than 8 MiB");
  }
}

TEST(GrammarJson, BadDocumentsAreLocatedErrorsNotCrashes) {
  EXPECT_EQ(load_grammar(std::string(50u << 20, '{')).error().code, ErrorCode::limit_exceeded);
  EXPECT_FALSE(load_grammar("{\"rules\": [").has_value());
  EXPECT_FALSE(load_grammar("{\"rules\": [{\"lhs\": \"A\", \"rhs\": [\"x\"], \"p\": NaN}]}").has_value());
  std::string deep(100000, '[');
  EXPECT_FALSE(load_grammar(deep).has_value());
  auto never_ends = load_grammar("START -> START a (1.0)\n");
  ASSERT_FALSE(never_ends.has_value());
  EXPECT_EQ(never_ends.error().problems.front().where, "1:10");
  EXPECT_FALSE(load_grammar("START -> \xff (1.0)\n").has_value());
  EXPECT_FALSE(load_grammar("").has_value());
}

TEST(GrammarJson, DerivationTreeShape) {
  auto g =
      load_grammar(std::string(grammar::testing::kPaperGrammar4) + "@terminal pick_far keywords=stone\n");
  ASSERT_TRUE(g.has_value());
  const auto& grammar = **g;
  auto w = grammar::testing::symbols(grammar, {"pick_far", "close", "place_left", "open", "home"});
  auto r = grammar::parse(grammar, w);
  ASSERT_TRUE(r && r->best);
  const json tree = derivation_to_json(grammar, r->best->tree);
  EXPECT_EQ(tree["symbol"], "START");
  EXPECT_EQ(tree["kind"], "nonterminal");
  EXPECT_EQ(tree["rule"], 0);
  EXPECT_EQ(tree["p"], 1.0);
  const json& move = tree["children"][0];
  EXPECT_EQ(move["symbol"], "MOVE");
  EXPECT_EQ(move["rule"], 2);
  EXPECT_EQ(move["p"], 0.6);
  const json& pick = move["children"][0];
  EXPECT_EQ(
      pick,
      json::parse(
          R"({"symbol": "pick_far", "kind": "terminal", "primitive": "pick_far", "keywords": ["stone"]})"));
  EXPECT_EQ(move["children"][1]["children"][1]["symbol"], "home");
}

TEST(GrammarJson, DeepTreesSerialiseWithoutRecursion) {
  // Left recursion: Earley's chart stays linear, and the tree is 10 000 levels deep.
  auto g = load_grammar("S -> S a (0.5) | a (0.5)\n");
  ASSERT_TRUE(g.has_value());
  std::vector<grammar::SymbolId> w(grammar::limits::kMaxSequenceLength, *(*g)->find("a"));
  auto r = grammar::parse(**g, w);
  ASSERT_TRUE(r && r->best);
  const json tree = derivation_to_json(**g, r->best->tree);
  const std::string text = json_text(tree);  // dump() recurses per level: 20 000 frames
  EXPECT_GT(text.size(), 10000u * 40);
  EXPECT_EQ(r->best->tree.depth(), grammar::limits::kMaxSequenceLength + 1);
}

TEST(GrammarJson, RightRecursionBeyondTheChartBudgetIsAQuickError) {
  // Right recursion makes Earley's chart quadratic: 10 000 symbols need 50 million constituents.
  auto g = load_grammar("S -> a S (0.5) | a (0.5)\n");
  ASSERT_TRUE(g.has_value());
  std::vector<grammar::SymbolId> w(grammar::limits::kMaxSequenceLength, *(*g)->find("a"));
  auto r = grammar::parse(**g, w);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::limit_exceeded);
}

// A sampled derivation as JSON: the attribute values at each node that declares any.
TEST(AttributeSampler, DerivationJsonShowsTheValuesAtEachNode) {
  auto g = load_grammar(grammar::testing::read_example("anbncn/paper_eq3.txt"));
  ASSERT_TRUE(g) << g.error().message;
  auto s = derivation::sample(**g, 1, 4);
  ASSERT_TRUE(s);
  const auto j = derivation_to_json(**g, (*s)[0].tree);
  EXPECT_FALSE(j.contains("attributes"));  // START has none declared
  const auto& a = j["children"][0];
  ASSERT_TRUE(a.contains("attributes")) << a.dump();
  EXPECT_EQ(a["attributes"]["max_depth"], 3);
  EXPECT_EQ(a["attributes"]["depth"], static_cast<int>((*s)[0].terminals.size() / 2));
  EXPECT_FALSE(a["children"][0].contains("attributes"));  // a terminal
}

}  // namespace
}  // namespace mpseq::api
