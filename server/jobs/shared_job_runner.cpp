#include "server/jobs/shared_job_runner.hpp"

#include <unistd.h>

#include <cmath>
#include <vector>

#include "server/http/request_id.hpp"
#include "server/logging.hpp"

namespace mpseq::server {
namespace {

using Clock = std::chrono::steady_clock;

// Idle replicas look for queued jobs this often; a job queued here wakes the loop at once.
constexpr auto kPoll = std::chrono::milliseconds(100);

std::string owner_name() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return std::string(host) + "/" + std::to_string(getpid()) + "/" + random_hex(4);
}

}  // namespace

SharedJobRunner::SharedJobRunner(JobQueue& queue, Metrics& metrics, std::chrono::milliseconds lease,
                                 std::function<bool()> has_room, Start start)
    : queue_(queue),
      metrics_(metrics),
      lease_(lease),
      owner_(owner_name()),
      has_room_(std::move(has_room)),
      start_(std::move(start)) {}

void SharedJobRunner::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
}

SharedJobRunner::~SharedJobRunner() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SharedJobRunner::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  wake_.notify_all();
}

void SharedJobRunner::stop_claiming() {
  std::lock_guard lock(mutex_);
  claiming_ = false;
}

void SharedJobRunner::loop() {
  // Renewing a third of the lease early leaves two chances before it runs out; at most once a
  // second, so that the progress another replica reports stays fresh.
  const auto renew_every = std::min<std::chrono::milliseconds>(lease_ / 3, std::chrono::milliseconds(1000));
  auto next_renewal = Clock::now() + renew_every;
  while (true) {
    bool claim = false;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      claim = claiming_;
    }
    bool claimed = false;
    if (claim && has_room_()) {
      auto next = queue_.claim(owner_, lease_);
      if (next && *next) {
        claimed = true;
        const ClaimedJob& c = **next;
        if (c.takeover) {
          metrics_.lease_takeovers().Increment();
          log_event(spdlog::level::warn, "job taken over", {{"job", c.id}, {"kind", c.kind}});
        }
        if (auto job = start_(c)) {
          std::lock_guard lock(mutex_);
          running_[c.id] = std::move(job);
        } else {
          (void)queue_.release(c.id, owner_);
        }
      }
    }
    if (Clock::now() >= next_renewal) {
      renew_all();
      next_renewal = Clock::now() + renew_every;
    }
    if (claimed) continue;  // maybe more are waiting
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, kPoll, [this] { return stopping_ || woken_; });
    woken_ = false;
  }
}

void SharedJobRunner::renew_all() {
  std::vector<std::shared_ptr<Job>> jobs;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, job] : running_) jobs.push_back(job);
  }
  for (const auto& job : jobs) {
    const double best = job->best_score.load();
    auto renewed = queue_.renew(job->id, owner_, lease_, job->progress.load(),
                                std::isfinite(best) ? std::optional<double>(best) : std::nullopt);
    if (!renewed) continue;  // the database is away: the lease may run out, and then another replica runs it
    if (!*renewed) {
      log_event(spdlog::level::warn, "job lease lost", {{"job", job->id}});
      job->cancel = true;
    } else if (**renewed) {
      job->cancel = true;  // cancelled through some replica
    }
  }
}

void SharedJobRunner::finish(const Job& job, const std::string& key, const std::string& body,
                             bool give_back) {
  {
    std::lock_guard lock(mutex_);
    running_.erase(job.id);
  }
  if (give_back) {
    if (auto ok = queue_.release(job.id, owner_); !ok)
      log_event(spdlog::level::warn, "cannot give a job back",
                {{"job", job.id}, {"error", ok.error().message}});
    return;
  }
  const auto give_up = Clock::now() + lease_;
  while (true) {
    auto done = queue_.complete(job.id, owner_, key, body);
    if (done) {
      if (!*done) log_event(spdlog::level::warn, "job completed by another replica", {{"job", job.id}});
      wake();  // a thread is free again
      return;
    }
    if (Clock::now() >= give_up) {
      log_event(spdlog::level::err,
                "cannot store a job's result; its lease will run out and another replica runs it",
                {{"job", job.id}, {"error", done.error().message}});
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

}  // namespace mpseq::server
