#pragma once
// A bounded, thread-safe memo for pure functions: entries found by a 64-bit hash of their inputs
// and confirmed by comparing the inputs themselves (a hash collision is a miss, never a wrong
// answer). Shards, each a mutex over a map and its insertion order; a full shard drops its oldest
// entries first. The caller says what an entry costs; the capacity bounds the sum.
//
// Used for what an answer recomputes bit for bit from request to request: the adapted primitives
// of a fixed scene (primitives::AdaptationCache) and the text of their trajectories
// (api::ArrayTextCache).
#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <unordered_map>
#include <utility>

namespace mpseq {

// A hash of a sequence of 64-bit words (a multiply and a rotation each, ~1 ns a word), seeded with
// their count; the memos' keys.
class WordHash {
 public:
  explicit WordHash(std::uint64_t count) : h_(0x9e3779b97f4a7c15ULL ^ count) {}
  void add(std::uint64_t word) {
    h_ ^= word;
    h_ *= 0xff51afd7ed558ccdULL;
    h_ = std::rotl(h_, 29);
  }
  std::uint64_t value() const {
    std::uint64_t h = h_ ^ (h_ >> 33);
    h *= 0xc4ceb9fe1a85ec53ULL;
    return h ^ (h >> 33);
  }

 private:
  std::uint64_t h_;
};

struct MemoStats {
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t evictions = 0;
  std::size_t entries = 0;
  std::size_t bytes = 0;
};

template <class Entry>
class BoundedMemo {
 public:
  explicit BoundedMemo(std::size_t capacity_bytes) : capacity_bytes_(capacity_bytes) {}
  BoundedMemo(const BoundedMemo&) = delete;
  BoundedMemo& operator=(const BoundedMemo&) = delete;

  std::size_t capacity_bytes() const { return capacity_bytes_; }
  // The largest entry that can be kept.
  std::size_t shard_capacity() const { return capacity_bytes_ / kShards; }

  // When the entry under `hash` satisfies same(entry), calls use(entry) under the shard's lock
  // and answers true (a hit); otherwise false (a miss).
  template <class Same, class Use>
  bool find(std::uint64_t hash, Same&& same, Use&& use) {
    Shard& shard = shards_[hash % kShards];
    {
      const std::lock_guard lock(shard.mutex);
      if (const auto it = shard.entries.find(hash); it != shard.entries.end() && same(it->second.entry)) {
        use(it->second.entry);
        hits_.fetch_add(1, std::memory_order_relaxed);
        return true;
      }
    }
    misses_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  // Keeps `entry` under `hash`, charged `bytes`, unless an entry with the same inputs
  // (same_inputs(kept, entry)) is already there: another thread computed it meanwhile. An entry
  // with the same hash but other inputs is replaced. Entries larger than a shard are not kept.
  template <class SameInputs>
  void insert(std::uint64_t hash, Entry entry, std::size_t bytes, SameInputs&& same_inputs) {
    if (bytes > shard_capacity()) return;
    Shard& shard = shards_[hash % kShards];
    Entry replaced;  // destroyed after the lock is released
    const std::lock_guard lock(shard.mutex);
    auto [it, inserted] = shard.entries.try_emplace(hash);
    if (!inserted) {
      if (same_inputs(it->second.entry, entry)) return;
      shard.bytes -= it->second.bytes;
      replaced = std::exchange(it->second.entry, std::move(entry));
    } else {
      shard.order.push_back(hash);
      it->second.entry = std::move(entry);
    }
    it->second.bytes = bytes;
    shard.bytes += bytes;
    while (shard.bytes > shard_capacity() && !shard.order.empty()) {
      const std::uint64_t oldest = shard.order.front();
      shard.order.pop_front();
      const auto victim = shard.entries.find(oldest);
      shard.bytes -= victim->second.bytes;
      shard.entries.erase(victim);
      evictions_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  MemoStats stats() const {
    MemoStats s;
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

 private:
  struct Slot {
    Entry entry;
    std::size_t bytes = 0;
  };
  struct Shard {
    mutable std::mutex mutex;
    std::unordered_map<std::uint64_t, Slot> entries;  // by the inputs' hash
    std::deque<std::uint64_t> order;                  // hashes, oldest first
    std::size_t bytes = 0;
  };
  static constexpr std::size_t kShards = 16;

  std::size_t capacity_bytes_;
  std::array<Shard, kShards> shards_;
  std::atomic<std::uint64_t> hits_{0}, misses_{0}, evictions_{0};
};

}  // namespace mpseq
