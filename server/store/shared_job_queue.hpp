#pragma once
// The shared job queue (server/store/job_queue.hpp) in the PostgreSQL database, so that any
// replica runs, reports and cancels any job. A claim takes the oldest claimable row FOR UPDATE SKIP
// LOCKED (replicas never wait for each other); completion deletes the row and inserts the result
// in one statement.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "engine/core/expected.hpp"
#include "server/store/job_queue.hpp"
#include "server/store/postgres_pool.hpp"

namespace mpseq::server {

class SharedJobQueue final : public JobQueue {
 public:
  explicit SharedJobQueue(std::shared_ptr<PostgresPool> pool) : pool_(std::move(pool)) {}

  Expected<void> enqueue(const std::string& id, const std::string& kind, const std::string& request) override;
  Expected<std::optional<ClaimedJob>> claim(const std::string& owner,
                                            std::chrono::milliseconds lease) override;
  Expected<std::optional<bool>> renew(const std::string& id, const std::string& owner,
                                      std::chrono::milliseconds lease, std::uint64_t progress,
                                      std::optional<double> best_score) override;
  Expected<bool> complete(const std::string& id, const std::string& owner, const std::string& result_key,
                          const std::string& body) override;
  Expected<void> release(const std::string& id, const std::string& owner) override;
  Expected<std::optional<SharedJobStatus>> status(const std::string& id,
                                                  const std::string& kind) const override;
  Expected<bool> cancel(const std::string& id, const std::string& kind) override;
  // Jobs not finished: queued and running.
  Expected<std::size_t> depth() const;

 private:
  std::shared_ptr<PostgresPool> pool_;
};

}  // namespace mpseq::server
