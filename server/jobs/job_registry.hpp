#pragma once
// Asynchronous sequence jobs ("wait": false): each has a cancel flag and a progress counter the
// evaluation updates; its finished result goes to the store, so GET finds it there afterwards.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace mpseq::server {

struct Job {
  enum class State { queued, running, finished };
  explicit Job(std::string job_id) : id(std::move(job_id)) {}
  const std::string id;
  std::atomic<bool> cancel{false};
  std::atomic<std::uint64_t> progress{0};
  std::atomic<State> state{State::queued};
  const std::chrono::steady_clock::time_point created = std::chrono::steady_clock::now();
};

class JobRegistry {
 public:
  std::shared_ptr<Job> create(std::string id);
  std::shared_ptr<Job> find(const std::string& id) const;
  // Forgets a job once its result is stored.
  void remove(const std::string& id);
  // Asks every job to stop (shutdown past the drain deadline).
  void cancel_all();
  std::size_t active() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
};

}  // namespace mpseq::server
