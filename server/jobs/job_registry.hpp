#pragma once
// Asynchronous jobs ("wait": false) — sequences and grammar inductions: each has a cancel flag and
// progress counters the work updates; its finished result goes to the store, so GET finds it there
// afterwards.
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
  enum class Kind { sequence, induction };
  explicit Job(std::string job_id, Kind job_kind = Kind::sequence, bool in_shared_store = false)
      : id(std::move(job_id)), kind(job_kind), shared(in_shared_store) {}
  const std::string id;
  const Kind kind;
  const bool shared;  // claimed from the shared store's queue: its result goes back there
  std::atomic<bool> cancel{false};
  std::atomic<std::uint64_t> progress{0};  // evaluations of a sequence; proposals of an induction
  std::atomic<double> best_score{-1.0 / 0.0};  // an induction's best score so far
  std::atomic<State> state{State::queued};
  const std::chrono::steady_clock::time_point created = std::chrono::steady_clock::now();
};

class JobRegistry {
 public:
  std::shared_ptr<Job> create(std::string id, Job::Kind kind = Job::Kind::sequence, bool shared = false);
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
