#pragma once
// Asynchronous jobs ("wait": false) from submission to deletion: a submitted job runs on the
// evaluation pool (or, with a shared store, waits in its queue for a replica to claim it), is
// looked up while it waits or runs, is cancelled, and ends as a text stored under its result key
// (api/job_json.hpp), which is found and deleted afterwards. What a job computes is the caller's: a
// Reader turns a job's request into its work, so the lifecycle knows no operation.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "api/handler.hpp"
#include "api/job_json.hpp"
#include "api/json_body.hpp"
#include "api/resource_store.hpp"
#include "engine/core/expected.hpp"
#include "server/jobs/evaluation_pool.hpp"
#include "server/jobs/job_registry.hpp"
#include "server/jobs/shared_job_runner.hpp"
#include "server/metrics.hpp"

namespace mpseq::api {
class ArrayTextCache;
}
namespace mpseq::primitives {
class AdaptationCache;
}

namespace mpseq::server {

class JobLifecycle {
 public:
  // A job's work on a pool thread, with the job's cancel flag and progress counters in the context.
  using Work = std::function<api::Response(const api::Context&)>;
  // The work for a job's request; an error when the request does not read (or no longer reads, for
  // a job claimed from the shared queue: a library deleted meanwhile).
  using Reader = std::function<Expected<Work>(Job::Kind, std::shared_ptr<const api::JsonBody> request,
                                              const std::string& request_id)>;
  // Caches the work may use; either may be null.
  struct Caches {
    api::ArrayTextCache* text = nullptr;
    primitives::AdaptationCache* adaptations = nullptr;
  };

  JobLifecycle(EvaluationPool& pool, JobRegistry& registry, Metrics& metrics, Reader reader, Caches caches);

  // The store the work reads from and the results go to: before the first submit.
  void attach_store(api::ResourceStore* store) { store_.store(store, std::memory_order_release); }
  // With a shared store: jobs go to its queue and `runner` claims them for this replica.
  void attach_runner(SharedJobRunner* runner) { runner_ = runner; }

  // A job accepted: its id, and what it is as the answer is written (what a GET would say then).
  struct Submitted {
    std::string id;
    std::string status;  // "queued", or "running" when a thread took it at once
    api::JobProgress progress;
  };
  // Queues the job. Errors: the request does not read; the pool's queue is full (`unavailable`);
  // the shared queue cannot take it.
  Expected<Submitted> submit(Job::Kind kind, std::shared_ptr<const api::JsonBody> request,
                             const std::string& request_id);
  // Runs a job the runner claimed; nullptr when the pool is full (the job goes back to the queue).
  std::shared_ptr<Job> start_claimed(const ClaimedJob& claimed);

  // What a job's id finds: a job not ended (`result` empty), or the stored result text.
  struct Found {
    std::string status;  // "queued", "running" or "cancelling"; empty for a stored result
    api::JobProgress progress;
    std::string result;
    bool ended() const { return status.empty(); }
  };
  // `not_found` when there is neither such a job nor its result.
  Expected<Found> find(Job::Kind kind, const std::string& id) const;

  // A job not ended is asked to stop (it ends as cancelled); a stored result is deleted.
  enum class Removal { cancelling, deleted };
  // `not_found` when there is neither.
  Expected<Removal> cancel_or_delete(Job::Kind kind, const std::string& id);

  // Stops every job this replica runs (shutdown past the drain deadline); a job claimed from the
  // shared queue is given back for another replica rather than ended as cancelled.
  void cancel_all();
  // Jobs submitted here or claimed, not yet ended.
  std::size_t active() const { return registry_.active(); }

  // Where a job's result is stored: an induction's key is prefixed, so that an induction id never
  // answers as a sequence, nor the other way round.
  static std::string result_key(Job::Kind kind, const std::string& id);

 private:
  // Runs the work as `job` on the pool; false (the job forgotten) when the pool's queue is full.
  bool run(const std::shared_ptr<Job>& job, Work work, const std::string& request_id);
  api::ResourceStore* store() const { return store_.load(std::memory_order_acquire); }

  EvaluationPool& pool_;
  JobRegistry& registry_;
  Metrics& metrics_;
  Reader reader_;
  Caches caches_;
  std::atomic<api::ResourceStore*> store_{nullptr};
  SharedJobRunner* runner_ = nullptr;
  std::atomic<bool> stopping_{false};
};

}  // namespace mpseq::server
