#pragma once
// The shared job queue (server/store/job_queue.hpp) in this process's memory, with the semantics
// of the PostgreSQL one: the oldest queued job (or one whose lease ran out) is claimed, a renewal
// by a replica that lost its lease is refused, and completion forgets the job and stores its result
// in `results` at once, only for the holder. Two runners over one queue are two replicas. The test
// may also play a replica of its own (claim, renew, complete through the same calls) and look at
// what a job is now (`state`).
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "api/resource_store.hpp"
#include "server/store/job_queue.hpp"

namespace mpseq::testing {

class MemoryJobQueue final : public server::JobQueue {
 public:
  explicit MemoryJobQueue(api::ResourceStore& results) : results_(results) {}

  Expected<void> enqueue(const std::string& id, const std::string& kind, const std::string& request) override;
  Expected<std::optional<server::ClaimedJob>> claim(const std::string& owner,
                                                    std::chrono::milliseconds lease) override;
  Expected<std::optional<bool>> renew(const std::string& id, const std::string& owner,
                                      std::chrono::milliseconds lease, std::uint64_t progress,
                                      std::optional<double> best_score) override;
  Expected<bool> complete(const std::string& id, const std::string& owner, const std::string& result_key,
                          const std::string& body) override;
  Expected<void> release(const std::string& id, const std::string& owner) override;
  Expected<std::optional<server::SharedJobStatus>> status(const std::string& id,
                                                          const std::string& kind) const override;
  Expected<bool> cancel(const std::string& id, const std::string& kind) override;

  // What the queue holds of a job: "queued", "running" (with its holder), or "" when it holds none.
  struct State {
    std::string state;
    std::string owner;
    int claims = 0;
  };
  State state(const std::string& id) const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Row {
    std::uint64_t order = 0;  // of creation: the oldest is claimed first
    std::string kind, request, owner;
    bool running = false, cancel = false;
    Clock::time_point lease_until;
    int claims = 0;
    std::uint64_t progress = 0;
    std::optional<double> best_score;
  };
  api::ResourceStore& results_;
  mutable std::mutex mutex_;
  std::map<std::string, Row> rows_;
  std::uint64_t created_ = 0;
};

}  // namespace mpseq::testing
