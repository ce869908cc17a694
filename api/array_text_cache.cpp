#include "api/array_text_cache.hpp"

#include <bit>
#include <cstring>

#include "api/json_writer.hpp"

namespace mpseq::api {
namespace {

bool same_bits(const std::vector<double>& stored, const double* values, std::size_t n) {
  return stored.size() == n && (n == 0 || std::memcmp(stored.data(), values, n * sizeof(double)) == 0);
}

std::size_t charge(std::size_t n, std::size_t text) {
  return n * sizeof(double) + text + ArrayTextCache::kEntryOverhead;
}

}  // namespace

// The bits of the array and its length, mixed word by word (a multiply and a rotation each:
// ~1 ns a number, against ~60 ns to write one).
std::uint64_t ArrayTextCache::hash_bits(const double* values, std::size_t n) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ n;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= std::bit_cast<std::uint64_t>(values[i]);
    h *= 0xff51afd7ed558ccdULL;
    h = std::rotl(h, 29);
  }
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  return h ^ (h >> 33);
}

ArrayTextCache::ArrayTextCache(std::size_t capacity_bytes, std::size_t max_length, Hash hash)
    : capacity_bytes_(capacity_bytes), max_length_(max_length), hash_(hash) {}

void ArrayTextCache::append(std::string& out, const double* values, std::size_t n) {
  if (n > max_length_ || charge(n, 0) > shard_capacity()) {
    append_json_numbers(out, values, n);
    return;
  }
  const std::uint64_t h = hash_(values, n);
  Shard& shard = shards_[h % kShards];
  {
    const std::lock_guard lock(shard.mutex);
    if (const auto it = shard.entries.find(h);
        it != shard.entries.end() && same_bits(it->second.values, values, n)) {
      out += it->second.text;
      hits_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
  }
  // Written outside the lock: the other threads' lookups do not wait for the digits.
  misses_.fetch_add(1, std::memory_order_relaxed);
  const std::size_t start = out.size();
  append_json_numbers(out, values, n);
  const std::size_t size = charge(n, out.size() - start);
  if (size > shard_capacity()) return;

  const std::lock_guard lock(shard.mutex);
  auto [it, inserted] = shard.entries.try_emplace(h);
  if (!inserted) {  // another thread wrote it meanwhile, or a different array has the same hash
    if (same_bits(it->second.values, values, n)) return;
    shard.bytes -= charge(it->second.values.size(), it->second.text.size());
  } else {
    shard.order.push_back(h);
  }
  it->second.values.assign(values, values + n);
  it->second.text.assign(out, start, std::string::npos);
  shard.bytes += size;
  while (shard.bytes > shard_capacity() && !shard.order.empty()) {
    const std::uint64_t oldest = shard.order.front();
    shard.order.pop_front();
    const auto victim = shard.entries.find(oldest);
    shard.bytes -= charge(victim->second.values.size(), victim->second.text.size());
    shard.entries.erase(victim);
    evictions_.fetch_add(1, std::memory_order_relaxed);
  }
}

ArrayTextCache::Stats ArrayTextCache::stats() const {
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
