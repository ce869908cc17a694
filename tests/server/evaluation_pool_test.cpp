// server::EvaluationPool: at most threads() tasks run at once, the rest wait in FIFO order up to the
// queue's capacity, a full queue refuses, and shutdown runs what is queued before it returns.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/jobs/evaluation_pool.hpp"

namespace mpseq::server {
namespace {

using namespace std::chrono_literals;

// Waits (at most 5 s) until `condition` holds; false if it never did.
template <class Condition>
bool eventually(Condition condition) {
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

// Occupies one thread until released. Declared before the pool in each test, so that the pool's
// threads are joined before it goes; the task holds its own reference to the release signal and
// touches the blocker only to say it started.
class Blocker {
 public:
  std::function<void()> task() {
    return [this, released = released_] {
      started_.set_value();
      released.wait();
    };
  }
  void wait_started() { started_.get_future().wait(); }
  void release() { release_.set_value(); }

 private:
  std::promise<void> started_, release_;
  std::shared_future<void> released_ = release_.get_future().share();
};

// Records the order in which tasks ran.
class Order {
 public:
  std::function<void()> step(std::string name) {
    return [this, name] {
      std::lock_guard lock(mutex_);
      seen_.push_back(name);
    };
  }
  std::vector<std::string> seen() const {
    std::lock_guard lock(mutex_);
    return seen_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> seen_;
};

TEST(EvaluationPool, QueuedTasksRunInTheOrderTheyCame) {
  Blocker blocker;
  Order order;
  EvaluationPool pool(1, 8);
  ASSERT_TRUE(pool.try_submit(blocker.task()));
  blocker.wait_started();
  for (const char* name : {"a", "b", "c", "d"}) ASSERT_TRUE(pool.try_submit(order.step(name)));
  EXPECT_EQ(pool.queued(), 4u);
  EXPECT_EQ(pool.running(), 1u);
  EXPECT_TRUE(order.seen().empty()) << "nothing runs while the only thread is taken";
  blocker.release();
  ASSERT_TRUE(eventually([&] { return order.seen().size() == 4; }));
  EXPECT_EQ(order.seen(), (std::vector<std::string>{"a", "b", "c", "d"}));
  ASSERT_TRUE(eventually([&] { return pool.running() == 0; }));
}

TEST(EvaluationPool, AFullQueueRefusesAndTakesWorkAgainOnceItDrains) {
  Blocker blocker;
  EvaluationPool pool(1, 1);
  ASSERT_TRUE(pool.try_submit(blocker.task()));
  blocker.wait_started();
  std::atomic<bool> queued_ran{false}, refused_ran{false};
  ASSERT_TRUE(pool.try_submit([&] { queued_ran = true; }));
  EXPECT_FALSE(pool.try_submit([&] { refused_ran = true; }));
  blocker.release();
  ASSERT_TRUE(eventually([&] { return queued_ran.load() && pool.queued() == 0; }));
  EXPECT_FALSE(refused_ran);
  std::atomic<bool> later{false};
  EXPECT_TRUE(pool.try_submit([&] { later = true; }));
  EXPECT_TRUE(eventually([&] { return later.load(); }));
}

TEST(EvaluationPool, IdleThreadsTakeWorkBeyondTheQueuesCapacity) {
  // Capacity counts waiting tasks: with both threads idle and no queue, two tasks are accepted.
  Blocker first, second;
  EvaluationPool pool(2, 0);
  ASSERT_TRUE(pool.try_submit(first.task()));
  first.wait_started();
  ASSERT_TRUE(pool.try_submit(second.task()));
  second.wait_started();
  EXPECT_FALSE(pool.try_submit([] {}));
  first.release();
  second.release();
}

TEST(EvaluationPool, NeverMoreRunningThanThreads) {
  constexpr std::size_t kThreads = 2;
  EvaluationPool pool(kThreads, 64);
  std::atomic<int> running{0}, most{0}, done{0};
  const auto busy = [&] {
    const int now = ++running;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    std::this_thread::sleep_for(2ms);
    --running;
    ++done;
  };
  for (int i = 0; i < 16; ++i) ASSERT_TRUE(pool.try_submit(busy));
  ASSERT_TRUE(eventually([&] { return done.load() == 16; }));
  EXPECT_LE(most.load(), static_cast<int>(kThreads));
  EXPECT_GE(most.load(), 1);
}

TEST(EvaluationPool, ATaskThatThrowsDoesNotTakeAThreadDown) {
  EvaluationPool pool(1, 4);
  ASSERT_TRUE(pool.try_submit([] { throw std::runtime_error("boom"); }));
  std::atomic<bool> ran{false};
  ASSERT_TRUE(pool.try_submit([&] { ran = true; }));
  EXPECT_TRUE(eventually([&] { return ran.load(); }));
}

TEST(EvaluationPool, ShutdownRunsWhatIsQueuedThenRefuses) {
  Blocker blocker;
  EvaluationPool pool(1, 64);  // room to spare: a refusal below is the shutdown's
  ASSERT_TRUE(pool.try_submit(blocker.task()));
  blocker.wait_started();
  std::atomic<int> ran{0};
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(pool.try_submit([&] { ++ran; }));
  std::thread stopper([&] { pool.shutdown(); });
  ASSERT_TRUE(eventually([&] { return !pool.try_submit([] {}); })) << "no new work once shutting down";
  blocker.release();
  stopper.join();
  EXPECT_EQ(ran.load(), 3);
  EXPECT_EQ(pool.threads(), 0u);
  pool.shutdown();  // idempotent
}

}  // namespace
}  // namespace mpseq::server
