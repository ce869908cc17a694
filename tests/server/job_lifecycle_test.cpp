// The asynchronous job lifecycle in-process, without HTTP: a submitted job is queued while the pool
// is busy, runs with its progress visible, ends as the text stored under its result key, is
// cancelled while queued or running, is refused when the pool's queue is full (leaving nothing
// behind), and its result is deleted once. The work is the test's own, so each state is held as
// long as the test needs it. With a shared queue (an in-memory one with the PostgreSQL queue's
// semantics) a job is claimed, run and completed into the store by this replica's runner, is
// cancelled through another replica, and is given back to the queue, not ended, when this replica
// shuts down during it: a sequence search cut short answers 200, and is given back all the same.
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
#include "api/sequence_handler.hpp"
#include "support/server/in_process_server.hpp"
#include "support/server/memory_job_queue.hpp"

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
  // Ready for the next job, once the last one ended.
  void rearm() {
    std::lock_guard lock(mutex);
    released = false;
    started = false;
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
  // Declared before the lifecycle, so that they outlive the jobs the pool may still end.
  api::MemoryResourceStore store_;
  testing::MemoryJobQueue queue_{store_};
  server::JobRegistry registry_;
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

// The first answer says what the job is as it is written, as a GET then would, for both kinds.
TEST_F(JobLifecycleTest, TheFirstAnswerOfAJobBehindABusyPoolSaysQueuedWithNothingDone) {
  for (const auto kind : {Job::Kind::sequence, Job::Kind::induction}) {
    PoolGate gate;
    ASSERT_TRUE(pool_.try_submit(gate.task()));
    auto submitted = submit(kind);
    ASSERT_TRUE(submitted);
    EXPECT_EQ(submitted->status, "queued");
    EXPECT_EQ(submitted->progress.count, 0u);
    EXPECT_EQ(submitted->progress.kind,
              kind == Job::Kind::sequence ? api::JobKind::sequence : api::JobKind::induction);
    EXPECT_EQ(jobs_.find(kind, submitted->id)->status, "queued");
    gate.open();
    steered_.release();
    ASSERT_TRUE(ended(kind, submitted->id)->ended());
    steered_.rearm();
  }
}

// On an idle pool the thread may take the job before its answer is written: then the answer says
// "running", with the progress made so far, whichever the kind. When it does is the scheduler's, so
// the answer is checked against what the job was at either moment.
TEST_F(JobLifecycleTest, TheFirstAnswerOfAJobAnIdleThreadTookSaysRunning) {
  steered_.evaluations = 42;
  for (const auto kind : {Job::Kind::sequence, Job::Kind::induction}) {
    auto submitted = submit(kind);
    ASSERT_TRUE(submitted);
    if (submitted->status == "queued") {
      EXPECT_EQ(submitted->progress.count, 0u);
    } else {
      EXPECT_EQ(submitted->status, "running");
      EXPECT_TRUE(submitted->progress.count == 0u || submitted->progress.count == 42u);
    }
    ASSERT_TRUE(steered_.wait_started());
    EXPECT_EQ(jobs_.find(kind, submitted->id)->status, "running");
    steered_.release();
    ASSERT_TRUE(ended(kind, submitted->id)->ended());
    steered_.rearm();
  }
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

// A sequence search that runs until it is cancelled (docs/api.md's busy example): the real handler,
// whose answer when cut short is 200 budget_exhausted with "bound": "cancelled".
JobLifecycle::Work busy_sequence() {
  const auto body = std::make_shared<const json>(json::parse(R"({
    "grammar": {"name": "busy", "start": ["S"],
                "rules": [{"lhs": "S", "rhs": ["S", "S"], "p": 0.5}, {"lhs": "S", "rhs": ["step"], "p": 0.5}]},
    "library": {"name": "line", "dims": ["x"],
                "primitives": {"step": {"type": "promp", "basis": {"n": 2}, "mean": [0.0, 0.0],
                                        "cov": [[1.0, 0.0], [0.0, 1.0]], "noise": 1e-6}}},
    "transition": {"x": 0.0}, "viapoints": [{"point": {"x": 50.0}}],
    "options": {"deadline_ms": 60000, "max_evaluations": 1000000000, "max_depth": 40}})"));
  return [body](const api::Context& context) { return api::answer_sequence_body(*body, context, "rid"); };
}

// This replica (the fixture's lifecycle) on a shared queue, with its runner claiming for it as
// `mpseq serve --store postgresql://…` wires them.
class SharedJobLifecycleTest : public JobLifecycleTest {
 protected:
  SharedJobLifecycleTest() {
    jobs_.attach_runner(&runner_);
    runner_.start();
  }
  ~SharedJobLifecycleTest() override {
    // As serve drains: no more claims, then the jobs stopped, then the pool, before the runner goes.
    runner_.stop_claiming();
    steered_.release();
    jobs_.cancel_all();
    pool_.shutdown();
  }
  // Polls until `done(found)` holds for the job (or a minute passed); the last found.
  template <class Done>
  Expected<JobLifecycle::Found> until(JobLifecycle& jobs, Job::Kind kind, const std::string& id, Done done) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    for (;;) {
      auto found = jobs.find(kind, id);
      if (!found || done(*found) || std::chrono::steady_clock::now() > give_up) return found;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  static bool running_with_progress(const JobLifecycle::Found& f) {
    return f.status == "running" && f.progress.count > 0;
  }

  static constexpr std::chrono::milliseconds kLease{300};
  server::SharedJobRunner runner_{
      queue_, metrics_, kLease, [this] { return pool_.queued() == 0 && pool_.running() < pool_.threads(); },
      [this](const server::ClaimedJob& claimed) { return jobs_.start_claimed(claimed); }};
};

// Another replica on the same queue and store that claims nothing (its runner is not started): what
// it finds and cancels, it finds and cancels through the queue.
struct OtherReplica {
  explicit OtherReplica(testing::MemoryJobQueue& queue, api::MemoryResourceStore& store,
                        server::Metrics& metrics)
      : runner(
            queue, metrics, std::chrono::milliseconds(300), [] { return false; },
            [](const server::ClaimedJob&) { return std::shared_ptr<Job>(); }),
        jobs(pool, registry, metrics,
             [](Job::Kind, std::shared_ptr<const json>, const std::string&) {
               return Expected<JobLifecycle::Work>(Error::invalid("this replica runs nothing"));
             },
             {}) {
    jobs.attach_store(&store);
    jobs.attach_runner(&runner);
  }
  server::EvaluationPool pool{1, 1};
  server::JobRegistry registry;
  server::SharedJobRunner runner;
  JobLifecycle jobs;
};

TEST_F(SharedJobLifecycleTest, ASharedJobIsClaimedRunAndCompletedIntoTheSharedStore) {
  steered_.evaluations = 5;
  auto submitted = submit();
  ASSERT_TRUE(submitted) << submitted.error().message;
  EXPECT_EQ(submitted->status, "queued");
  ASSERT_TRUE(steered_.wait_started());
  EXPECT_EQ(queue_.state(submitted->id).state, "running");
  OtherReplica other(queue_, store_, metrics_);
  // The other replica sees the progress this one renews into the queue.
  auto seen = until(other.jobs, Job::Kind::sequence, submitted->id, running_with_progress);
  ASSERT_TRUE(seen) << seen.error().message;
  EXPECT_EQ(seen->status, "running");
  EXPECT_EQ(seen->progress.count, 5u);
  steered_.release();
  auto found = until(other.jobs, Job::Kind::sequence, submitted->id, [](const auto& f) { return f.ended(); });
  ASSERT_TRUE(found && found->ended());
  EXPECT_EQ(json::parse(found->result), json({{"id", submitted->id}, {"status", "solved"}, {"draws", 1}}));
  EXPECT_EQ(queue_.state(submitted->id).state, "") << "completion forgets the job";
  EXPECT_EQ(reads_, 1) << "read once, by the replica that claimed it";
}

TEST_F(SharedJobLifecycleTest, ASequenceCancelledThroughAnotherReplicaEndsCancelledWithItsProgress) {
  next_read_ = busy_sequence();
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  ASSERT_TRUE(until(jobs_, Job::Kind::sequence, submitted->id, running_with_progress).value().status ==
              "running");
  OtherReplica other(queue_, store_, metrics_);
  auto removal = other.jobs.cancel_or_delete(Job::Kind::sequence, submitted->id);
  ASSERT_TRUE(removal) << removal.error().message;
  EXPECT_EQ(*removal, JobLifecycle::Removal::cancelling);
  // The cancel reaches this replica at its next renewal; the search stops and ends cancelled.
  auto found = until(other.jobs, Job::Kind::sequence, submitted->id, [](const auto& f) { return f.ended(); });
  ASSERT_TRUE(found && found->ended()) << (found ? found->status : found.error().message);
  const auto result = json::parse(found->result);
  EXPECT_EQ(result["status"], "cancelled") << found->result.substr(0, 500);
  EXPECT_EQ(result.size(), 3u) << found->result.substr(0, 500);
  EXPECT_GT(result["progress"]["evaluations"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(queue_.state(submitted->id).state, "");
}

// The bug this guards: a search cut by the shutdown answers 200 (budget_exhausted, bound
// cancelled), and was stored as that result rather than handed on.
TEST_F(SharedJobLifecycleTest, ShutdownDuringASharedSequenceGivesItBackForAnotherReplica) {
  next_read_ = busy_sequence();
  auto submitted = submit();
  ASSERT_TRUE(submitted);
  ASSERT_EQ(until(jobs_, Job::Kind::sequence, submitted->id, running_with_progress).value().status,
            "running");
  runner_.stop_claiming();
  jobs_.cancel_all();
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (jobs_.active() > 0 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(jobs_.active(), 0u);
  EXPECT_EQ(queue_.state(submitted->id).state, "queued");
  EXPECT_FALSE(store_.sequence(submitted->id).value()) << "no result: the job is not over";
  OtherReplica other(queue_, store_, metrics_);
  EXPECT_EQ(other.jobs.find(Job::Kind::sequence, submitted->id).value().status, "queued");
  // The next replica to claim it gets the job as it was submitted.
  auto claimed = queue_.claim("next", std::chrono::seconds(10));
  ASSERT_TRUE(claimed && *claimed);
  EXPECT_EQ((*claimed)->id, submitted->id);
  EXPECT_EQ((*claimed)->kind, "sequence");
  EXPECT_EQ(json::parse((*claimed)->request), json({{"n", 1}}));
  EXPECT_FALSE((*claimed)->cancel);
}

TEST_F(SharedJobLifecycleTest, ShutdownDuringASharedInductionGivesItBackToo) {
  auto submitted = submit(Job::Kind::induction);
  ASSERT_TRUE(submitted);
  ASSERT_TRUE(steered_.wait_started());
  runner_.stop_claiming();
  jobs_.cancel_all();  // the steered work answers 499, as a cancelled induction does
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (jobs_.active() > 0 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(queue_.state(submitted->id).state, "queued");
  EXPECT_FALSE(store_.sequence(JobLifecycle::result_key(Job::Kind::induction, submitted->id)).value());
}

}  // namespace
}  // namespace mpseq::testing
