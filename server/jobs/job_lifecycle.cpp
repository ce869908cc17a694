#include "server/jobs/job_lifecycle.hpp"

#include <cmath>

#include "api/json_body.hpp"
#include "api/json_text.hpp"
#include "api/problem.hpp"
#include "server/evaluation_outcome.hpp"
#include "server/http/request_id.hpp"
#include "server/logging.hpp"

namespace mpseq::server {
namespace {

using Clock = std::chrono::steady_clock;

// The kind's name: in the shared queue, in the metrics and in messages.
std::string noun(Job::Kind kind) {
  return kind == Job::Kind::induction ? "induction" : "sequence";
}

api::JobKind api_kind(Job::Kind kind) {
  return kind == Job::Kind::induction ? api::JobKind::induction : api::JobKind::sequence;
}

api::JobProgress progress_of(const Job& job) {
  const double best = job.best_score.load();
  return {api_kind(job.kind), job.progress.load(),
          std::isfinite(best) ? std::optional<double>(best) : std::nullopt};
}

// What a job not ended is at this moment: what its GET answers, and its 202 too.
JobLifecycle::Found now_of(const Job& job) {
  const char* status = job.cancel ? "cancelling" : job.state == Job::State::queued ? "queued" : "running";
  return {status, progress_of(job), {}};
}

Error unknown(Job::Kind kind, const std::string& id) {
  return Error{ErrorCode::not_found,
               "no " + noun(kind) + " with id '" + id + "'",
               {Problem{"", "unknown " + noun(kind)}}};
}

}  // namespace

JobLifecycle::JobLifecycle(EvaluationPool& pool, JobRegistry& registry, Metrics& metrics, Reader reader,
                           Caches caches)
    : pool_(pool), registry_(registry), metrics_(metrics), reader_(std::move(reader)), caches_(caches) {}

std::string JobLifecycle::result_key(Job::Kind kind, const std::string& id) {
  return kind == Job::Kind::induction ? "induce-" + id : id;
}

Expected<JobLifecycle::Submitted> JobLifecycle::submit(Job::Kind kind,
                                                       std::shared_ptr<const api::JsonBody> request,
                                                       const std::string& request_id) {
  Submitted submitted{random_hex(16), "queued", {api_kind(kind), 0, std::nullopt}};
  if (runner_) {
    if (auto queued = runner_->queue().enqueue(submitted.id, noun(kind), api::json_text(*request)); !queued)
      return queued.error();
    runner_->wake();
    return submitted;
  }
  auto work = reader_(kind, std::move(request), request_id);
  if (!work) return work.take_error();
  auto job = registry_.create(submitted.id, kind);
  if (!run(job, std::move(*work), request_id))
    return Error{ErrorCode::unavailable, "the evaluation queue is full; retry shortly", {}};
  // An idle thread may already run the job by the time its answer is written: the answer says so.
  auto now = now_of(*job);
  submitted.status = std::move(now.status);
  submitted.progress = now.progress;
  return submitted;
}

std::shared_ptr<Job> JobLifecycle::start_claimed(const ClaimedJob& claimed) {
  const auto kind = claimed.kind == "induction" ? Job::Kind::induction : Job::Kind::sequence;
  auto job = registry_.create(claimed.id, kind, true);
  job->cancel = claimed.cancel;
  const std::string request_id = "job-" + claimed.id;
  auto request = api::parse_json_body(claimed.request);
  auto work = request ? reader_(kind, std::make_shared<const api::JsonBody>(std::move(*request)), request_id)
                      : Expected<Work>(request.take_error());
  if (!work) {
    // What was valid when queued is not any more (a library deleted meanwhile): the job fails.
    runner_->finish(*job, result_key(kind, job->id),
                    api::job_failed_text(job->id, api::problem(work.error(), request_id)), false);
    registry_.remove(job->id);
    return job;
  }
  if (!run(job, std::move(*work), request_id)) return nullptr;
  return job;
}

bool JobLifecycle::run(const std::shared_ptr<Job>& job, Work work, const std::string& request_id) {
  const std::string kind = noun(job->kind);
  api::ResourceStore* store = this->store();
  const auto submitted = pool_.try_submit([this, job, work = std::move(work), store, kind, request_id] {
    job->state = Job::State::running;
    const auto start = Clock::now();
    api::Context context{store,        &job->cancel,        &job->progress,
                         caches_.text, caches_.adaptations, &job->best_score};
    api::Response answer;
    try {
      answer = work(context);
    } catch (...) {
      answer =
          api::problem(500, "Internal Server Error", "the " + kind + " failed unexpectedly", {}, request_id);
    }
    const bool cancel_asked = job->cancel;
    const auto progress = progress_of(*job);
    const bool cancelled = api::ended_cancelled(progress.kind, answer, cancel_asked);
    // A shared job stopped by this replica's shutdown is not cancelled: another replica runs it.
    const bool give_back = job->shared && cancelled && stopping_;
    const auto key = result_key(job->kind, job->id);
    const auto body = api::stored_result_text(job->id, answer, cancel_asked, progress);
    if (job->shared) {
      runner_->finish(*job, key, body, give_back);
    } else if (auto stored = store->put_sequence(key, body); !stored) {
      log_event(spdlog::level::err, "cannot store a result",
                {{"request_id", request_id}, {"kind", kind}, {"error", stored.error().message}});
    }
    metrics_.observe_evaluation(kind, cancelled ? "cancelled" : evaluation_outcome(answer),
                                std::chrono::duration<double>(Clock::now() - start).count());
    job->state = Job::State::finished;
    registry_.remove(job->id);
  });
  if (!submitted) {
    registry_.remove(job->id);
    metrics_.observe_evaluation(kind, "rejected", 0.0);
  }
  return submitted;
}

Expected<JobLifecycle::Found> JobLifecycle::find(Job::Kind kind, const std::string& id) const {
  if (auto job = registry_.find(id); job && job->state != Job::State::finished && job->kind == kind)
    return now_of(*job);
  if (runner_) {  // queued, or running on another replica
    auto shared = runner_->queue().status(id, noun(kind));
    if (!shared) return shared.take_error();
    if (*shared) {
      const auto& s = **shared;
      const char* status = s.cancel ? "cancelling" : s.running ? "running" : "queued";
      return Found{status, {api_kind(kind), s.progress, s.best_score}, {}};
    }
  }
  auto body = store()->sequence(result_key(kind, id));
  if (!body) return body.take_error();
  if (!*body) return unknown(kind, id);
  return Found{{}, {}, std::move(**body)};
}

Expected<JobLifecycle::Removal> JobLifecycle::cancel_or_delete(Job::Kind kind, const std::string& id) {
  auto job = registry_.find(id);
  const bool local = job && job->state != Job::State::finished && job->kind == kind;
  if (local) job->cancel = true;
  if (runner_ && (!local || job->shared)) {  // also in the database, so that whoever runs it stops
    auto asked = runner_->queue().cancel(id, noun(kind));
    if (!asked) return asked.take_error();
    if (*asked) return Removal::cancelling;
  }
  if (local) return Removal::cancelling;
  auto removed = store()->remove_sequence(result_key(kind, id));
  if (!removed) return removed.take_error();
  if (!*removed) return unknown(kind, id);
  return Removal::deleted;
}

void JobLifecycle::cancel_all() {
  stopping_ = true;
  registry_.cancel_all();
}

}  // namespace mpseq::server
