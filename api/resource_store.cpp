#include "api/resource_store.hpp"

#include <chrono>
#include <ctime>

namespace mpseq::api {

const char* to_string(ResourceKind kind) { return kind == ResourceKind::grammar ? "grammar" : "library"; }
const char* collection_path(ResourceKind kind) {
  return kind == ResourceKind::grammar ? "/v1/grammars" : "/v1/libraries";
}

Expected<std::shared_ptr<const grammar::Grammar>> ResourceStore::grammar(std::string_view id_or_name) const {
  if (const auto r = find(ResourceKind::grammar, id_or_name)) return r->grammar;
  if (auto reachable = check(); !reachable) return reachable.error();
  return std::shared_ptr<const grammar::Grammar>();
}

Expected<std::shared_ptr<const primitives::Library>> ResourceStore::library(
    std::string_view id_or_name) const {
  if (const auto r = find(ResourceKind::library, id_or_name)) return r->library;
  if (auto reachable = check(); !reachable) return reachable.error();
  return std::shared_ptr<const primitives::Library>();
}

std::string MemoryResourceStore::now_rfc3339() {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void MemoryResourceStore::recompute_alias(Collection& c, const std::string& name) {
  if (name.empty()) return;
  const Entry* best = nullptr;
  for (const auto& [id, entry] : c.by_id)
    if (entry.resource->name == name && (!best || entry.uploaded > best->uploaded)) best = &entry;
  if (best) c.alias[name] = best->resource->id;
  else c.alias.erase(name);
}

Expected<PutOutcome> MemoryResourceStore::put(StoredResource resource) {
  std::lock_guard lock(mutex_);
  auto& c = collection(resource.kind);
  ++counter_;
  if (auto it = c.by_id.find(resource.id); it != c.by_id.end()) {
    it->second.uploaded = counter_;
    recompute_alias(c, it->second.resource->name);
    return PutOutcome{it->second.resource, false};
  }
  resource.sequence = counter_;
  if (resource.created.empty()) resource.created = now_rfc3339();
  auto ptr = std::make_shared<const StoredResource>(std::move(resource));
  c.by_id[ptr->id] = Entry{ptr, counter_};
  c.by_sequence[ptr->sequence] = ptr->id;
  if (!ptr->name.empty()) c.alias[ptr->name] = ptr->id;
  return PutOutcome{ptr, true};
}

StoredResourcePtr MemoryResourceStore::find(ResourceKind kind, std::string_view id_or_name) const {
  std::lock_guard lock(mutex_);
  const auto& c = collection(kind);
  if (auto it = c.by_id.find(id_or_name); it != c.by_id.end()) return it->second.resource;
  if (auto a = c.alias.find(id_or_name); a != c.alias.end())
    if (auto it = c.by_id.find(a->second); it != c.by_id.end()) return it->second.resource;
  return nullptr;
}

StoredResourcePtr MemoryResourceStore::find_id(ResourceKind kind, std::string_view id) const {
  std::lock_guard lock(mutex_);
  const auto& c = collection(kind);
  if (auto it = c.by_id.find(id); it != c.by_id.end()) return it->second.resource;
  return nullptr;
}

ResourcePage MemoryResourceStore::list(ResourceKind kind, std::int64_t after, std::size_t limit) const {
  std::lock_guard lock(mutex_);
  const auto& c = collection(kind);
  ResourcePage page;
  for (auto it = c.by_sequence.upper_bound(after); it != c.by_sequence.end(); ++it) {
    if (page.items.size() == limit) {
      page.next = page.items.back()->sequence;
      break;
    }
    page.items.push_back(c.by_id.find(it->second)->second.resource);
  }
  return page;
}

Expected<bool> MemoryResourceStore::remove(ResourceKind kind, std::string_view id) {
  std::lock_guard lock(mutex_);
  auto& c = collection(kind);
  auto it = c.by_id.find(id);
  if (it == c.by_id.end()) return false;
  const std::string name = it->second.resource->name;
  c.by_sequence.erase(it->second.resource->sequence);
  c.by_id.erase(it);
  recompute_alias(c, name);
  return true;
}

void MemoryResourceStore::insert_loaded(StoredResource resource, std::int64_t uploaded) {
  std::lock_guard lock(mutex_);
  auto& c = collection(resource.kind);
  counter_ = std::max({counter_, resource.sequence, uploaded});
  auto ptr = std::make_shared<const StoredResource>(std::move(resource));
  c.by_id[ptr->id] = Entry{ptr, uploaded};
  c.by_sequence[ptr->sequence] = ptr->id;
  recompute_alias(c, ptr->name);
}

void MemoryResourceStore::touch(ResourceKind kind, std::string_view id, std::int64_t uploaded) {
  std::lock_guard lock(mutex_);
  auto& c = collection(kind);
  counter_ = std::max(counter_, uploaded);
  if (auto it = c.by_id.find(id); it != c.by_id.end()) {
    it->second.uploaded = uploaded;
    recompute_alias(c, it->second.resource->name);
  }
}

std::size_t MemoryResourceStore::count(ResourceKind kind) const {
  std::lock_guard lock(mutex_);
  return collection(kind).by_id.size();
}

std::int64_t MemoryResourceStore::next_sequence() const {
  std::lock_guard lock(mutex_);
  return counter_ + 1;
}

Expected<void> MemoryResourceStore::put_sequence(const std::string& id, const std::string& body) {
  std::lock_guard lock(mutex_);
  sequences_[id] = body;
  return {};
}

Expected<std::optional<std::string>> MemoryResourceStore::sequence(std::string_view id) const {
  std::lock_guard lock(mutex_);
  if (auto it = sequences_.find(id); it != sequences_.end()) return std::optional<std::string>(it->second);
  return std::optional<std::string>();
}

Expected<bool> MemoryResourceStore::remove_sequence(std::string_view id) {
  std::lock_guard lock(mutex_);
  auto it = sequences_.find(id);
  if (it == sequences_.end()) return false;
  sequences_.erase(it);
  return true;
}

}  // namespace mpseq::api
