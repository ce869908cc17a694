#pragma once
// Asynchronous jobs in the shared PostgreSQL database, so that any replica runs, reports and
// cancels any job. A replica claims a queued job (FOR UPDATE SKIP LOCKED: replicas never wait for
// each other) under a lease it renews while the job runs; a job whose lease ran out (its replica
// died) is claimable again. Completion removes the job and stores its result in one transaction,
// and only for the replica that still holds the lease, so no job completes twice.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "engine/core/expected.hpp"
#include "server/store/postgres_pool.hpp"

namespace mpseq::server {

struct ClaimedJob {
  std::string id;
  std::string kind;     // "sequence", "induction"
  std::string request;  // the request as the job's handler reads it (JSON text)
  bool cancel = false;
  bool takeover = false;  // another replica held it before and its lease ran out
};

struct SharedJobStatus {
  bool running = false;  // else queued
  bool cancel = false;
  std::uint64_t progress = 0;
  std::optional<double> best_score;
};

class SharedJobQueue {
 public:
  explicit SharedJobQueue(std::shared_ptr<PostgresPool> pool) : pool_(std::move(pool)) {}

  Expected<void> enqueue(const std::string& id, const std::string& kind, const std::string& request);
  // The oldest claimable job, now held by `owner` for `lease`; nothing when none waits.
  Expected<std::optional<ClaimedJob>> claim(const std::string& owner, std::chrono::milliseconds lease);
  // Extends the lease and records progress. Whether cancelling was asked; nothing when `owner`
  // no longer holds the job (its lease ran out and another replica took it).
  Expected<std::optional<bool>> renew(const std::string& id, const std::string& owner,
                                      std::chrono::milliseconds lease, std::uint64_t progress,
                                      std::optional<double> best_score);
  // Stores `body` as the result under `result_key` and forgets the job, if `owner` still holds
  // it; false otherwise (the result is dropped: the new holder completes it).
  Expected<bool> complete(const std::string& id, const std::string& owner, const std::string& result_key,
                          const std::string& body);
  // Gives the job back to the queue at once (this replica is shutting down).
  Expected<void> release(const std::string& id, const std::string& owner);
  Expected<std::optional<SharedJobStatus>> status(const std::string& id, const std::string& kind) const;
  // Asks the job to stop; false when there is no such unfinished job.
  Expected<bool> cancel(const std::string& id, const std::string& kind);
  // Jobs not finished: queued and running.
  Expected<std::size_t> depth() const;

 private:
  std::shared_ptr<PostgresPool> pool_;
};

}  // namespace mpseq::server
