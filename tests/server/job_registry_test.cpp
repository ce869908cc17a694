// The job registry: a created job is found by its id with its kind and a fresh state, removing it
// forgets it, cancel_all asks every job to stop, and concurrent creators and removers keep count.
#include "server/jobs/job_registry.hpp"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

namespace mpseq::server {
namespace {

TEST(JobRegistry, ACreatedJobIsFoundUntilRemoved) {
  JobRegistry jobs;
  EXPECT_EQ(jobs.active(), 0u);
  auto job = jobs.create("a1", Job::Kind::induction);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->id, "a1");
  EXPECT_EQ(job->kind, Job::Kind::induction);
  EXPECT_FALSE(job->shared);
  EXPECT_EQ(job->state.load(), Job::State::queued);
  EXPECT_FALSE(job->cancel.load());
  EXPECT_EQ(job->progress.load(), 0u);
  EXPECT_EQ(jobs.find("a1"), job);
  EXPECT_EQ(jobs.find("a2"), nullptr);
  EXPECT_EQ(jobs.active(), 1u);
  jobs.remove("a1");
  EXPECT_EQ(jobs.find("a1"), nullptr);
  EXPECT_EQ(jobs.active(), 0u);
  jobs.remove("a1");  // twice: nothing happens
  EXPECT_EQ(jobs.active(), 0u);
  EXPECT_EQ(job->id, "a1") << "a holder keeps its job after the registry forgets it";
}

TEST(JobRegistry, SharedJobsAreMarked) {
  JobRegistry jobs;
  EXPECT_TRUE(jobs.create("s", Job::Kind::sequence, true)->shared);
  EXPECT_EQ(jobs.create("l")->kind, Job::Kind::sequence);
}

TEST(JobRegistry, CancelAllAsksEveryJobToStop) {
  JobRegistry jobs;
  auto a = jobs.create("a"), b = jobs.create("b");
  auto gone = jobs.create("gone");
  jobs.remove("gone");
  jobs.cancel_all();
  EXPECT_TRUE(a->cancel.load());
  EXPECT_TRUE(b->cancel.load());
  EXPECT_FALSE(gone->cancel.load()) << "only the jobs it holds";
}

TEST(JobRegistry, ConcurrentCreatorsAndRemoversKeepCount) {
  JobRegistry jobs;
  constexpr int kThreads = 8, kEach = 200;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < kEach; ++k) {
        const auto id = std::to_string(t) + "-" + std::to_string(k);
        jobs.create(id);
        if (k % 2 == 1) jobs.remove(id);
        jobs.find(std::to_string((t + 1) % kThreads) + "-" + std::to_string(k));
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(jobs.active(), static_cast<std::size_t>(kThreads * kEach / 2));
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_TRUE(jobs.find(std::to_string(t) + "-0"));
    EXPECT_FALSE(jobs.find(std::to_string(t) + "-1"));
  }
}

}  // namespace
}  // namespace mpseq::server
