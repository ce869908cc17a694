// The asynchronous job lifecycle in-process, without HTTP: a submitted job is queued while the pool
// is busy, runs with its progress visible, ends as the text stored under its result key, is
// cancelled while queued or running, is refused when the pool's queue is full (leaving nothing
// behind), and its result is deleted once. The work is the test's own, so each state is held as
// long as the test needs it.
#include "server/jobs/job_lifecycle.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "api/problem.hpp"
#include "support/server/in_process_server.hpp"

namespace mpseq::testing {
namespace {

using nlohmann::json;
using server::Job;
using server::JobLifecycle;

// Work the test steers: it counts `evaluations` into the job's progress, then waits until released
// (or cancelled), and answers `answer` (a 499 problem when cancelled).
struct SteeredWork {
  std::mutex mutex;
  std::condition_variable changed;
  bool started = false;
  bool released = false;
  std::uint64_t evaluations = 0;
  api::Response answer = api::json_response(200, R"({"status":"solved","draws":1})");

  JobLifecycle::Work work() {
    return [this](const api::Context& context) {
      {
        std::unique_lock lock(mutex);
        if (context.progress) *context.progress = evaluations;
        started = true;
        changed.notify_all();
        // The cancel flag is not a condition variable: look at it often.
        while (!released && !(context.cancel && *context.cancel))
          changed.wait_for(lock, std::chrono::milliseconds(1));
      }
      if (context.cancel && *context.cancel)
        return api::problem(499, "Client Closed Request", "cancelled", {}, "test");
      return answer;
    };
  }
  void release() {
    std::lock_guard lock(mutex);
    released = true;
    changed.notify_all();
  }
  // Waits until the work runs on the pool (or a minute passed: a hang fails rather than blocks).
  bool wait_started() {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, std::chrono::minutes(1), [this] { return started; });
  }
};

class JobLifecycleTest : public ::testing::Test {
 protected:
  JobLifecycleTest() { jobs_.attach_store(&store_); }
  ~JobLifecycleTest() override {
    steered_.release();
    gate_.open();
    jobs_.cancel_all();
    pool_.shutdown();
  }

  Expected<JobLifecycle::Submitted> submit(Job::Kind kind = Job::Kind::sequence) {
    return jobs_.submit(kind, std::make_shared<const json>(json{{"n", 1}}), "rid");
  }
  // Polls until the job has ended (or a minute passed): what its id then finds.
  Expected<JobLifecycle::Found> ended(Job::Kind kind, const std::string& id) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    for (;;) {
      auto found = jobs_.find(kind, id);
      if (!found || found->ended() || std::chrono::steady_clock::now() > give_up) return found;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  server::Metrics metrics_;
  server::EvaluationPool pool_{1, 1};
  server::JobRegistry registry_;
  api::MemoryResourceStore store_;
  SteeredWork steered_;
  PoolGate gate_;
  std::atomic<int> reads_{0};
  Expected<JobLifecycle::Work> next_read_ = steered_.work();
  JobLifecycle jobs_{pool_,
                     registry_,
                     metrics_,
                     [this](Job::Kind, std::shared_ptr<const json> request, const std::string&) {
                       ++reads_;
                       EXPECT_EQ((*request)["n"], 1);
                       return next_read_;
                     },
                     {}};
};

TEST_F(JobLifecycleTest, ASubmittedJobEndsAsItsAnswerStoredWithItsId) {
  auto submitted = submit();
  ASSERT_TRUE(submitted) << submitted.error().message;
  EXPECT_EQ(submitted->status, "queued");
  EXPECT_EQ(submitted->progress.count, 0u);
  EXPECT_EQ(reads_, 1);
  steered_.release();
  auto found = ended(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found) << found.error().message;
  ASSERT_TRUE(found->ended()) << found->status;
  const json expected = {{"id", submitted->id}, {"status", "solved"}, {"draws", 1}};
  EXPECT_EQ(json::parse(found->result), expected);
  EXPECT_EQ(found->result.rfind("{\"id\":", 0), 0u) << "the id comes first: " << found->result;
  auto stored = store_.sequence(submitted->id);
  ASSERT_TRUE(stored && *stored);
  EXPECT_EQ(**stored, found->result);
  EXPECT_EQ(jobs_.active(), 0u);
}

TEST_F(JobLifecycleTest, AJobIsQueuedWhileThePoolIsBusyThenRunsWithItsProgress) {
  ASSERT_TRUE(pool_.try_submit(gate_.task()));
  steered_.evaluations = 42;
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  auto found = jobs_.find(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->status, "queued");
  EXPECT_EQ(jobs_.active(), 1u);
  gate_.open();
  ASSERT_TRUE(steered_.wait_started());
  found = jobs_.find(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->status, "running");
  EXPECT_EQ(found->progress.count, 42u);
  EXPECT_EQ(api::job_status_text(submitted->id, found->status, found->progress),
            json({{"id", submitted->id}, {"status", "running"}, {"progress", {{"evaluations", 42}}}}).dump());
  steered_.release();
  found = ended(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found && found->ended());
}

TEST_F(JobLifecycleTest, AJobCancelledWhileQueuedNeverRunsItsWorkToTheEnd) {
  ASSERT_TRUE(pool_.try_submit(gate_.task()));
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  auto removal = jobs_.cancel_or_delete(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(removal);
  EXPECT_EQ(*removal, JobLifecycle::Removal::cancelling);
  EXPECT_EQ(jobs_.find(Job::Kind::sequence, submitted->id)->status, "cancelling");
  gate_.open();
  auto found = ended(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found && found->ended());
  const json expected = {{"id", submitted->id}, {"status", "cancelled"}, {"progress", {{"evaluations", 0}}}};
  EXPECT_EQ(json::parse(found->result), expected);
  EXPECT_NE(metrics_.serialize().find("kind=\"sequence\",outcome=\"cancelled\"} 1"), std::string::npos);
}

TEST_F(JobLifecycleTest, ARunningJobStopsWhenCancelledAndKeepsItsProgress) {
  steered_.evaluations = 7;
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  ASSERT_TRUE(steered_.wait_started());
  ASSERT_EQ(*jobs_.cancel_or_delete(Job::Kind::sequence, submitted->id), JobLifecycle::Removal::cancelling);
  // Not released: only the cancel ends the work.
  auto found = ended(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found && found->ended());
  EXPECT_EQ(json::parse(found->result)["status"], "cancelled");
  EXPECT_EQ(json::parse(found->result)["progress"]["evaluations"], 7);
}

TEST_F(JobLifecycleTest, AFullQueueRefusesTheJobAndKeepsNothingOfIt) {
  ASSERT_TRUE(pool_.try_submit(gate_.task()));  // the thread
  ASSERT_TRUE(pool_.try_submit(gate_.task()));  // the one queue slot
  auto refused = submit();
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::unavailable);
  EXPECT_EQ(api::problem(refused.error(), "rid").status, 503);
  EXPECT_EQ(jobs_.active(), 0u);
  EXPECT_NE(metrics_.serialize().find("kind=\"sequence\",outcome=\"rejected\"} 1"), std::string::npos);
  gate_.open();
  steered_.release();
  // Once the pool is free the same job is taken.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while ((pool_.queued() > 0 || pool_.running() > 0) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  auto accepted = submit();
  ASSERT_TRUE(accepted) << accepted.error().message;
  EXPECT_TRUE(ended(Job::Kind::sequence, accepted->id)->ended());
}

TEST_F(JobLifecycleTest, AStoredResultIsDeletedOnce) {
  steered_.release();
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  ASSERT_TRUE(ended(Job::Kind::sequence, submitted->id)->ended());
  auto removal = jobs_.cancel_or_delete(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(removal);
  EXPECT_EQ(*removal, JobLifecycle::Removal::deleted);
  EXPECT_FALSE(store_.sequence(submitted->id).value());
  auto found = jobs_.find(Job::Kind::sequence, submitted->id);
  ASSERT_FALSE(found);
  EXPECT_EQ(found.error().code, ErrorCode::not_found);
  EXPECT_EQ(found.error().message, "no sequence with id '" + submitted->id + "'");
  auto again = jobs_.cancel_or_delete(Job::Kind::sequence, submitted->id);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, ErrorCode::not_found);
}

TEST_F(JobLifecycleTest, ARequestThatDoesNotReadIsRefusedBeforeAJobExists) {
  next_read_ = Error::invalid("no such library", {Problem{"/library", "unknown library"}});
  auto refused = submit(Job::Kind::induction);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "no such library");
  EXPECT_EQ(jobs_.active(), 0u);
  EXPECT_EQ(pool_.queued() + pool_.running(), 0u);
}

TEST_F(JobLifecycleTest, AnInductionEndsFinishedUnderItsOwnKeyAndIsNoSequence) {
  steered_.answer = api::json_response(200, R"({"stored":false,"text":"S -> a"})");
  auto submitted = submit(Job::Kind::induction);
  ASSERT_TRUE(submitted);
  ASSERT_TRUE(steered_.wait_started());
  EXPECT_EQ(jobs_.find(Job::Kind::induction, submitted->id)->status, "running");
  steered_.release();
  auto found = ended(Job::Kind::induction, submitted->id);
  ASSERT_TRUE(found && found->ended());
  const json expected = {
      {"id", submitted->id}, {"status", "finished"}, {"stored", false}, {"text", "S -> a"}};
  EXPECT_EQ(json::parse(found->result), expected);
  EXPECT_TRUE(store_.sequence(JobLifecycle::result_key(Job::Kind::induction, submitted->id)).value());
  auto as_sequence = jobs_.find(Job::Kind::sequence, submitted->id);
  ASSERT_FALSE(as_sequence);
  EXPECT_EQ(as_sequence.error().code, ErrorCode::not_found);
}

TEST_F(JobLifecycleTest, WorkThatThrowsEndsTheJobFailedWithAProblem) {
  next_read_ =
      JobLifecycle::Work([](const api::Context&) -> api::Response { throw std::runtime_error("boom"); });
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  auto found = ended(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found && found->ended());
  const auto result = json::parse(found->result);
  EXPECT_EQ(result["status"], "failed");
  EXPECT_EQ(result["error"]["status"], 500);
  EXPECT_EQ(result["error"]["detail"], "the sequence failed unexpectedly");
}

TEST_F(JobLifecycleTest, CancelAllStopsARunningJob) {
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  ASSERT_TRUE(steered_.wait_started());
  jobs_.cancel_all();
  auto found = ended(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(found && found->ended());
  EXPECT_EQ(json::parse(found->result)["status"], "cancelled");
  EXPECT_EQ(jobs_.active(), 0u);
}

}  // namespace
}  // namespace mpseq::testing
