#pragma once
// The queue of asynchronous jobs that replicas share: what a replica's runner
// (server/jobs/shared_job_runner.hpp) and its job lifecycle need of it. A replica claims a queued
// job under a lease it renews while the job runs; a job whose lease ran out (its replica died) is
// claimable again; completion forgets the job and stores its result at once, and only for the
// replica that still holds the lease, so no job completes twice. SharedJobQueue
// (server/store/shared_job_queue.hpp) keeps it in PostgreSQL.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/core/expected.hpp"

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

class JobQueue {
 public:
  virtual ~JobQueue() = default;

  virtual Expected<void> enqueue(const std::string& id, const std::string& kind,
                                 const std::string& request) = 0;
  // The oldest claimable job, now held by `owner` for `lease`; nothing when none waits.
  virtual Expected<std::optional<ClaimedJob>> claim(const std::string& owner,
                                                    std::chrono::milliseconds lease) = 0;
  // Extends the lease and records progress. Whether cancelling was asked; nothing when `owner`
  // no longer holds the job (its lease ran out and another replica took it).
  virtual Expected<std::optional<bool>> renew(const std::string& id, const std::string& owner,
                                              std::chrono::milliseconds lease, std::uint64_t progress,
                                              std::optional<double> best_score) = 0;
  // Stores `body` as the result under `result_key` and forgets the job, if `owner` still holds
  // it; false otherwise (the result is dropped: the new holder completes it).
  virtual Expected<bool> complete(const std::string& id, const std::string& owner,
                                  const std::string& result_key, const std::string& body) = 0;
  // Gives the job back to the queue at once (this replica is shutting down).
  virtual Expected<void> release(const std::string& id, const std::string& owner) = 0;
  // A job not ended, queued or running; nothing when there is none of that id and kind.
  virtual Expected<std::optional<SharedJobStatus>> status(const std::string& id,
                                                          const std::string& kind) const = 0;
  // Asks the job to stop; false when there is no such unfinished job.
  virtual Expected<bool> cancel(const std::string& id, const std::string& kind) = 0;
};

}  // namespace mpseq::server
