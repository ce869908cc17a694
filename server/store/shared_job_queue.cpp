#include "server/store/shared_job_queue.hpp"

#include <cstdio>

namespace mpseq::server {
namespace {

std::string interval(std::chrono::milliseconds lease) {
  return std::to_string(lease.count()) + " milliseconds";
}

std::optional<std::string> real_text(std::optional<double> value) {
  if (!value) return std::nullopt;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", *value);
  return std::string(buffer);
}

}  // namespace

Expected<void> SharedJobQueue::enqueue(const std::string& id, const std::string& kind,
                                       const std::string& request) {
  auto done = pool_->run("INSERT INTO jobs (id, kind, request) VALUES ($1, $2, $3)", {id, kind, request});
  if (!done) return done.take_error();
  return {};
}

Expected<std::optional<ClaimedJob>> SharedJobQueue::claim(const std::string& owner,
                                                          std::chrono::milliseconds lease) {
  auto rows = pool_->run(
      "UPDATE jobs SET state = 'running', owner = $1, lease_until = clock_timestamp() + $2::interval, "
      "claims = claims + 1 "
      "WHERE id = (SELECT id FROM jobs WHERE state = 'queued' OR lease_until < clock_timestamp() "
      "            ORDER BY created LIMIT 1 FOR UPDATE SKIP LOCKED) "
      "RETURNING id, kind, request, cancel, claims > 1",
      {owner, interval(lease)});
  if (!rows) return rows.take_error();
  if (rows->size() == 0) return std::optional<ClaimedJob>();
  return std::optional<ClaimedJob>(ClaimedJob{rows->text(0, 0), rows->text(0, 1), rows->text(0, 2),
                                              rows->boolean(0, 3), rows->boolean(0, 4)});
}

Expected<std::optional<bool>> SharedJobQueue::renew(const std::string& id, const std::string& owner,
                                                    std::chrono::milliseconds lease, std::uint64_t progress,
                                                    std::optional<double> best_score) {
  auto rows = pool_->run(
      "UPDATE jobs SET lease_until = clock_timestamp() + $3::interval, progress = $4, best_score = $5 "
      "WHERE id = $1 AND owner = $2 AND state = 'running' RETURNING cancel",
      {id, owner, interval(lease), std::to_string(progress), real_text(best_score)});
  if (!rows) return rows.take_error();
  if (rows->size() == 0) return std::optional<bool>();
  return std::optional<bool>(rows->boolean(0, 0));
}

Expected<bool> SharedJobQueue::complete(const std::string& id, const std::string& owner,
                                        const std::string& result_key, const std::string& body) {
  // One statement, so one transaction: the result exists exactly when the job row is gone.
  auto rows = pool_->run(
      "WITH done AS (DELETE FROM jobs WHERE id = $1 AND owner = $2 RETURNING id) "
      "INSERT INTO results (id, body) SELECT $3, $4 FROM done "
      "ON CONFLICT (id) DO UPDATE SET body = EXCLUDED.body, created = now() RETURNING id",
      {id, owner, result_key, body});
  if (!rows) return rows.take_error();
  return rows->size() > 0;
}

Expected<void> SharedJobQueue::release(const std::string& id, const std::string& owner) {
  auto done = pool_->run(
      "UPDATE jobs SET state = 'queued', owner = NULL, lease_until = NULL WHERE id = $1 AND owner = $2",
      {id, owner});
  if (!done) return done.take_error();
  return {};
}

Expected<std::optional<SharedJobStatus>> SharedJobQueue::status(const std::string& id,
                                                                const std::string& kind) const {
  auto rows = pool_->run("SELECT state, cancel, progress, best_score FROM jobs WHERE id = $1 AND kind = $2",
                         {id, kind});
  if (!rows) return rows.take_error();
  if (rows->size() == 0) return std::optional<SharedJobStatus>();
  SharedJobStatus s;
  s.running = rows->text(0, 0) == "running";
  s.cancel = rows->boolean(0, 1);
  s.progress = static_cast<std::uint64_t>(rows->integer(0, 2));
  if (!rows->null(0, 3)) s.best_score = rows->real(0, 3);
  return std::optional<SharedJobStatus>(s);
}

Expected<bool> SharedJobQueue::cancel(const std::string& id, const std::string& kind) {
  auto done = pool_->run("UPDATE jobs SET cancel = true WHERE id = $1 AND kind = $2", {id, kind});
  if (!done) return done.take_error();
  return done->affected() > 0;
}

Expected<std::size_t> SharedJobQueue::depth() const {
  auto rows = pool_->run("SELECT count(*) FROM jobs");
  if (!rows) return rows.take_error();
  return static_cast<std::size_t>(rows->integer(0, 0));
}

}  // namespace mpseq::server
