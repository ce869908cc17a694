#include "api/text_cache.hpp"

#include <bit>
#include <cstring>

namespace mpseq::api {
namespace {

std::size_t charge(std::size_t data) { return data + TextCache::kEntryOverhead; }

}  // namespace

// Eight bytes at a time, a multiply and a rotation each: ~1 ns for a trajectory's number, against
// ~60 ns to write one.
std::uint64_t TextCache::hash_bytes(std::string_view key) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ key.size();
  const auto mix = [&h](std::uint64_t word) {
    h ^= word;
    h *= 0xff51afd7ed558ccdULL;
    h = std::rotl(h, 29);
  };
  std::size_t i = 0;
  for (; i + 8 <= key.size(); i += 8) {
    std::uint64_t word;
    std::memcpy(&word, key.data() + i, 8);
    mix(word);
  }
  if (i < key.size()) {
    std::uint64_t word = 0;
    std::memcpy(&word, key.data() + i, key.size() - i);
    mix(word);
  }
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  return h ^ (h >> 33);
}

TextCache::TextCache(std::size_t capacity_bytes, Hash hash) : capacity_bytes_(capacity_bytes), hash_(hash) {}

bool TextCache::append(std::string& out, std::string_view key) {
  const std::uint64_t h = hash_(key);
  Shard& shard = shards_[h % kShards];
  {
    const std::lock_guard lock(shard.mutex);
    if (const auto it = shard.entries.find(h); it != shard.entries.end() && it->second.key() == key) {
      out += it->second.text();
      hits_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
  }
  misses_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void TextCache::put(std::string_view key, std::string_view text) {
  const std::size_t size = charge(key.size() + text.size());
  if (size > shard_capacity()) return;
  const std::uint64_t h = hash_(key);
  Shard& shard = shards_[h % kShards];
  // The entry is made before the lock: the other threads' lookups do not wait for the copy.
  Entry entry;
  entry.data.reserve(key.size() + text.size());
  entry.data.append(key).append(text);
  entry.key_size = key.size();

  const std::lock_guard lock(shard.mutex);
  auto [it, inserted] = shard.entries.try_emplace(h);
  if (!inserted) {  // another thread kept it meanwhile, or a different key has the same hash
    if (it->second.key() == key) return;
    shard.bytes -= charge(it->second.data.size());
  } else {
    shard.order.push_back(h);
  }
  it->second = std::move(entry);
  shard.bytes += size;
  while (shard.bytes > shard_capacity() && !shard.order.empty()) {
    const std::uint64_t oldest = shard.order.front();
    shard.order.pop_front();
    const auto victim = shard.entries.find(oldest);
    shard.bytes -= charge(victim->second.data.size());
    shard.entries.erase(victim);
    evictions_.fetch_add(1, std::memory_order_relaxed);
  }
}

TextCache::Stats TextCache::stats() const {
  Stats s;
  s.hits = hits_.load(std::memory_order_relaxed);
  s.misses = misses_.load(std::memory_order_relaxed);
  s.evictions = evictions_.load(std::memory_order_relaxed);
  for (const auto& shard : shards_) {
    const std::lock_guard lock(shard.mutex);
    s.entries += shard.entries.size();
    s.bytes += shard.bytes;
  }
  return s;
}

}  // namespace mpseq::api
