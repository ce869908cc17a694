// End-to-end: learning a grammar over HTTP from the real `mpseq serve` on loopback — synchronous
// with storing, sequencing at once with the learned grammar, an asynchronous job polled to its end,
// a cancelled one, and bad input answered as pointed problems.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "example_server_test.hpp"
#include "server_process.hpp"

namespace mpseq::e2e {
namespace {

using nlohmann::json;

// The demonstrated tic-tac-toe moves of examples/tictactoe/moves.sequences as the JSON request.
json tictactoe_request() {
  json sequences = json::array();
  json terminals = json::object();
  std::istringstream in(read_text_file(source_dir() + "/examples/tictactoe/moves.sequences"));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w[0] == "@terminal") {
      terminals[w[1]] = {{"keywords", {w[2].substr(w[2].find('=') + 1)}}};
      continue;
    }
    sequences.push_back(w);
  }
  return {{"sequences", sequences}, {"terminals", terminals}, {"library", "tictactoe"}, {"seed", 3}};
}

struct InduceTag {
  static constexpr const char* kPrefix = "mpseq-induce-e2e";
};
using InduceTest = ExampleServerTest<InduceTag>;

json body_of(const httplib::Result& r) {
  return json::parse(r->body, nullptr, false);
}

json poll(httplib::Client& c, const std::string& url, std::vector<json>* seen = nullptr) {
  json result;
  for (int i = 0; i < 3000; ++i) {
    auto g = c.Get(url);
    if (!g || g->status != 200) return json{{"status", "http error"}};
    result = body_of(g);
    if (seen) seen->push_back(result);
    const auto status = result.value("status", "");
    if (status != "queued" && status != "running" && status != "cancelling") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return result;
}

TEST_F(InduceTest, PreloadingTheExampleLoadsEveryFileItShould) {
  // The demonstrated moves sit beside the grammar and the library and are no grammar themselves.
  EXPECT_EQ(server_->log().find("preload failed"), std::string::npos) << server_->log();
  EXPECT_NE(server_->log().find("preloaded"), std::string::npos) << server_->log();
}

TEST_F(InduceTest, LearnStoreAndSequenceWithTheLearnedGrammar) {
  auto c = client(60);
  auto request = tictactoe_request();
  request["store"] = true;
  request["name"] = "learned_move";
  auto r = c.Post("/v1/grammars/induce", request.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const auto answer = body_of(r);
  const std::string id = answer["grammar"]["id"];
  EXPECT_EQ(r->get_header_value("Location"), "/v1/grammars/" + id);
  EXPECT_EQ(answer["report"]["demonstrations"], 24);
  EXPECT_EQ(answer["report"]["connectibility"], true);
  EXPECT_NE(answer["text"].get<std::string>().find("@terminal pick_far keywords=stone"), std::string::npos);
  // The stored grammar is what the answer says, and the same request again is the same grammar.
  auto stored = c.Get("/v1/grammars/" + id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(body_of(stored), answer["grammar"]);
  auto again = c.Post("/v1/grammars/induce", request.dump(), "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200) << again->body;
  EXPECT_EQ(body_of(again)["grammar"], answer["grammar"]);

  // Every demonstrated move parses with it.
  for (const auto& s : request["sequences"]) {
    auto p = c.Post("/v1/grammars/learned_move/parse", json{{"sequence", s}}.dump(), "application/json");
    ASSERT_TRUE(p);
    EXPECT_GT(body_of(p)["probability"].get<double>(), 0.0) << s.dump();
  }
  // It sequences at once: the example scene with the learned grammar instead of the written one.
  auto scene = json::parse(read_text_file(source_dir() + "/examples/tictactoe/requests/stone4_field2.json"));
  scene["grammar"] = "learned_move";
  auto seq = c.Post("/v1/sequences", scene.dump(), "application/json");
  ASSERT_TRUE(seq);
  ASSERT_EQ(seq->status, 201) << seq->body;
  const auto solved = body_of(seq);
  EXPECT_EQ(solved["status"], "solved") << seq->body.substr(0, 2000);
  const auto& terminals = solved["sequences"][0]["terminals"];
  ASSERT_EQ(terminals.size(), 5u);
  EXPECT_EQ(terminals[4], "home");
}

TEST_F(InduceTest, AnAsynchronousJobReportsProgressAndEndsWithTheSameGrammar) {
  auto c = client(60);
  auto request = tictactoe_request();
  auto sync = c.Post("/v1/grammars/induce", request.dump(), "application/json");
  ASSERT_TRUE(sync);
  ASSERT_EQ(sync->status, 200) << sync->body;
  request["wait"] = false;
  auto job = c.Post("/v1/grammars/induce", request.dump(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  const auto url = job->get_header_value("Location");
  ASSERT_EQ(url.rfind("/v1/grammars/induce/", 0), 0u);
  EXPECT_TRUE(body_of(job)["progress"]["proposals"].is_number_unsigned()) << job->body;
  const auto result = poll(c, url);
  EXPECT_EQ(result["status"], "finished") << result.dump();
  EXPECT_EQ(result["grammar"], body_of(sync)["grammar"]);
  EXPECT_EQ(result["id"], url.substr(url.rfind('/') + 1));
  // An induction's id is not a sequence's.
  auto as_sequence = c.Get("/v1/sequences/" + result["id"].get<std::string>());
  ASSERT_TRUE(as_sequence);
  EXPECT_EQ(as_sequence->status, 404);
  auto del = c.Delete(url);
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 204);
  auto gone = c.Get(url);
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 404);
}

TEST_F(InduceTest, ALongJobCanBeWatchedAndCancelled) {
  auto c = client(60);
  // 300 distinct demonstrations and a long MCMC: seconds of work, cancelled after progress shows.
  json sequences = json::array();
  for (int k = 0; k < 300; ++k) {
    std::vector<std::string> s;
    for (int i = 0; i < 4 + k % 9; ++i) s.push_back("p" + std::to_string((k * 7 + i * 3) % 13));
    sequences.push_back(s);
  }
  json request = {
      {"sequences", sequences},
      {"wait", false},
      {"options", {{"mcmc_steps", 1000000}, {"mcmc_patience", 1000000}, {"max_proposals", 1000000}}}};
  auto job = c.Post("/v1/grammars/induce", request.dump(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  const auto url = job->get_header_value("Location");
  json status;
  for (int i = 0; i < 1000; ++i) {
    status = body_of(c.Get(url));
    if (status["status"] == "running" && status["progress"]["proposals"].get<int>() > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(status["status"], "running") << status.dump();
  EXPECT_TRUE(status["progress"]["best_score"].is_number()) << status.dump();
  auto cancel = c.Delete(url);
  ASSERT_TRUE(cancel);
  EXPECT_EQ(cancel->status, 202);
  const auto end = poll(c, url);
  EXPECT_EQ(end["status"], "cancelled") << end.dump();
}

TEST_F(InduceTest, BadInputIsAPointedProblem) {
  auto c = client(60);
  const auto expect = [&](const std::string& body, int status, const std::string& pointer) {
    auto r = c.Post("/v1/grammars/induce", body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, status) << body << "\n" << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
    const auto p = body_of(r);
    ASSERT_TRUE(p["errors"].is_array()) << r->body;
    bool found = false;
    for (const auto& e : p["errors"]) found = found || e["pointer"] == pointer;
    EXPECT_TRUE(found) << "no problem at " << pointer << ": " << r->body;
  };
  expect(R"({"sequences": [["a", "b"]})", 400, "");
  expect(R"({"sequences": []})", 422, "/sequences");
  expect(R"({"sequences": [["a", "b"], []]})", 422, "/sequences/1");
  expect(R"({"sequences": [["a", "b"]], "options": {"beam_width": 0}})", 422, "/options/beam_width");
  expect(R"({"sequences": [["a", "b"]], "library": "no_such_library"})", 422, "/library");
  expect(R"({"sequences": [["pick_far", "teleport"]], "library": "tictactoe"})", 422, "/library");
  json long_one = {{"sequences", {std::vector<std::string>(10000, "pick_far")}}};
  expect(long_one.dump(), 422, "/sequences/0");
}

// The CLI, the other transport over the same handler: text and JSON output, and a bad file's line.
TEST(InduceCliTest, TheCommandLineLearnsTheSameGrammarAsTheService) {
  const auto examples = source_dir() + "/examples/tictactoe/";
  const auto text = run_cli("induce --sequences " + examples + "moves.sequences --library " + examples +
                            "library.json --format text");
  EXPECT_EQ(text.status, 0) << text.output;
  EXPECT_NE(text.output.find("START -> PICK close PLACE open home (1.00)"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("@terminal pick_far keywords=stone"), std::string::npos) << text.output;
  const auto as_json = run_cli("induce --sequences " + examples + "moves.sequences --seed 3");
  ASSERT_EQ(as_json.status, 0) << as_json.output;
  const auto answer = json::parse(as_json.output, nullptr, false);
  ASSERT_TRUE(answer.is_object()) << as_json.output;
  EXPECT_EQ(answer["report"]["demonstrations"], 24);
  EXPECT_EQ(answer["report"]["seed"], 3);
  EXPECT_EQ(answer["grammar"]["id"].get<std::string>().size(), 64u);

  const auto dir = make_temp_dir("mpseq-induce-cli");
  std::ofstream(dir + "/bad.txt") << "pick place home\npick pl@ce home\n";
  const auto bad = run_cli("induce --sequences " + dir + "/bad.txt");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("2:6"), std::string::npos) << bad.output;
  std::ofstream(dir + "/empty.txt") << "# nothing demonstrated\n";
  const auto empty = run_cli("induce --sequences " + dir + "/empty.txt");
  EXPECT_EQ(empty.status, 1) << empty.output;
  EXPECT_NE(empty.output.find("no demonstrations"), std::string::npos) << empty.output;
  const auto missing = run_cli("induce --sequences " + dir + "/missing.txt");
  EXPECT_EQ(missing.status, 1) << missing.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mpseq::e2e
