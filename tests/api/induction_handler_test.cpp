// The induction handler both transports call: its answer validates against the response schema
// the service publishes, and a request the schema accepts but the reader refuses is a 422.
#include "api/induction_handler.hpp"
#include "api/schema_validation.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

api::Response run(const std::string& body) {
  api::Context context;
  auto request = api::induction_request_from_json(nlohmann::json::parse(body), context);
  if (!request) return api::Response{422, "application/problem+json", request.error().message, {}, ""};
  return api::handle_induce(*request, context, nullptr, std::nullopt, "test");
}

TEST(InductionHandler, TheAnswerValidatesAgainstItsSchemaForEverySearch) {
  for (const char* search : {"beam", "mcmc", "beam_then_mcmc"}) {
    const auto body =
        std::string(
            R"({"sequences": [["a", "b", "c"], ["a", "b", "b", "c"], {"sequence": ["a", "c"], "count": 4}],
                                      "terminals": {"a": {"keywords": ["stone"]}}, "seed": 5,
                                      "options": {"search": ")") +
        search + R"("}})";
    ASSERT_TRUE(api::validate_against_schema("induction_request.json", nlohmann::json::parse(body)));
    const auto response = run(body);
    ASSERT_EQ(response.status, 200) << response.body;
    const auto answer = nlohmann::json::parse(response.body);
    const auto valid = api::validate_against_schema("induction_response.json", answer);
    EXPECT_TRUE(valid) << (valid ? "" : valid.error().message);
    EXPECT_EQ(answer["report"]["demonstrations"], 6);
    EXPECT_EQ(answer["report"]["distinct"], 3);
    EXPECT_EQ(answer["report"]["options"]["search"], search);
    EXPECT_EQ(answer["grammar"]["terminals"]["a"]["keywords"][0], "stone");
    EXPECT_EQ(answer["grammar"]["id"].get<std::string>().size(), 64u);
    // The report's log-likelihood is the parser's for the grammar as written.
    const auto learned = load(answer["text"].get<std::string>());
    ASSERT_TRUE(learned);
    const double expected = std::log(probability(*learned, words("a b c"))) +
                            std::log(probability(*learned, words("a b b c"))) +
                            4 * std::log(probability(*learned, words("a c")));
    EXPECT_NEAR(answer["report"]["log_likelihood"].get<double>(), expected, 1e-9);
  }
}

TEST(InductionHandler, TheSchemaRefusesWhatTheReaderRefuses) {
  for (const char* body :
       {R"({"sequences": [[]]})", R"({"sequences": [["a"]], "options": {"beam_width": 0}})",
        R"({"sequences": [["a"]], "extra": 1})", R"({"sequences": [{"sequence": ["a"], "count": 0}]})"}) {
    EXPECT_FALSE(api::validate_against_schema("induction_request.json", nlohmann::json::parse(body))) << body;
    EXPECT_EQ(run(body).status, 422) << body;
  }
}

}  // namespace
}  // namespace mpseq::induction::testing
