#pragma once
// The evaluation pool: a fixed number of threads for CPU-bound work, apart from cpp-httplib's
// connection threads (which mostly wait on sockets), with a bounded queue. A full queue is the
// caller's signal to answer 503 + Retry-After instead of piling up latency.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mpseq::server {

class EvaluationPool {
 public:
  using Observer = std::function<void(std::size_t queued, std::size_t running)>;
  EvaluationPool(std::size_t threads, std::size_t queue_capacity, Observer observer = {});
  ~EvaluationPool();
  EvaluationPool(const EvaluationPool&) = delete;
  EvaluationPool& operator=(const EvaluationPool&) = delete;

  // Queues `task`; false when the queue is full or the pool shut down (the task is not run).
  bool try_submit(std::function<void()> task);
  std::size_t queued() const;
  std::size_t running() const;
  std::size_t threads() const { return workers_.size(); }
  std::size_t capacity() const { return capacity_; }
  // Refuses new tasks, runs those queued, joins the threads. Idempotent.
  void shutdown();

 private:
  void work();
  void notify_observer_locked();

  const std::size_t capacity_;
  Observer observer_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> tasks_;
  std::size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace mpseq::server
