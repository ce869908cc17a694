#pragma once
// This replica's part in the shared job queue: a thread that claims a queued job whenever an
// evaluation thread is free, and renews the lease of every job it runs (carrying its progress to
// the database, and a cancel asked through any replica back to the job). A job whose lease this
// replica lost is cancelled here; its new holder completes it.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "server/jobs/job_registry.hpp"
#include "server/metrics.hpp"
#include "server/store/job_queue.hpp"

namespace mpseq::server {

class SharedJobRunner {
 public:
  // `has_room`: whether an evaluation thread is free. `start`: runs a claimed job on the pool;
  // nullptr when it could not (the job goes back to the queue).
  using Start = std::function<std::shared_ptr<Job>(const ClaimedJob&)>;
  SharedJobRunner(JobQueue& queue, Metrics& metrics, std::chrono::milliseconds lease,
                  std::function<bool()> has_room, Start start);
  ~SharedJobRunner();
  SharedJobRunner(const SharedJobRunner&) = delete;
  SharedJobRunner& operator=(const SharedJobRunner&) = delete;

  // Starts claiming: after the service has its store, since a claimed job runs at once.
  void start();
  JobQueue& queue() { return queue_; }
  // A job was queued: look now rather than at the next poll.
  void wake();
  // No more claims (the replica drains); running jobs go on. Idempotent.
  void stop_claiming();
  // The end of a job this replica ran: `body` stored as its result under `key` while the lease is
  // ours (retried while the database is away, up to one lease), or the job given back to the
  // queue when this replica stops before finishing it.
  void finish(const Job& job, const std::string& key, const std::string& body, bool give_back);

 private:
  void loop();
  void renew_all();

  JobQueue& queue_;
  Metrics& metrics_;
  const std::chrono::milliseconds lease_;
  const std::string owner_;  // this process, unique among replicas
  std::function<bool()> has_room_;
  Start start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool claiming_ = true;
  bool stopping_ = false;
  bool woken_ = false;
  std::map<std::string, std::shared_ptr<Job>> running_;
  std::thread thread_;
};

}  // namespace mpseq::server
