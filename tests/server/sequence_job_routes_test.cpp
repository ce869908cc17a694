// Asynchronous sequence jobs over HTTP: submitted ("wait": false) they answer 202 with a Location,
// are polled while queued or running, and end as the stored result the synchronous request gives;
// a job cancelled while queued ends cancelled; a full pool is 503 + Retry-After; a finished result
// is deleted once.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/server/in_process_server.hpp"

namespace mpseq::testing {
namespace {

using nlohmann::json;

// The example request (stone 4 to field 2, seed 7) against the uploaded tic-tac-toe example.
json move_request(bool wait) {
  json r = json::parse(source_file("examples/tictactoe/requests/stone4_field2.json"));
  r["wait"] = wait;
  return r;
}

class SequenceJobRoutes : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(server_.upload_tictactoe(), ""); }

  // Submits the request without waiting: its Location. The 202 says what the job is as it is
  // written: queued behind a busy pool (`pool_busy`), else queued or already running.
  std::string submit(bool pool_busy = false) {
    auto r = client_.Post("/v1/sequences", move_request(false).dump(), "application/json");
    EXPECT_TRUE(r);
    if (!r) return {};
    EXPECT_EQ(r->status, 202) << r->body;
    const auto body = json::parse(r->body);
    if (pool_busy) {
      EXPECT_EQ(body["status"], "queued");
      EXPECT_EQ(body["progress"], json({{"evaluations", 0}}));
    } else {
      EXPECT_TRUE(body["status"] == "queued" || body["status"] == "running") << body.dump();
    }
    EXPECT_EQ(r->get_header_value("Location"), "/v1/sequences/" + body["id"].get<std::string>());
    return r->get_header_value("Location");
  }
  json get(const std::string& location) {
    auto r = client_.Get(location);
    EXPECT_TRUE(r);
    if (!r) return {};
    EXPECT_EQ(r->status, 200) << r->body;
    return json::parse(r->body, nullptr, false);
  }
  // Polls until the job has left "queued", "running" and "cancelling" (or a minute passed: a hang
  // fails here rather than blocking the suite).
  json finished(const std::string& location) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    for (;;) {
      auto body = get(location);
      const auto status = body.value("status", "");
      if (status != "queued" && status != "running" && status != "cancelling") return body;
      if (std::chrono::steady_clock::now() > give_up) {
        ADD_FAILURE() << "still " << status;
        return body;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  InProcessServer server_;
  httplib::Client client_ = server_.client();
};

TEST_F(SequenceJobRoutes, ASubmittedJobEndsAsTheSynchronousAnswer) {
  const auto location = submit();
  ASSERT_FALSE(location.empty());
  const auto result = finished(location);
  EXPECT_EQ(result["id"], location.substr(location.rfind('/') + 1));
  ASSERT_EQ(result["status"], "solved") << result.dump();
  auto sync = client_.Post("/v1/sequences", move_request(true).dump(), "application/json");
  ASSERT_TRUE(sync);
  ASSERT_EQ(sync->status, 201) << sync->body;
  const auto expected = json::parse(sync->body);
  EXPECT_NE(expected["id"], result["id"]);
  // Everything but the id and the time it took: the same seed, the same sequences.
  for (const char* member : {"status", "seed", "draws", "sequences"}) {
    ASSERT_TRUE(expected.contains(member)) << member;
    EXPECT_TRUE(result[member] == expected[member]) << member << " differs";
  }
  EXPECT_EQ(result["stats"]["evaluations"], expected["stats"]["evaluations"]);
  // And the synchronous answer is stored under its own Location.
  EXPECT_EQ(get(sync->get_header_value("Location"))["id"], json::parse(sync->body)["id"]);
}

TEST_F(SequenceJobRoutes, AJobWaitsInTheQueueWhileThePoolIsBusy) {
  PoolGate gate;
  ASSERT_TRUE(server_.block_pool(gate, /*queue_too=*/false));
  const auto location = submit(/*pool_busy=*/true);
  auto r = client_.Get(location);
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body)["status"], "queued");
  EXPECT_EQ(r->get_header_value("Retry-After"), "1");
  EXPECT_EQ(r->get_header_value("Cache-Control"), "no-store");
  gate.open();
  EXPECT_EQ(finished(location)["status"], "solved");
}

TEST_F(SequenceJobRoutes, AJobCancelledWhileQueuedEndsCancelled) {
  PoolGate gate;
  ASSERT_TRUE(server_.block_pool(gate, /*queue_too=*/false));
  const auto location = submit(/*pool_busy=*/true);
  auto r = client_.Delete(location);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202) << r->body;
  EXPECT_EQ(json::parse(r->body)["status"], "cancelling");
  EXPECT_EQ(get(location)["status"], "cancelling");
  gate.open();
  // Cut by the caller's cancel, the search ends cancelled, as an induction does, with what it had
  // evaluated: the one evaluation that found the cancel, as it was cancelled before it began.
  const auto result = finished(location);
  const auto id = location.substr(location.rfind('/') + 1);
  EXPECT_EQ(result, json({{"id", id}, {"status", "cancelled"}, {"progress", {{"evaluations", 1}}}}))
      << result.dump().substr(0, 2000);
}

TEST_F(SequenceJobRoutes, AFullPoolIs503WithRetryAfter) {
  {
    PoolGate gate;
    ASSERT_TRUE(server_.block_pool(gate));
    for (const bool wait : {false, true}) {
      auto r = client_.Post("/v1/sequences", move_request(wait).dump(), "application/json");
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 503) << r->body;
      EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
      EXPECT_EQ(r->get_header_value("Retry-After"), "1");
    }
  }
  server_.wait_until_idle();
  const auto location = submit();
  EXPECT_EQ(finished(location)["status"], "solved") << "a refused job leaves nothing behind";
}

TEST_F(SequenceJobRoutes, AFinishedResultIsDeletedOnce) {
  const auto location = submit();
  ASSERT_EQ(finished(location)["status"], "solved");
  auto r = client_.Delete(location);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  for (int k = 0; k < 2; ++k) {
    r = k == 0 ? client_.Get(location) : client_.Delete(location);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
  }
}

TEST_F(SequenceJobRoutes, AnUnknownJobIsA404) {
  for (const char* id : {"0123456789abcdef0123456789abcdef", "nothing"}) {
    auto r = client_.Get(std::string("/v1/sequences/") + id);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404);
    r = client_.Delete(std::string("/v1/sequences/") + id);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404);
  }
}

}  // namespace
}  // namespace mpseq::testing
