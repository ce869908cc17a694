#include "server/jobs/evaluation_pool.hpp"

namespace mpseq::server {

EvaluationPool::EvaluationPool(std::size_t threads, std::size_t queue_capacity, Observer observer)
    : capacity_(queue_capacity), observer_(std::move(observer)) {
  if (threads == 0) threads = 1;
  workers_.reserve(threads);
  for (std::size_t i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

EvaluationPool::~EvaluationPool() { shutdown(); }

void EvaluationPool::notify_observer_locked() {
  if (observer_) observer_(tasks_.size(), running_);
}

bool EvaluationPool::try_submit(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    // Capacity counts waiting tasks only: idle threads take work at once.
    const std::size_t idle = workers_.size() > running_ ? workers_.size() - running_ : 0;
    if (tasks_.size() >= capacity_ + idle) return false;
    tasks_.push_back(std::move(task));
    notify_observer_locked();
  }
  ready_.notify_one();
  return true;
}

std::size_t EvaluationPool::queued() const {
  std::lock_guard lock(mutex_);
  return tasks_.size();
}

std::size_t EvaluationPool::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

void EvaluationPool::work() {
  while (true) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping and nothing left
      task = std::move(tasks_.front());
      tasks_.pop_front();
      ++running_;
      notify_observer_locked();
    }
    try {
      task();
    } catch (...) {
      // A task reports its own failures; nothing may take a pool thread down.
    }
    std::lock_guard lock(mutex_);
    --running_;
    notify_observer_locked();
  }
}

void EvaluationPool::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
  }
  ready_.notify_all();
  for (auto& t : workers_)
    if (t.joinable() && t.get_id() != std::this_thread::get_id()) t.join();
  std::lock_guard lock(mutex_);
  workers_.clear();
}

}  // namespace mpseq::server
