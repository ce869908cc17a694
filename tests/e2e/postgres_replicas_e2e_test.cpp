// End-to-end: two real `mpseq serve` replicas on one real PostgreSQL (started by the test, see
// tests/support/store/postgres_server.hpp). What one replica is told, the other knows: uploads, names,
// deletes, sequence results, and jobs — polled and cancelled through either, and finished by the
// survivor when the replica running one is killed or shut down. An outage of the database is answered 503
// with Retry-After, and the replicas resume by themselves.
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server_process.hpp"
#include "support/store/postgres_server.hpp"

namespace mpseq::e2e {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

double metric_value(const std::string& text, const std::string& series) {
  const auto at = text.find("\n" + series + " ");
  return at == std::string::npos ? -1.0 : std::stod(text.substr(at + series.size() + 2));
}

// A long induction: it runs until the server's deadline (--deadline-ms) and answers the best
// grammar found by then.
std::string long_induction() {
  json sequences = json::array();
  for (int k = 0; k < 300; ++k) {
    std::vector<std::string> s;
    for (int i = 0; i < 4 + k % 9; ++i) s.push_back("p" + std::to_string((k * 7 + i * 3) % 13));
    sequences.push_back(s);
  }
  return json{{"sequences", sequences},
              {"wait", false},
              {"options", {{"mcmc_steps", 1000000}, {"mcmc_patience", 1000000}, {"max_proposals", 1000000}}}}
      .dump();
}

class PostgresReplicas : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    pg_ = testing::PostgresServer::start_new(error);
    ASSERT_TRUE(pg_) << error;
    database_ = pg_->create_database();
    for (auto* replica : {&a_, &b_}) start(*replica);
  }
  void TearDown() override {
    for (auto* replica : {&a_, &b_})
      if (*replica) (*replica)->terminate();
    for (const auto& dir : dirs_) std::filesystem::remove_all(dir);
  }
  void start(std::unique_ptr<ServerProcess>& replica) {
    dirs_.push_back(make_temp_dir("mpseq-pg-e2e"));
    replica = std::make_unique<ServerProcess>(
        dirs_.back(),
        std::vector<std::string>{"--store", pg_->uri(database_), "--preload",
                                 source_dir() + "/examples/tictactoe", "--threads", "1", "--job-lease-ms",
                                 "1500", "--deadline-ms", "3000", "--drain-timeout", "0"});
    ASSERT_TRUE(replica->wait_ready()) << replica->log();
  }
  httplib::Client client(const std::unique_ptr<ServerProcess>& replica) const {
    httplib::Client c("127.0.0.1", replica->port());
    c.set_read_timeout(30, 0);
    c.set_connection_timeout(5, 0);
    return c;
  }
  // GET url until the job status satisfies `done` (or ~20 s pass); the last status read.
  template <class Done>
  static json poll_until(httplib::Client& c, const std::string& url, Done done,
                         std::chrono::milliseconds step) {
    json last;
    for (int i = 0; i < 400; ++i) {
      auto g = c.Get(url);
      if (g && g->status == 200) {
        last = json::parse(g->body, nullptr, false);
        if (done(last)) return last;
      }
      std::this_thread::sleep_for(step);
    }
    return last;
  }
  static json poll_to_end(httplib::Client& c, const std::string& url) {
    return poll_until(
        c, url,
        [](const json& j) {
          const auto s = j.value("status", "");
          return s != "queued" && s != "running" && s != "cancelling";
        },
        50ms);
  }
  static json wait_running(httplib::Client& c, const std::string& url) {
    return poll_until(
        c, url,
        [](const json& j) { return j["status"] == "running" && j["progress"]["proposals"].get<int>() > 0; },
        25ms);
  }
  std::unique_ptr<testing::PostgresServer> pg_;
  std::string database_;
  std::vector<std::string> dirs_;
  std::unique_ptr<ServerProcess> a_;
  std::unique_ptr<ServerProcess> b_;
};

TEST_F(PostgresReplicas, WhatOneReplicaStoresTheOtherServes) {
  auto a = client(a_);
  auto b = client(b_);
  const auto grammar = R"({"name": "shared", "rules": [{"lhs": "S", "rhs": ["a", "b"], "p": 1}]})";
  auto up = a.Post("/v1/grammars", grammar, "application/json");
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 201) << up->body;
  const auto id = json::parse(up->body)["id"].get<std::string>();
  auto by_name = b.Get("/v1/grammars/shared");
  ASSERT_TRUE(by_name);
  ASSERT_EQ(by_name->status, 200) << by_name->body;
  EXPECT_EQ(json::parse(by_name->body)["id"], id);
  auto sampled = b.Post("/v1/grammars/shared/sample", R"({"n": 2, "seed": 1})", "application/json");
  ASSERT_TRUE(sampled);
  EXPECT_EQ(sampled->status, 200) << sampled->body;
  auto listed = b.Get("/v1/grammars?limit=100");
  ASSERT_TRUE(listed);
  EXPECT_NE(listed->body.find(id), std::string::npos);
  // The same upload through B is the same resource.
  auto again = b.Post("/v1/grammars", grammar, "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
  // A sequence computed on A is read on B.
  auto request = read_text_file(source_dir() + "/examples/tictactoe/requests/stone0_field6.json");
  auto seq = a.Post("/v1/sequences", request, "application/json");
  ASSERT_TRUE(seq);
  ASSERT_EQ(seq->status, 201) << seq->body;
  auto read = b.Get(seq->get_header_value("Location"));
  ASSERT_TRUE(read);
  ASSERT_EQ(read->status, 200);
  EXPECT_EQ(json::parse(read->body), json::parse(seq->body));
  // Deleted through B, gone on A.
  auto del = b.Delete("/v1/grammars/" + id);
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 204);
  auto gone = a.Get("/v1/grammars/" + id);
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 404);
  EXPECT_EQ(a.Get("/v1/grammars/shared")->status, 404);
}

TEST_F(PostgresReplicas, AJobSubmittedToOneIsPolledAndCancelledThroughTheOther) {
  auto a = client(a_);
  auto b = client(b_);
  auto job = a.Post("/v1/grammars/induce", long_induction(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  const auto url = job->get_header_value("Location");
  const auto running = wait_running(b, url);
  ASSERT_EQ(running["status"], "running") << running.dump();
  auto cancel = b.Delete(url);
  ASSERT_TRUE(cancel);
  EXPECT_EQ(cancel->status, 202);
  const auto end = poll_to_end(a, url);
  EXPECT_EQ(end["status"], "cancelled") << end.dump();
  EXPECT_EQ(json::parse(b.Get(url)->body)["status"], "cancelled");
}

TEST_F(PostgresReplicas, WhenTheReplicaRunningAJobIsKilledTheOtherFinishesIt) {
  auto a = client(a_);
  auto b = client(b_);
  auto job = a.Post("/v1/grammars/induce", long_induction(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  const auto url = job->get_header_value("Location");
  ASSERT_EQ(wait_running(a, url)["status"], "running");
  // Either replica may have claimed it: kill -9 the one running it.
  const bool on_a = metric_value(a.Get("/metrics")->body, "mpseq_jobs_active") == 1.0;
  auto& victim = on_a ? a_ : b_;
  auto& survivor = on_a ? b_ : a_;
  ASSERT_EQ(metric_value(client(survivor).Get("/metrics")->body, "mpseq_jobs_active"), 0.0);
  ASSERT_EQ(kill(victim->pid(), SIGKILL), 0);
  victim->terminate();
  victim.reset();
  auto s = client(survivor);
  const auto end = poll_to_end(s, url);
  EXPECT_EQ(end["status"], "finished") << end.dump();
  EXPECT_TRUE(end.contains("grammar")) << end.dump();
  EXPECT_EQ(metric_value(s.Get("/metrics")->body, "mpseq_job_lease_takeovers_total"), 1.0);
  EXPECT_EQ(pg_->query(database_, "SELECT count(*) FROM jobs"), "0");
}

// A sequence search cut short by its replica's shutdown (SIGTERM, --drain-timeout 0: cancelled at
// once) answers 200 budget_exhausted with bound "cancelled"; the job is given back rather than
// completed as that, and the other replica runs the whole search, to the server's deadline.
TEST_F(PostgresReplicas, ASequenceJobCutByItsReplicasShutdownIsRunByTheOther) {
  auto a = client(a_);
  const json busy = {
      {"grammar",
       {{"name", "busy"},
        {"start", {"S"}},
        {"rules",
         {{{"lhs", "S"}, {"rhs", {"S", "S"}}, {"p", 0.5}}, {{"lhs", "S"}, {"rhs", {"step"}}, {"p", 0.5}}}}}},
      {"library", json::parse(R"({"name": "line", "dims": ["x"], "primitives": {"step": {"type": "promp",
          "basis": {"n": 2}, "mean": [0.0, 0.0], "cov": [[1.0, 0.0], [0.0, 1.0]], "noise": 1e-6}}})")},
      {"transition", {{"x", 0.0}}},
      {"viapoints", {{{"point", {{"x", 50.0}}}}}},
      {"wait", false},
      {"options", {{"deadline_ms", 20000}, {"max_evaluations", 1000000000}, {"max_depth", 40}}}};
  auto job = a.Post("/v1/sequences", busy.dump(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  const auto url = job->get_header_value("Location");
  const auto running = poll_until(
      a, url,
      [](const json& j) { return j["status"] == "running" && j["progress"]["evaluations"].get<int>() > 0; },
      25ms);
  ASSERT_EQ(running["status"], "running") << running.dump();
  const bool on_a = metric_value(a.Get("/metrics")->body, "mpseq_jobs_active") == 1.0;
  auto& victim = on_a ? a_ : b_;
  auto& survivor = on_a ? b_ : a_;
  EXPECT_EQ(victim->terminate(), 0) << victim->log();
  victim.reset();
  auto s = client(survivor);
  const auto end = poll_to_end(s, url);
  EXPECT_EQ(end["status"], "budget_exhausted") << end.dump().substr(0, 1000);
  EXPECT_EQ(end["bound"], "deadline") << "the survivor ran the whole search: " << end.dump().substr(0, 1000);
  EXPECT_EQ(pg_->query(database_, "SELECT count(*) FROM jobs"), "0");
}

TEST_F(PostgresReplicas, AJobWhoseReplicasAllDiedIsFinishedByTheNextOneToStart) {
  ASSERT_EQ(b_->terminate(), 0) << b_->log();
  b_.reset();
  auto a = client(a_);
  auto job = a.Post("/v1/grammars/induce", long_induction(), "application/json");
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202) << job->body;
  const auto url = job->get_header_value("Location");
  ASSERT_EQ(wait_running(a, url)["status"], "running");
  ASSERT_EQ(kill(a_->pid(), SIGKILL), 0);
  a_->terminate();
  a_.reset();
  // No replica is left; the job waits in the database for the next one.
  EXPECT_EQ(pg_->query(database_, "SELECT count(*) FROM jobs"), "1");
  start(b_);
  auto b = client(b_);
  const auto end = poll_to_end(b, url);
  EXPECT_EQ(end["status"], "finished") << end.dump();
  EXPECT_EQ(pg_->query(database_, "SELECT count(*) FROM jobs"), "0");
}

TEST_F(PostgresReplicas, AThousandConcurrentIdenticalUploadsOverBothReplicasMakeOneRow) {
  const auto grammar = R"({"name": "crowd", "rules": [{"lhs": "S", "rhs": ["c"], "p": 1}]})";
  constexpr int kThreads = 20;
  constexpr int kEach = 50;
  std::atomic<int> created{0}, same{0}, other{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      auto c = client(t % 2 ? a_ : b_);
      for (int i = 0; i < kEach; ++i) {
        auto r = c.Post("/v1/grammars", grammar, "application/json");
        if (r && r->status == 201)
          ++created;
        else if (r && r->status == 200)
          ++same;
        else
          ++other;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(created.load(), 1);
  EXPECT_EQ(same.load(), kThreads * kEach - 1);
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(pg_->query(database_, "SELECT count(*) FROM resources WHERE name = 'crowd'"), "1");
}

TEST_F(PostgresReplicas, ADatabaseOutageIs503WithRetryAfterAndServiceComesBack) {
  std::atomic<bool> stop{false};
  std::atomic<int> ok{0}, unavailable{0}, wrong{0};
  std::mutex mutex;
  std::vector<std::string> acknowledged;  // ids of uploads answered 201
  std::vector<std::string> wrong_answers;
  std::vector<std::thread> load;
  for (int t = 0; t < 4; ++t)
    load.emplace_back([&, t] {
      auto c = client(t % 2 ? a_ : b_);
      c.set_read_timeout(10, 0);
      for (int i = 0; !stop; ++i) {
        const auto body = R"({"name": "load", "rules": [{"lhs": "S", "rhs": ["w)" + std::to_string(t) + "_" +
                          std::to_string(i) + R"("], "p": 1}]})";
        auto up = c.Post("/v1/grammars", body, "application/json");
        auto read = c.Get("/v1/grammars/tictactoe");  // in memory on both replicas: served throughout
        for (const auto* r : {&up, &read}) {
          if (!*r) {
            ++wrong;
            continue;
          }
          const int status = (*r)->status;
          if (status == 200 || status == 201)
            ++ok;
          else if (status == 503 && (*r)->has_header("Retry-After"))
            ++unavailable;
          else {
            ++wrong;
            std::lock_guard lock(mutex);
            wrong_answers.push_back(std::to_string(status) + " " + (*r)->body);
          }
        }
        if (up && up->status == 201) {
          std::lock_guard lock(mutex);
          acknowledged.push_back(json::parse(up->body)["id"]);
        }
        std::this_thread::sleep_for(5ms);
      }
    });
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(pg_->stop());
  std::this_thread::sleep_for(1500ms);
  auto ready = client(a_).Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 503);
  ASSERT_TRUE(pg_->start());
  // Back by itself: uploads succeed again through both replicas.
  bool back = false;
  for (int i = 0; i < 200 && !back; ++i) {
    back = client(a_).Get("/readyz")->status == 200 && client(b_).Get("/readyz")->status == 200;
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(back);
  std::this_thread::sleep_for(500ms);
  stop = true;
  for (auto& t : load) t.join();
  EXPECT_EQ(wrong.load(), 0) << (wrong_answers.empty() ? "" : wrong_answers.front());
  EXPECT_GT(unavailable.load(), 0);  // the outage was seen
  EXPECT_GT(ok.load(), 0);
  // No acknowledged upload was lost.
  ASSERT_FALSE(acknowledged.empty());
  const auto stored = pg_->query(database_, "SELECT count(*) FROM resources WHERE name = 'load'");
  // (More may be stored: an upload committed just as its connection broke is answered 503.)
  EXPECT_GE(std::stoul(stored), std::set<std::string>(acknowledged.begin(), acknowledged.end()).size());
  auto b = client(b_);
  for (const auto& id : acknowledged) EXPECT_EQ(b.Get("/v1/grammars/" + id)->status, 200) << id;
}

}  // namespace
}  // namespace mpseq::e2e
