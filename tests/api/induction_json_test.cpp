// The induction request in JSON: the demonstrations document and the options, every problem named
// by its JSON pointer.
#include "api/induction_json.hpp"
#include "engine/induction/limits.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

TEST(Corpus, TheJsonFormNamesEveryProblemByPointer) {
  const auto read = [](const std::string& body) { return api::read_sequences_document(body); };
  auto ok = read(R"({"sequences": [["a", "b"], {"sequence": ["a", "c"], "count": 3}],
                     "terminals": {"a": {"primitive": "pick", "keywords": ["stone"]}}})");
  ASSERT_TRUE(ok) << ok.error().message;
  ASSERT_EQ(ok->sequences.size(), 2u);
  EXPECT_EQ(ok->sequences[1].count, 3u);
  EXPECT_EQ(ok->terminals["a"].primitive, "pick");
  const auto pointers = [&](const std::string& body) {
    auto r = read(body);
    std::vector<std::string> out;
    if (!r)
      for (const auto& p : r.error().problems) out.push_back(p.where);
    return out;
  };
  EXPECT_EQ(pointers(R"({"sequences": []})"), std::vector<std::string>{""});
  EXPECT_EQ(pointers(R"({"sequences": [["a"], [], ["b", 3]]})"),
            (std::vector<std::string>{"/sequences/1", "/sequences/2/1"}));
  EXPECT_EQ(pointers(R"({"sequences": [{"sequence": ["a"], "count": 0}]})"),
            std::vector<std::string>{"/sequences/0/count"});
  EXPECT_EQ(pointers(R"({"sequences": [{"sequence": ["a"], "times": 2}]})"),
            std::vector<std::string>{"/sequences/0/times"});
  EXPECT_EQ(pointers(R"({"sequences": [["a b"]]})"), std::vector<std::string>{"/sequences/0/0"});
  EXPECT_EQ(pointers(R"({"sequences": [["a"]], "terminals": {"a": {"keywords": "x"}}})"),
            std::vector<std::string>{"/terminals/a/keywords"});
  EXPECT_FALSE(read(R"({"sequences": [["a"]])"));  // malformed JSON
}

// The limits of a corpus as the JSON form answers them: each problem at its pointer with the engine's
// sentence (induction::check_demonstration_count, check_demonstration_length, count_defect), the
// terminals of an overlong demonstration not read at all.
TEST(Corpus, TheJsonFormAnswersTheCorpusLimitsAtTheirPointers) {
  const auto error_of = [](const nlohmann::json& body) {
    auto r = api::read_sequences_document(body.dump());
    EXPECT_FALSE(r) << body.dump().substr(0, 80);
    return r ? Error{} : r.error();
  };
  const auto expect = [](const Error& e, const std::string& message,
                         const std::vector<std::pair<std::string, std::string>>& problems) {
    EXPECT_EQ(e.code, ErrorCode::invalid_input);
    EXPECT_EQ(e.message, message);
    ASSERT_EQ(e.problems.size(), problems.size()) << e.message;
    for (std::size_t k = 0; k < problems.size(); ++k) {
      EXPECT_EQ(e.problems[k].where, problems[k].first);
      EXPECT_EQ(e.problems[k].message, problems[k].second);
    }
  };
  const std::size_t longest = limits::kMaxSequenceSymbols;
  const std::string too_long = "a demonstration of " + std::to_string(longest + 1) + " terminals; at most " +
                               std::to_string(longest) + " are learned from";
  expect(error_of({{"sequences", {std::vector<std::string>(longest + 1, "a b"), {"x@"}}}}),
         "/sequences/0: " + too_long + " (and 1 more problems)",
         {{"/sequences/0", too_long},
          {"/sequences/1/0",
           "terminal contains a character other than letters, "
           "digits, '_', '.' and '-'"}});
  expect(error_of({{"sequences", {{{"sequence", std::vector<int>(longest + 1, 1)}}}}}),
         "/sequences/0/sequence: " + too_long, {{"/sequences/0/sequence", too_long}});
  const std::string count_range = "must be an integer from 1 to " + std::to_string(limits::kMaxCount);
  for (const nlohmann::json& count : {nlohmann::json(0), nlohmann::json(limits::kMaxCount + 1),
                                      nlohmann::json(-3), nlohmann::json(2.5), nlohmann::json("2")})
    expect(error_of({{"sequences", {{{"sequence", {"a"}}, {"count", count}}}}}),
           "/sequences/0/count: " + count_range, {{"/sequences/0/count", count_range}});
  nlohmann::json many = nlohmann::json::array();
  for (std::size_t k = 0; k <= limits::kMaxSequences; ++k) many.push_back(7);
  const std::string too_many = "more than " + std::to_string(limits::kMaxSequences) + " demonstrations";
  expect(error_of({{"sequences", many}}), "/sequences: " + too_many, {{"/sequences", too_many}});
  // At the limits, the count and the length are read.
  auto at_limits = api::read_sequences_document(
      nlohmann::json(
          {{"sequences",
            {{{"sequence", std::vector<std::string>(longest, "a")}, {"count", limits::kMaxCount}}}}})
          .dump());
  ASSERT_TRUE(at_limits) << at_limits.error().message;
  EXPECT_EQ(at_limits->sequences[0].count, limits::kMaxCount);
}

TEST(Corpus, RequestOptionsAreCheckedWithTheirPointers) {
  const api::Context context;
  const auto problem_at = [&](const std::string& body) {
    auto r = api::induction_request_from_json(nlohmann::json::parse(body), context);
    return r ? std::string("accepted") : r.error().problems.front().where;
  };
  EXPECT_EQ(problem_at(R"({"sequences": [["a"]], "options": {"beam_width": 0}})"), "/options/beam_width");
  EXPECT_EQ(problem_at(R"({"sequences": [["a"]], "options": {"search": "greedy"}})"), "/options/search");
  EXPECT_EQ(problem_at(R"({"sequences": [["a"]], "options": {"speed": 1}})"), "/options/speed");
  EXPECT_EQ(problem_at(R"({"sequences": [["a"]], "seed": -1})"), "/seed");
  EXPECT_EQ(problem_at(R"({"sequences": [["a"]], "library": "nowhere"})"), "/library");
  EXPECT_EQ(problem_at(R"({"sequences": [["a"]], "name": "two words"})"), "/name");
  EXPECT_EQ(problem_at(R"({"sequences": [["a"]], "options": {"max_proposals": 5, "search": "beam"}})"),
            "accepted");
}

}  // namespace
}  // namespace mpseq::induction::testing
