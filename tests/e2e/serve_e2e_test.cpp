// End-to-end: the real `mpseq serve` binary on loopback, talked to over HTTP (httplib::Client) and
// raw sockets for the malformed requests the hardening rules exist for.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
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

std::string example(const std::string& relative) {
  return read_text_file(source_dir() + "/examples/" + relative);
}

const char* kGrammarText =
    "@name e2e_toy\n"
    "START -> a B (0.5) | b (0.5)\n"
    "B -> c (1.0)\n";

struct ServeTag {
  static constexpr const char* kPrefix = "mpseq-e2e";
};
using ServeTest = ExampleServerTest<ServeTag>;

json body_of(const httplib::Result& r) {
  return json::parse(r->body, nullptr, false);
}

void expect_problem(const httplib::Result& r, int status) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_FALSE(r->has_header("EXCEPTION_WHAT"));
  const auto p = body_of(r);
  ASSERT_TRUE(p.is_object()) << r->body;
  EXPECT_EQ(p["status"], status);
  EXPECT_TRUE(p["errors"].is_array());
  EXPECT_EQ(p["request_id"], r->get_header_value("X-Request-Id"));
}

TEST_F(ServeTest, HealthAndReadiness) {
  auto c = client();
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  auto r = c.Get("/readyz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(body_of(r)["status"], "ready");
}

TEST_F(ServeTest, RequestIdIsEchoedWhenValidAndMadeOtherwise) {
  auto c = client();
  auto r = c.Get("/healthz", {{"X-Request-Id", "abc-123.X"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("X-Request-Id"), "abc-123.X");
  auto bad = c.Get("/healthz", {{"X-Request-Id", "has spaces and <script>"}});
  ASSERT_TRUE(bad);
  const auto made = bad->get_header_value("X-Request-Id");
  EXPECT_EQ(made.size(), 32u);
  EXPECT_EQ(made.find_first_not_of("0123456789abcdef"), std::string::npos);
}

TEST_F(ServeTest, GrammarUploadIsContentAddressedAndIdempotent) {
  auto c = client();
  auto first = c.Post("/v1/grammars", kGrammarText, "text/plain");
  ASSERT_TRUE(first);
  ASSERT_TRUE(first->status == 201 || first->status == 200) << first->body;
  const auto id = body_of(first)["id"].get<std::string>();
  EXPECT_EQ(id.size(), 64u);
  EXPECT_EQ(first->get_header_value("Location"), "/v1/grammars/" + id);
  auto again = c.Post("/v1/grammars", kGrammarText, "text/plain");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
  EXPECT_EQ(body_of(again)["id"], id);
  // The JSON form of the same grammar is the same resource.
  auto as_json = body_of(first);
  as_json.erase("id");
  auto third = c.Post("/v1/grammars", as_json.dump(), "application/json");
  ASSERT_TRUE(third);
  EXPECT_EQ(third->status, 200) << third->body;
  EXPECT_EQ(body_of(third)["id"], id);

  auto got = c.Get("/v1/grammars/" + id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, 200);
  const auto etag = got->get_header_value("ETag");
  EXPECT_EQ(etag, "\"" + id + "\"");
  auto not_modified = c.Get("/v1/grammars/" + id, {{"If-None-Match", etag}});
  ASSERT_TRUE(not_modified);
  EXPECT_EQ(not_modified->status, 304);
  auto by_name = c.Get("/v1/grammars/e2e_toy");
  ASSERT_TRUE(by_name);
  EXPECT_EQ(body_of(by_name)["id"], id);
  auto text = c.Get("/v1/grammars/" + id, {{"Accept", "text/plain"}});
  ASSERT_TRUE(text);
  EXPECT_EQ(text->status, 200);
  EXPECT_NE(text->body.find("START -> a B"), std::string::npos) << text->body;
  EXPECT_EQ(text->get_header_value("Content-Type").rfind("text/plain", 0), 0u);

  auto del = c.Delete("/v1/grammars/" + id);
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 204);
  expect_problem(c.Get("/v1/grammars/" + id), 404);
}

TEST_F(ServeTest, InvalidUploadsArePointedProblems) {
  auto c = client();
  auto r = c.Post("/v1/grammars", R"({"rules": [{"lhs": "S", "rhs": [], "p": 2}]})", "application/json");
  expect_problem(r, 422);
  bool saw_pointer = false;
  const auto problem = body_of(r);
  for (const auto& e : problem["errors"])
    if (e["pointer"].get<std::string>().rfind("/rules/0", 0) == 0) saw_pointer = true;
  EXPECT_TRUE(saw_pointer) << r->body;
  expect_problem(c.Post("/v1/libraries", "{not json", "application/json"), 400);
  auto text = c.Post("/v1/grammars", "START -> -> (", "text/plain");
  ASSERT_TRUE(text);
  EXPECT_GE(text->status, 400);
  EXPECT_LT(text->status, 500);
}

TEST_F(ServeTest, ListingPaginatesWithLinkHeader) {
  auto c = client();
  for (int i = 0; i < 3; ++i) {
    const std::string g = "@name page" + std::to_string(i) + "\nS -> t" + std::to_string(i) + " (1.0)\n";
    auto r = c.Post("/v1/grammars", g, "text/plain");
    ASSERT_TRUE(r);
    ASSERT_LT(r->status, 300) << r->body;
  }
  std::set<std::string> seen;
  std::string next = "/v1/grammars?limit=2";
  int pages = 0;
  while (!next.empty() && pages < 50) {
    auto r = c.Get(next);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const auto page = body_of(r);
    EXPECT_LE(page["items"].size(), 2u);
    for (const auto& item : page["items"]) EXPECT_TRUE(seen.insert(item["id"]).second) << "listed twice";
    const auto link = r->get_header_value("Link");
    if (page["next"].is_null()) {
      EXPECT_TRUE(link.empty());
      next.clear();
    } else {
      EXPECT_NE(link.find("rel=\"next\""), std::string::npos);
      next = link.substr(1, link.find('>') - 1);
    }
    ++pages;
  }
  EXPECT_GE(seen.size(), 4u);  // the preloaded grammar and the three above
  expect_problem(c.Get("/v1/grammars?limit=0"), 400);
  expect_problem(c.Get("/v1/grammars?cursor=abc"), 400);
}

TEST_F(ServeTest, LibraryCrudAndCondition) {
  auto c = client();
  const auto library = example("tictactoe/library.json");
  auto up = c.Post("/v1/libraries", library, "application/json");
  ASSERT_TRUE(up);
  EXPECT_EQ(up->status, 200) << "preloaded already";
  const auto id = body_of(up)["id"].get<std::string>();
  auto list = c.Get("/v1/libraries");
  ASSERT_TRUE(list);
  EXPECT_NE(list->body.find(id), std::string::npos);
  auto lib = body_of(c.Get("/v1/libraries/" + id));
  ASSERT_TRUE(lib["primitives"].is_object());
  const std::string primitive = lib["primitives"].begin().key();
  json point = json::object();
  point[lib["dims"][0].get<std::string>()] = 0.3;
  auto cond = c.Post("/v1/libraries/" + id + "/primitives/" + primitive + "/condition",
                     json{{"points", {{{"point", point}, {"phase", 0.5}}}}}.dump(), "application/json");
  ASSERT_TRUE(cond);
  EXPECT_EQ(cond->status, 200) << cond->body;
  EXPECT_TRUE(body_of(cond).contains("points"));
  expect_problem(c.Post("/v1/libraries/" + id + "/primitives/no_such/condition", R"({"points": []})",
                        "application/json"),
                 404);
  expect_problem(c.Post("/v1/libraries/" + id + "/primitives/" + primitive + "/condition", R"({"points": 3})",
                        "application/json"),
                 422);
}

TEST_F(ServeTest, LearnParseSample) {
  auto c = client();
  json demos = {
      {"dims", {"x"}},
      {"basis", {{"n", 4}}},
      {"demonstrations", {{{"points", {{0.0}, {0.5}, {1.0}}}}, {{"points", {{0.1}, {0.6}, {1.1}, {1.2}}}}}}};
  auto learned = c.Post("/v1/libraries/learn", demos.dump(), "application/json");
  ASSERT_TRUE(learned);
  EXPECT_EQ(learned->status, 200) << learned->body;
  EXPECT_EQ(body_of(learned)["type"], "promp");

  auto parsed =
      c.Post("/v1/grammars/tictactoe/parse",
             R"({"sequence": ["pick_far", "close", "place_left", "open", "home"]})", "application/json");
  ASSERT_TRUE(parsed);
  ASSERT_EQ(parsed->status, 200) << parsed->body;
  // The paper's grammar: 1.0 * 0.6 * 0.47 * 1.0 = 0.282.
  EXPECT_NEAR(body_of(parsed)["probability"].get<double>(), 0.6 * 0.47, 1e-9);
  auto outside = c.Post("/v1/grammars/tictactoe/parse", R"({"sequence": ["home"]})", "application/json");
  ASSERT_TRUE(outside);
  EXPECT_EQ(outside->status, 200);
  EXPECT_EQ(body_of(outside)["probability"].get<double>(), 0.0);

  auto sampled = c.Post("/v1/grammars/tictactoe/sample", R"({"n": 5, "seed": 3})", "application/json");
  ASSERT_TRUE(sampled);
  ASSERT_EQ(sampled->status, 200) << sampled->body;
  EXPECT_EQ(body_of(sampled)["samples"].size(), 5u);
  auto same = c.Post("/v1/grammars/tictactoe/sample", R"({"n": 5, "seed": 3})", "application/json");
  EXPECT_EQ(body_of(same)["samples"], body_of(sampled)["samples"]);
  expect_problem(c.Post("/v1/grammars/no_such_grammar/sample", "{}", "application/json"), 404);
}

TEST_F(ServeTest, SequencesSyncAndAsync) {
  auto c = client();
  auto request = json::parse(example("tictactoe/requests/stone0_field6.json"));
  auto r = c.Post("/v1/sequences", request.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const auto location = r->get_header_value("Location");
  const auto created = body_of(r);
  EXPECT_EQ(location, "/v1/sequences/" + created["id"].get<std::string>());
  EXPECT_EQ(created["status"], "solved");
  auto again = c.Get(location);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
  EXPECT_EQ(body_of(again), created);

  request["wait"] = false;
  auto job = c.Post("/v1/sequences", request.dump(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  const auto job_url = job->get_header_value("Location");
  json result;
  for (int i = 0; i < 500; ++i) {
    auto g = c.Get(job_url);
    ASSERT_TRUE(g);
    ASSERT_EQ(g->status, 200);
    result = body_of(g);
    if (result["status"] != "queued" && result["status"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(result["status"], "solved") << result.dump();
  // The same seed gives the same sequences, whichever way they were asked for.
  EXPECT_EQ(result["sequences"][0]["terminals"], created["sequences"][0]["terminals"]);
  auto del = c.Delete(job_url);
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 204);
  expect_problem(c.Get(job_url), 404);
  expect_problem(c.Post("/v1/sequences", R"({"grammar": 5})", "application/json"), 422);
}

TEST_F(ServeTest, TicTacToe) {
  auto c = client();
  auto layout = c.Get("/v1/tictactoe/layout");
  ASSERT_TRUE(layout);
  EXPECT_EQ(layout->status, 200);
  EXPECT_EQ(body_of(layout)["fields"].size(), 9u);
  auto move = c.Post("/v1/tictactoe/move", R"({"board": "X........", "seed": 1})", "application/json");
  ASSERT_TRUE(move);
  ASSERT_EQ(move->status, 200) << move->body;
  const auto m = body_of(move);
  const auto board = m["board"].get<std::string>();
  EXPECT_EQ(board.size(), 9u);
  EXPECT_EQ(std::count(board.begin(), board.end(), 'O'), 1) << board;
  auto bad = c.Post("/v1/tictactoe/move", R"({"board": "XXXXXXXXZ"})", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_GE(bad->status, 400);
  EXPECT_LT(bad->status, 500);
}

TEST_F(ServeTest, MetricsOpenApiSchemasAndWebUi) {
  auto c = client();
  ASSERT_TRUE(c.Get("/healthz"));
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->status, 200);
  for (const char* name : {"mpseq_http_requests_total", "mpseq_http_request_duration_seconds_bucket",
                           "mpseq_evaluation_queue_depth", "mpseq_evaluations_total"})
    EXPECT_NE(m->body.find(name), std::string::npos) << name;
  EXPECT_NE(m->body.find("route=\"/healthz\""), std::string::npos);
  auto o = c.Get("/openapi.json");
  ASSERT_TRUE(o);
  EXPECT_EQ(body_of(o)["openapi"], "3.1.0");
  auto s = c.Get("/v1/schemas/grammar.json");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, 200);
  EXPECT_EQ(body_of(s)["title"], "Grammar");
  expect_problem(c.Get("/v1/schemas/nope.json"), 404);
  if (std::filesystem::exists(source_dir() + "/server/web/index.html")) {
    auto ui = c.Get("/");
    ASSERT_TRUE(ui);
    EXPECT_EQ(ui->status, 200);
    EXPECT_EQ(ui->get_header_value("Content-Type"), "text/html; charset=utf-8");
  }
  if (std::filesystem::exists(source_dir() + "/server/web/tictactoe.html")) {
    auto t = c.Get("/tictactoe");
    ASSERT_TRUE(t);
    EXPECT_EQ(t->status, 200);
  }
  for (const char* attack : {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/..%2fCMakeLists.txt",
                             "/.hidden", "/index.html%00.png", "/js/../../CMakeLists.txt"}) {
    auto r = c.Get(attack);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << attack;
    EXPECT_EQ(r->body.find("cmake_minimum_required"), std::string::npos) << attack;
  }
}

// Every path of /openapi.json is routed: with its parameters filled in, no method answers the
// router's own "no route" 404 or 405.
TEST_F(ServeTest, EveryOpenApiRouteIsRouted) {
  auto c = client();
  const auto doc = body_of(c.Get("/openapi.json"));
  ASSERT_TRUE(doc["paths"].is_object());
  int checked = 0;
  for (const auto& [path, methods] : doc["paths"].items()) {
    std::string concrete = path;
    for (const auto& [from, to] :
         std::vector<std::pair<std::string, std::string>>{{"{id}", "tictactoe"}, {"{name}", "grammar"}}) {
      for (auto at = concrete.find(from); at != std::string::npos; at = concrete.find(from))
        concrete.replace(at, from.size(), to);
    }
    for (const auto& [method, op] : methods.items()) {
      if (method != "get" && method != "post" && method != "delete") continue;
      auto r = method == "get"    ? c.Get(concrete)
               : method == "post" ? c.Post(concrete, "{}", "application/json")
                                  : c.Delete(concrete + "-not-there");
      ASSERT_TRUE(r) << method << " " << concrete;
      EXPECT_NE(r->status, 405) << method << " " << concrete;
      EXPECT_EQ(r->body.find("no route for"), std::string::npos)
          << method << " " << concrete << ": " << r->body;
      EXPECT_LT(r->status, 500) << method << " " << concrete << ": " << r->body;
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

TEST_F(ServeTest, ConcurrentClients) {
  constexpr int kClients = 8, kRequests = 15;
  std::atomic<int> ok{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kClients; ++t)
    threads.emplace_back([&, t] {
      auto c = client();
      for (int i = 0; i < kRequests; ++i) {
        const std::string g = "@name concurrent\nS -> x" + std::to_string(t) + " (1.0)\n";
        auto up = c.Post("/v1/grammars", g, "text/plain");
        auto parse = c.Post("/v1/grammars/tictactoe/parse",
                            R"({"sequence": ["pick_near", "close", "place_left", "open", "home"]})",
                            "application/json");
        if (up && up->status < 300 && parse && parse->status == 200) ++ok;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), kClients * kRequests);
}

std::string status_line(const std::string& response) {
  return response.substr(0, response.find("\r\n"));
}

TEST_F(ServeTest, HardeningRulesStopTheirAttacks) {
  const int port = server_->port();
  struct Attack {
    const char* name;
    std::string request;
    const char* status;
  };
  const std::vector<Attack> attacks = {
      // Chunked body smuggling a second request: refused before the body is read, and the
      // connection closed, so the smuggled GET is never answered.
      {"transfer-encoding",
       "POST /v1/grammars HTTP/1.1\r\nHost: x\r\nContent-Type: text/plain\r\nTransfer-Encoding: "
       "chunked\r\n\r\n"
       "5\r\nhello\r\n0\r\n\r\nGET /healthz HTTP/1.1\r\nHost: x\r\n\r\n",
       "411"},
      {"no content-length", "POST /v1/grammars HTTP/1.1\r\nHost: x\r\nContent-Type: text/plain\r\n\r\n",
       "411"},
      {"duplicate content-length",
       "POST /v1/grammars HTTP/1.1\r\nHost: x\r\nContent-Type: text/plain\r\nContent-Length: "
       "2\r\nContent-Length: 40\r\n\r\nab",
       "400"},
      {"malformed content-length",
       "POST /v1/grammars HTTP/1.1\r\nHost: x\r\nContent-Type: text/plain\r\nContent-Length: 1x\r\n\r\na",
       "400"},
      {"content-encoding",
       "POST /v1/libraries HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Encoding: "
       "gzip\r\nContent-Length: 2\r\n\r\n{}",
       "415"},
      {"unexpected content-type",
       "POST /v1/libraries HTTP/1.1\r\nHost: x\r\nContent-Type: "
       "application/x-www-form-urlencoded\r\nContent-Length: 3\r\n\r\na=b",
       "415"},
      {"text body where only JSON is taken",
       "POST /v1/libraries HTTP/1.1\r\nHost: x\r\nContent-Type: text/plain\r\nContent-Length: 2\r\n\r\n{}",
       "415"},
      {"percent-encoded CRLF in a header",
       "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Note: a%0d%0aSet-Cookie: s=1\r\n\r\n", "400"},
      {"bare CR in a header", "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Note: a\rb\r\n\r\n", "400"},
      {"client REMOTE_ADDR", "GET /healthz HTTP/1.1\r\nHost: x\r\nREMOTE_ADDR: 10.1.2.3\r\n\r\n", "400"},
      {"client LOCAL_ADDR", "GET /healthz HTTP/1.1\r\nHost: x\r\nLOCAL_ADDR: 10.1.2.3\r\n\r\n", "400"},
      {"body over the limit",
       "POST /v1/grammars HTTP/1.1\r\nHost: x\r\nContent-Type: text/plain\r\nContent-Length: "
       "999999999\r\n\r\nS",
       "413"},
      {"body on GET", "GET /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello", "400"},
      // Refused before routing: httplib's regex router recursed once per byte of the path, leaving
      // megabytes of resident stack in every connection thread that saw one.
      {"path over 1 KiB", "GET /v1/grammars/" + std::string(2000, 'a') + " HTTP/1.1\r\nHost: x\r\n\r\n",
       "414"},
  };
  for (const auto& a : attacks) {
    const auto response = raw_exchange(port, a.request);
    EXPECT_EQ(status_line(response).substr(9, 3), a.status) << a.name << ":\n" << response;
    EXPECT_NE(response.find("application/problem+json"), std::string::npos) << a.name;
    EXPECT_EQ(response.find("EXCEPTION_WHAT"), std::string::npos) << a.name;
    EXPECT_EQ(response.find("Set-Cookie"), std::string::npos) << a.name;
    // One response only: nothing smuggled behind the refused request is answered.
    EXPECT_EQ(response.find("HTTP/1.1", 1), std::string::npos) << a.name << ":\n" << response;
  }
}

// A request refused before its body is read is still answered while the client goes on sending a
// large body: the server reads and drops the rest before it closes. Closing on unread bytes reset
// the connection under the client's upload, and a client that stops at a failed send (curl does)
// lost the 411 about 3 times in 10.
TEST_F(ServeTest, ARefusedLargeUploadIsAnsweredNotReset) {
  std::string upload =
      "POST /v1/sequences HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nTransfer-Encoding: "
      "chunked\r\n\r\n";
  const std::string chunk = "4000\r\n" + std::string(0x4000, ' ') + "\r\n";
  while (upload.size() < (6u << 20)) upload += chunk;
  upload += "0\r\n\r\n";
  for (int attempt = 0; attempt < 5; ++attempt) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(server_->port()));
    inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    std::size_t sent = 0;
    int send_error = 0;
    while (sent < upload.size()) {
      const auto n = send(fd, upload.data() + sent, upload.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) {
        send_error = errno;
        break;
      }
      sent += static_cast<std::size_t>(n);
    }
    std::string response;
    char buffer[65536];
    pollfd p{fd, POLLIN, 0};
    while (poll(&p, 1, 5000) > 0) {
      const auto n = recv(fd, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      response.append(buffer, static_cast<std::size_t>(n));
    }
    close(fd);
    EXPECT_EQ(send_error, 0) << "attempt " << attempt << ": the upload was reset after " << sent << " bytes ("
                             << std::strerror(send_error) << ")";
    EXPECT_EQ(status_line(response).substr(0, 12), "HTTP/1.1 411") << "attempt " << attempt;
    EXPECT_EQ(response.find("HTTP/1.1", 1), std::string::npos) << "the dropped body was read as a request";
  }
}

TEST_F(ServeTest, RangeNeverTruncatesAProblem) {
  auto c = client();
  auto r = c.Get("/v1/grammars/not-there", {{"Range", "bytes=0-9"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_TRUE(body_of(r).is_object()) << r->body;
  EXPECT_FALSE(r->has_header("Content-Range"));
  auto ok = c.Get("/healthz", {{"Range", "bytes=0-3"}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(body_of(ok)["status"], "ok");
  const auto raw =
      raw_exchange(server_->port(),
                   "GET /v1/grammars/x HTTP/1.1\r\nHost: x\r\nRange: bytes=zz\r\nConnection: close\r\n\r\n");
  const auto body = raw.substr(raw.find("\r\n\r\n") + 4);
  EXPECT_TRUE(json::parse(body.substr(0, body.rfind('}') + 1), nullptr, false).is_object()) << raw;
}

TEST_F(ServeTest, MethodsAndUnknownRoutes) {
  auto c = client();
  auto r = c.Put("/v1/grammars", "{}", "application/json");
  expect_problem(r, 405);
  EXPECT_NE(r->get_header_value("Allow").find("POST"), std::string::npos);
  expect_problem(c.Get("/v1/nothing"), 404);
  auto raw = raw_exchange(server_->port(), "BREW /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_line(raw).substr(9, 1), "4") << raw;
}

// A store that cannot be opened (its directory would be under a regular file) ends the start with
// exit status 1 and the cause, promptly: it fails after the port is bound, where a stop() that
// httplib's not-yet-running accept loop ignores would leave the process hanging.
TEST(ServeStartTest, AnUnusableDataDirectoryEndsTheStartWithItsCause) {
  const std::string dir = make_temp_dir("mpseq-e2e-baddir");
  std::ofstream(dir + "/file") << "not a directory";
  for (int attempt = 0; attempt < 3; ++attempt) {
    const auto start = std::chrono::steady_clock::now();
    ServerProcess server(dir + "/file/data");
    EXPECT_FALSE(server.wait_ready(std::chrono::milliseconds(10000)));
    EXPECT_EQ(server.terminate(std::chrono::milliseconds(3000)), 1) << server.log();
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(8)) << "the start hung";
    EXPECT_NE(server.log().find("cannot create the data directory"), std::string::npos) << server.log();
  }
  std::filesystem::remove_all(dir);
}

// A burst of clients connecting at once must not overflow the accept queue (httplib's own backlog
// is 5: the SYNs beyond it are dropped and retried by the kernel a second later, the p99 of wrk
// runs against it). With the server stopped nothing is accepted, so exactly the backlog's worth of
// connections completes; 64 must.
TEST(ServeBacklogTest, ABurstOfConnectionsWaitsInTheAcceptQueue) {
  const std::string dir = make_temp_dir("mpseq-e2e-backlog");
  ServerProcess server(dir);
  ASSERT_TRUE(server.wait_ready()) << server.log();
  ASSERT_EQ(kill(server.pid(), SIGSTOP), 0);
  // Whatever fails below, the server runs again and the sockets close (a stopped server would only
  // end by SIGKILL after terminate()'s timeout).
  std::vector<int> fds;
  struct Resume {
    pid_t pid;
    std::vector<int>& fds;
    ~Resume() {
      kill(pid, SIGCONT);
      for (int fd : fds) close(fd);
    }
  } resume{server.pid(), fds};
  constexpr int kClients = 64;
  for (int i = 0; i < kClients; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(server.port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const int rc = connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    ASSERT_TRUE(rc == 0 || errno == EINPROGRESS) << std::strerror(errno);
    fds.push_back(fd);
  }
  // A handshake on loopback takes microseconds; a dropped SYN is retried only after 1 s.
  int connected = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  std::vector<bool> done(kClients, false);
  while (connected < kClients && std::chrono::steady_clock::now() < until) {
    for (int i = 0; i < kClients; ++i) {
      if (done[static_cast<std::size_t>(i)]) continue;
      pollfd p{fds[static_cast<std::size_t>(i)], POLLOUT, 0};
      int error = 0;
      socklen_t len = sizeof error;
      if (poll(&p, 1, 0) == 1 &&
          getsockopt(fds[static_cast<std::size_t>(i)], SOL_SOCKET, SO_ERROR, &error, &len) == 0 &&
          error == 0) {
        done[static_cast<std::size_t>(i)] = true;
        ++connected;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(server.pid(), SIGCONT), 0);
  EXPECT_EQ(connected, kClients) << "connections beyond the listen backlog were dropped";
  for (int fd : fds) close(fd);  // before terminate(): the drain would wait for idle connections
  fds.clear();
  httplib::Client c("127.0.0.1", server.port());
  auto r = c.Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(server.terminate(), 0) << server.log();
  std::filesystem::remove_all(dir);
}

// One JSON line per request at the default level (info), with its route and status; none at
// --log-level warn, where the line's fields are not even built (the load runs use warn).
TEST(ServeLogTest, RequestLinesFollowTheLogLevel) {
  for (const bool quiet : {false, true}) {
    const auto dir = make_temp_dir("mpseq-e2e-log");
    ServerProcess server(
        dir, quiet ? std::vector<std::string>{"--log-level", "warn"} : std::vector<std::string>{});
    ASSERT_TRUE(server.wait_ready()) << server.log();
    httplib::Client c("127.0.0.1", server.port());
    auto h = c.Get("/healthz");
    ASSERT_TRUE(h);
    EXPECT_EQ(h->status, 200);
    auto missing = c.Get("/v1/grammars/no-such-grammar");
    ASSERT_TRUE(missing);
    EXPECT_EQ(missing->status, 404);
    EXPECT_EQ(server.terminate(), 0) << server.log();
    const std::string log = server.log();
    const bool health_line = log.find("\"msg\":\"request\"") != std::string::npos &&
                             log.find("\"route\":\"/healthz\"") != std::string::npos;
    const bool missing_line = log.find("\"status\":404") != std::string::npos;
    EXPECT_EQ(health_line, !quiet) << log;
    EXPECT_EQ(missing_line, !quiet) << log;
  }
}

// A metric's value in Prometheus text ("name{labels} value"), or -1 when the series is missing.
double metric_value(const std::string& text, const std::string& series) {
  const auto at = text.find("\n" + series + " ");
  if (at == std::string::npos) return -1;
  return std::stod(text.substr(at + series.size() + 2));
}

// The same move twice: the second answer's trajectories come from the text cache and its
// adaptations from the adaptation cache, the same bytes; /metrics counts the lookups. With
// --text-cache-mb 0 --adaptation-cache-mb 0 nothing is kept and the answers are the same.
TEST(ServeTextCacheTest, ARepeatedMovesTrajectoriesComeFromTheCacheUnchanged) {
  std::string first_answer;
  for (const bool off : {false, true}) {
    const auto dir = make_temp_dir("mpseq-e2e-cache");
    ServerProcess server(dir,
                         off ? std::vector<std::string>{"--text-cache-mb", "0", "--adaptation-cache-mb", "0"}
                             : std::vector<std::string>{});
    ASSERT_TRUE(server.wait_ready()) << server.log();
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(30, 0);
    const std::string body = R"({"board": "X........", "seed": 5, "options": {"report_elapsed": false}})";
    const std::string adapt_hits = R"(mpseq_adaptation_cache_lookups_total{result="hit"})";
    const std::string adapt_misses = R"(mpseq_adaptation_cache_lookups_total{result="miss"})";
    auto a = c.Post("/v1/tictactoe/move", body, "application/json");
    auto between = c.Get("/metrics");
    auto b = c.Post("/v1/tictactoe/move", body, "application/json");
    ASSERT_TRUE(a && b && between);
    ASSERT_EQ(a->status, 200) << a->body;
    EXPECT_EQ(b->body, a->body);
    if (first_answer.empty()) first_answer = a->body;
    EXPECT_EQ(a->body, first_answer) << "the answer depends on the cache";
    auto m = c.Get("/metrics");
    ASSERT_TRUE(m);
    const double hits = metric_value(m->body, R"(mpseq_text_cache_lookups_total{result="hit"})");
    const double misses = metric_value(m->body, R"(mpseq_text_cache_lookups_total{result="miss"})");
    const double entries = metric_value(m->body, "mpseq_text_cache_entries");
    if (off) {
      EXPECT_EQ(hits, 0) << m->body;
      EXPECT_EQ(misses, 0) << m->body;
      EXPECT_EQ(metric_value(m->body, adapt_hits) + metric_value(m->body, adapt_misses), 0) << m->body;
    } else {
      EXPECT_GE(hits, 41) << m->body;  // the second move's 41 arrays (40 and the phases) at least
      EXPECT_GT(misses, 0) << m->body;
      EXPECT_EQ(hits + misses, 82) << m->body;
      EXPECT_EQ(entries, misses) << m->body;
      EXPECT_GT(metric_value(m->body, "mpseq_text_cache_bytes"), 0) << m->body;
      // The second move adapted nothing anew: every reach, conditioning and trajectory was kept.
      EXPECT_GT(metric_value(between->body, adapt_misses), 0) << between->body;
      EXPECT_EQ(metric_value(m->body, adapt_misses), metric_value(between->body, adapt_misses)) << m->body;
      EXPECT_GT(metric_value(m->body, adapt_hits), metric_value(between->body, adapt_hits)) << m->body;
      EXPECT_GT(metric_value(m->body, "mpseq_adaptation_cache_entries"), 0) << m->body;
      EXPECT_GT(metric_value(m->body, "mpseq_adaptation_cache_bytes"), 0) << m->body;
    }
    EXPECT_EQ(server.terminate(), 0) << server.log();
    std::filesystem::remove_all(dir);
  }
}

// The sanitizers bring their own allocator, which glibc's tunables do not reach.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kGlibcMalloc = false;
#else
constexpr bool kGlibcMalloc = true;
#endif

// `serve` re-executes itself once with glibc's malloc tuned (server/malloc_tuning.hpp), keeps each
// tunable the operator set, and can be told not to; the configuration line says which. Where the
// kernel leaves transparent huge pages to madvise, the tuned server's heap is advised for them.
TEST(ServeMallocTest, ServeTunesGlibcsMallocUnlessTheOperatorChose) {
  const std::string arenas =
      "glibc.malloc.arena_max=" + std::to_string(std::max(2u, std::thread::hardware_concurrency()));
  const std::string ours = "glibc.malloc.tcache_count=200:" + arenas + ":glibc.malloc.hugetlb=1";
  const std::string all_theirs =
      "glibc.malloc.tcache_count=9:glibc.malloc.arena_max=1:glibc.malloc.hugetlb=0";
  struct Case {
    std::map<std::string, std::string> env;
    std::string malloc;  // the configuration line's "malloc"
    bool re_executed;
  };
  const std::vector<Case> cases = {{{}, ours, true},
                                   {{{"GLIBC_TUNABLES", "glibc.malloc.tcache_count=9"}},
                                    "glibc.malloc.tcache_count=9:" + arenas + ":glibc.malloc.hugetlb=1",
                                    true},
                                   {{{"GLIBC_TUNABLES", all_theirs}}, all_theirs, false},
                                   {{{"MPSEQ_MALLOC_TUNING", "off"}}, "glibc default", false}};
  const bool thp_by_madvise =
      read_text_file("/sys/kernel/mm/transparent_hugepage/enabled").find("[madvise]") != std::string::npos;
  for (const auto& [env, malloc, re_executed] : cases) {
    const auto dir = make_temp_dir("mpseq-e2e-malloc");
    ServerProcess server(dir, {}, env);
    ASSERT_TRUE(server.wait_ready()) << server.log();
    httplib::Client c("127.0.0.1", server.port());
    auto h = c.Get("/healthz");
    ASSERT_TRUE(h);
    EXPECT_EQ(h->status, 200);
    // The process serving is the re-executed one (same pid). glibc cuts GLIBC_TUNABLES short in
    // /proc/PID/environ as it reads it, so the configuration line says which tunables it had, and
    // the last of them is seen at work in the heap's advice.
    const std::string proc = "/proc/" + std::to_string(server.pid());
    const std::string environ = read_text_file(proc + "/environ");
    EXPECT_EQ(environ.find(std::string("MPSEQ_MALLOC_TUNED=1") + '\0') != std::string::npos, re_executed)
        << "re-executed only when the operator left a tunable unset and did not switch it off";
    if (thp_by_madvise && kGlibcMalloc) {
      const bool advised = read_text_file(proc + "/smaps").find(" hg") != std::string::npos;
      EXPECT_EQ(advised, malloc.find("hugetlb=1") != std::string::npos) << "huge pages advised by glibc";
    }
    EXPECT_EQ(server.terminate(), 0) << server.log();
    EXPECT_NE(server.log().find("\"malloc\":\"" + malloc + "\""), std::string::npos) << server.log();
    std::filesystem::remove_all(dir);
  }
}

TEST(ServeRestartTest, RestartOnTheSameDataDirKeepsEverything) {
  const auto dir = make_temp_dir("mpseq-e2e-restart");
  std::string grammar_id, library_id, sequence_url;
  json sequence;
  {
    ServerProcess server(dir);
    ASSERT_TRUE(server.wait_ready()) << server.log();
    httplib::Client c("127.0.0.1", server.port());
    auto g = c.Post("/v1/grammars", example("tictactoe/grammar.txt"), "text/plain");
    ASSERT_TRUE(g);
    ASSERT_EQ(g->status, 201) << g->body;
    grammar_id = body_of(g)["id"];
    auto l = c.Post("/v1/libraries", example("tictactoe/library.json"), "application/json");
    ASSERT_TRUE(l);
    ASSERT_EQ(l->status, 201) << l->body;
    library_id = body_of(l)["id"];
    auto s = c.Post("/v1/sequences", example("tictactoe/requests/stone0_field6.json"), "application/json");
    ASSERT_TRUE(s);
    ASSERT_EQ(s->status, 201) << s->body;
    sequence_url = s->get_header_value("Location");
    sequence = body_of(s);
    EXPECT_EQ(server.terminate(), 0) << server.log();
    EXPECT_NE(server.log().find("\"msg\":\"stopped\""), std::string::npos);
  }
  {
    ServerProcess server(dir);
    ASSERT_TRUE(server.wait_ready()) << server.log();
    httplib::Client c("127.0.0.1", server.port());
    auto g = c.Get("/v1/grammars/tictactoe");
    ASSERT_TRUE(g);
    EXPECT_EQ(g->status, 200);
    EXPECT_EQ(body_of(g)["id"], grammar_id);
    auto l = c.Get("/v1/libraries/" + library_id);
    ASSERT_TRUE(l);
    EXPECT_EQ(l->status, 200);
    auto s = c.Get(sequence_url);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->status, 200);
    EXPECT_EQ(body_of(s), sequence);
    auto again = c.Post("/v1/grammars", example("tictactoe/grammar.txt"), "text/plain");
    ASSERT_TRUE(again);
    EXPECT_EQ(again->status, 200);
    // The stored grammar still evaluates after the restart.
    auto fresh =
        c.Post("/v1/sequences", example("tictactoe/requests/stone0_field6.json"), "application/json");
    ASSERT_TRUE(fresh);
    EXPECT_EQ(fresh->status, 201);
    EXPECT_EQ(body_of(fresh)["sequences"], sequence["sequences"]);
    EXPECT_EQ(server.terminate(), 0);
  }
  {
    // A second server on a data directory in use is refused.
    ServerProcess first(dir);
    ASSERT_TRUE(first.wait_ready()) << first.log();
    ServerProcess second(dir);
    EXPECT_FALSE(second.wait_ready(std::chrono::milliseconds(5000)));
    EXPECT_NE(second.log().find("in use"), std::string::npos) << second.log();
    EXPECT_EQ(first.terminate(), 0);
  }
  std::filesystem::remove_all(dir);
}

TEST(ServeAuthTest, WritesNeedTheBearerTokenAndItIsNeverLogged) {
  const auto dir = make_temp_dir("mpseq-e2e-auth");
  const std::string token = "s3cret-token-for-e2e";
  ServerProcess server(dir, {"--cors-origin", "https://ui.example"}, {{"MPSEQ_API_TOKEN", token}});
  ASSERT_TRUE(server.wait_ready()) << server.log();
  httplib::Client c("127.0.0.1", server.port());
  auto anonymous = c.Post("/v1/grammars", kGrammarText, "text/plain");
  expect_problem(anonymous, 401);
  EXPECT_EQ(anonymous->get_header_value("WWW-Authenticate").rfind("Bearer", 0), 0u);
  expect_problem(c.Post("/v1/grammars", {{"Authorization", "Basic " + token}}, kGrammarText, "text/plain"),
                 401);
  auto wrong =
      c.Post("/v1/grammars", {{"Authorization", "Bearer " + token + "x"}}, kGrammarText, "text/plain");
  expect_problem(wrong, 401);
  auto right = c.Post("/v1/grammars", {{"Authorization", "Bearer " + token}}, kGrammarText, "text/plain");
  ASSERT_TRUE(right);
  EXPECT_EQ(right->status, 201) << right->body;
  auto read = c.Get("/v1/grammars");
  ASSERT_TRUE(read);
  EXPECT_EQ(read->status, 200) << "reads are open unless --auth-reads";
  auto del = c.Delete("/v1/grammars/e2e_toy");
  expect_problem(del, 401);
  // CORS: the allowed origin gets the headers, another gets none (and its preflight is refused).
  auto allowed = c.Get("/healthz", {{"Origin", "https://ui.example"}});
  ASSERT_TRUE(allowed);
  EXPECT_EQ(allowed->get_header_value("Access-Control-Allow-Origin"), "https://ui.example");
  auto other = c.Get("/healthz", {{"Origin", "https://evil.example"}});
  ASSERT_TRUE(other);
  EXPECT_FALSE(other->has_header("Access-Control-Allow-Origin"));
  auto preflight = c.Options("/v1/grammars",
                             {{"Origin", "https://evil.example"}, {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(preflight);
  EXPECT_EQ(preflight->status, 403);
  auto good_preflight = c.Options(
      "/v1/grammars", {{"Origin", "https://ui.example"}, {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(good_preflight);
  EXPECT_EQ(good_preflight->status, 204);
  EXPECT_NE(good_preflight->get_header_value("Access-Control-Allow-Headers").find("Authorization"),
            std::string::npos);
  EXPECT_EQ(server.terminate(), 0);
  EXPECT_EQ(server.log().find(token), std::string::npos) << "the token leaked into the log";
  EXPECT_NE(server.log().find("<redacted>"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ServeAuthTest, AuthReadsAndTokenFile) {
  const auto dir = make_temp_dir("mpseq-e2e-authreads");
  const auto token_file = dir + "/token";
  std::ofstream(token_file) << "file-token\n";
  ServerProcess server(dir + "/data", {"--api-token-file", token_file, "--auth-reads"});
  ASSERT_TRUE(server.wait_ready()) << server.log();
  httplib::Client c("127.0.0.1", server.port());
  expect_problem(c.Get("/v1/grammars"), 401);
  auto ok = c.Get("/v1/grammars", {{"Authorization", "Bearer file-token"}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200) << "health stays open for probes";
  EXPECT_EQ(server.terminate(), 0);
  std::filesystem::remove_all(dir);
}

// A request that keeps one pool thread busy until its deadline: an ambiguous recursive grammar over
// one wide primitive that chains with itself anywhere, and a via-point 50 σ away that every
// derivation misses, so the search only ends at the deadline.
json slow_request(int deadline_ms) {
  json r;
  r["grammar"] = {
      {"name", "busy"},
      {"start", {"S"}},
      {"rules",
       {{{"lhs", "S"}, {"rhs", {"S", "S"}}, {"p", 0.5}}, {{"lhs", "S"}, {"rhs", {"step"}}, {"p", 0.5}}}}};
  r["library"] = {{"name", "wide"},
                  {"dims", {"x"}},
                  {"primitives",
                   {{"step",
                     {{"type", "promp"},
                      {"basis", {{"n", 2}, {"overlap", 0.7}}},
                      {"mean", {0.0, 0.0}},
                      {"cov", {{1.0, 0.0}, {0.0, 1.0}}},
                      {"noise", 1e-6}}}}}};
  r["transition"] = {{"x", 0.0}};
  r["viapoints"] = {{{"point", {{"x", 50.0}}}, {"label", "unreachable"}}};
  r["options"] = {{"deadline_ms", deadline_ms}, {"max_evaluations", 1000000000}, {"max_depth", 40}};
  return r;
}

TEST(ServePoolTest, AFullQueueAnswers503WithRetryAfterAndTheQueuedWorkStillFinishes) {
  const auto dir = make_temp_dir("mpseq-e2e-pool");
  ServerProcess server(dir, {"--threads", "1", "--queue", "1"});
  ASSERT_TRUE(server.wait_ready()) << server.log();
  const auto body = slow_request(1500).dump();
  struct Answer {
    int status = 0;
    std::string body;
  };
  auto post = [&](Answer* out) {
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(30, 0);
    if (auto r = c.Post("/v1/sequences", body, "application/json")) *out = {r->status, r->body};
  };
  Answer running, queued;
  std::thread first(post, &running);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the first holds the only thread
  std::thread second(post, &queued);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the second holds the only queue slot
  httplib::Client c("127.0.0.1", server.port());
  auto rejected = c.Post("/v1/sequences", body, "application/json");
  ASSERT_TRUE(rejected);
  EXPECT_EQ(rejected->status, 503) << rejected->body;
  EXPECT_EQ(rejected->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_FALSE(rejected->get_header_value("Retry-After").empty());
  first.join();
  second.join();
  for (const auto* r : {&running, &queued}) {
    EXPECT_EQ(r->status, 201) << r->body;
    EXPECT_EQ(json::parse(r->body, nullptr, false)["status"], "budget_exhausted") << r->body;
  }
  // Once the pool is free again, the same request is accepted.
  auto again = c.Post("/v1/sequences", slow_request(100).dump(), "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 201) << again->body;
  EXPECT_EQ(server.terminate(), 0);
  std::filesystem::remove_all(dir);
}

// A request may ask for a longer deadline than the server's --deadline-ms; the server's wins, for a
// request that waits and for a job alike ("wait" is the server's and never reaches the engine).
TEST(ServePoolTest, TheServersDeadlineCapsARequestsOwn) {
  const auto dir = make_temp_dir("mpseq-e2e-deadline");
  ServerProcess server(dir, {"--deadline-ms", "300"});
  ASSERT_TRUE(server.wait_ready()) << server.log();
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(30, 0);
  const auto start = std::chrono::steady_clock::now();
  auto waited = c.Post("/v1/sequences", slow_request(20000).dump(), "application/json");
  ASSERT_TRUE(waited);
  ASSERT_EQ(waited->status, 201) << waited->body;
  const json answer = json::parse(waited->body);
  EXPECT_EQ(answer["status"], "budget_exhausted") << waited->body;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5))
      << "the 20 s the request asked for";

  json async = slow_request(20000);
  async["wait"] = false;
  auto job = c.Post("/v1/sequences", async.dump(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  json result;
  for (int i = 0; i < 250; ++i) {
    auto g = c.Get(job->get_header_value("Location"));
    ASSERT_TRUE(g);
    result = json::parse(g->body);
    if (result["status"] != "queued" && result["status"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(result["status"], "budget_exhausted") << result.dump();
  EXPECT_EQ(server.terminate(), 0);
  std::filesystem::remove_all(dir);
}

TEST(ServePoolTest, AnEvaluationIsCancelledWhenItsClientGoesAway) {
  const auto dir = make_temp_dir("mpseq-e2e-cancel");
  ServerProcess server(dir, {"--threads", "1"});
  ASSERT_TRUE(server.wait_ready()) << server.log();
  const auto body = slow_request(20000).dump();
  const auto start = std::chrono::steady_clock::now();
  // The client sends the request and hangs up after 300 ms, long before the 20 s deadline.
  raw_exchange(
      server.port(),
      "POST /v1/sequences HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
          std::to_string(body.size()) + "\r\n\r\n" + body,
      std::chrono::milliseconds(300));
  httplib::Client c("127.0.0.1", server.port());
  const std::string cancelled = "mpseq_evaluations_total{kind=\"sequence\",outcome=\"cancelled\"} 1";
  bool seen = false;
  while (!seen && std::chrono::steady_clock::now() - start < std::chrono::seconds(10)) {
    auto m = c.Get("/metrics");
    ASSERT_TRUE(m);
    seen = m->body.find(cancelled) != std::string::npos;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(seen) << "the evaluation ran on after its client left";
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  // The only pool thread is free again: a short request is answered at once.
  auto again = c.Post("/v1/sequences", slow_request(100).dump(), "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 201) << again->body;
  EXPECT_EQ(server.terminate(), 0);
  std::filesystem::remove_all(dir);
}

TEST(ServeDrainTest, SigtermFinishesInFlightWorkThenStops) {
  const auto dir = make_temp_dir("mpseq-e2e-drain");
  std::string job_url;
  {
    ServerProcess server(dir, {"--preload", source_dir() + "/examples/tictactoe"});
    ASSERT_TRUE(server.wait_ready()) << server.log();
    httplib::Client c("127.0.0.1", server.port());
    auto request = json::parse(example("tictactoe/requests/stone0_field6.json"));
    request["wait"] = false;
    auto job = c.Post("/v1/sequences", request.dump(), "application/json");
    ASSERT_TRUE(job);
    ASSERT_EQ(job->status, 202);
    job_url = job->get_header_value("Location");
    // SIGTERM right away: the job still finishes and its result reaches the store before exit.
    EXPECT_EQ(server.terminate(), 0) << server.log();
    const auto log = server.log();
    ASSERT_NE(log.find("\"msg\":\"draining\""), std::string::npos);
    EXPECT_LT(log.find("\"msg\":\"draining\""), log.find("\"msg\":\"stopped\""));
  }
  ServerProcess server(dir);
  ASSERT_TRUE(server.wait_ready()) << server.log();
  httplib::Client c("127.0.0.1", server.port());
  auto result = c.Get(job_url);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200) << result->body;
  EXPECT_EQ(body_of(result)["status"], "solved");
  EXPECT_EQ(server.terminate(), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mpseq::e2e
