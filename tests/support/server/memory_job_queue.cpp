#include "support/server/memory_job_queue.hpp"

namespace mpseq::testing {

Expected<void> MemoryJobQueue::enqueue(const std::string& id, const std::string& kind,
                                       const std::string& request) {
  std::lock_guard lock(mutex_);
  if (rows_.count(id)) return Error{ErrorCode::internal, "job '" + id + "' exists", {}};
  Row row;
  row.order = created_++;
  row.kind = kind;
  row.request = request;
  rows_.emplace(id, std::move(row));
  return {};
}

Expected<std::optional<server::ClaimedJob>> MemoryJobQueue::claim(const std::string& owner,
                                                                  std::chrono::milliseconds lease) {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  std::pair<const std::string, Row>* oldest = nullptr;
  for (auto& entry : rows_) {
    const Row& row = entry.second;
    const bool claimable = !row.running || row.lease_until < now;
    if (claimable && (!oldest || row.order < oldest->second.order)) oldest = &entry;
  }
  if (!oldest) return std::optional<server::ClaimedJob>();
  Row& row = oldest->second;
  row.running = true;
  row.owner = owner;
  row.lease_until = now + lease;
  ++row.claims;
  return std::optional<server::ClaimedJob>(
      server::ClaimedJob{oldest->first, row.kind, row.request, row.cancel, row.claims > 1});
}

Expected<std::optional<bool>> MemoryJobQueue::renew(const std::string& id, const std::string& owner,
                                                    std::chrono::milliseconds lease, std::uint64_t progress,
                                                    std::optional<double> best_score) {
  std::lock_guard lock(mutex_);
  const auto it = rows_.find(id);
  if (it == rows_.end() || !it->second.running || it->second.owner != owner) return std::optional<bool>();
  it->second.lease_until = Clock::now() + lease;
  it->second.progress = progress;
  it->second.best_score = best_score;
  return std::optional<bool>(it->second.cancel);
}

Expected<bool> MemoryJobQueue::complete(const std::string& id, const std::string& owner,
                                        const std::string& result_key, const std::string& body) {
  std::lock_guard lock(mutex_);
  const auto it = rows_.find(id);
  if (it == rows_.end() || it->second.owner != owner) return false;
  if (auto stored = results_.put_sequence(result_key, body); !stored) return stored.error();
  rows_.erase(it);
  return true;
}

Expected<void> MemoryJobQueue::release(const std::string& id, const std::string& owner) {
  std::lock_guard lock(mutex_);
  if (const auto it = rows_.find(id); it != rows_.end() && it->second.owner == owner) {
    it->second.running = false;
    it->second.owner.clear();
  }
  return {};
}

Expected<std::optional<server::SharedJobStatus>> MemoryJobQueue::status(const std::string& id,
                                                                        const std::string& kind) const {
  std::lock_guard lock(mutex_);
  const auto it = rows_.find(id);
  if (it == rows_.end() || it->second.kind != kind) return std::optional<server::SharedJobStatus>();
  const Row& row = it->second;
  return std::optional<server::SharedJobStatus>(
      server::SharedJobStatus{row.running, row.cancel, row.progress, row.best_score});
}

Expected<bool> MemoryJobQueue::cancel(const std::string& id, const std::string& kind) {
  std::lock_guard lock(mutex_);
  const auto it = rows_.find(id);
  if (it == rows_.end() || it->second.kind != kind) return false;
  it->second.cancel = true;
  return true;
}

MemoryJobQueue::State MemoryJobQueue::state(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = rows_.find(id);
  if (it == rows_.end()) return {};
  return {it->second.running ? "running" : "queued", it->second.owner, it->second.claims};
}

}  // namespace mpseq::testing
