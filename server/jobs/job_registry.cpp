#include "server/jobs/job_registry.hpp"

namespace mpseq::server {

std::shared_ptr<Job> JobRegistry::create(std::string id, Job::Kind kind, bool shared) {
  auto job = std::make_shared<Job>(id, kind, shared);
  std::lock_guard lock(mutex_);
  jobs_[std::move(id)] = job;
  return job;
}

std::shared_ptr<Job> JobRegistry::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

void JobRegistry::remove(const std::string& id) {
  std::lock_guard lock(mutex_);
  jobs_.erase(id);
}

void JobRegistry::cancel_all() {
  std::lock_guard lock(mutex_);
  for (auto& [id, job] : jobs_) job->cancel = true;
}

std::size_t JobRegistry::active() const {
  std::lock_guard lock(mutex_);
  return jobs_.size();
}

}  // namespace mpseq::server
