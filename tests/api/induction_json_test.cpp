// The induction request in JSON: the demonstrations document and the options, every problem named
// by its JSON pointer.
#include "api/induction_json.hpp"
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
