#pragma once
// JSON text kept by the exact bytes it was written from, shared by the answers a server writes.
// A tic-tac-toe scene has finitely many targets, so the robot's adapted primitives, and the
// trajectories they are sampled at, recur from move to move: in a load run 93 % of the trajectory
// arrays written were ones written before (840 distinct of 12 000 in 300 moves), and writing their
// ~2 000 numbers was a fifth of the server's time per move. The sequence writer keys a trajectory's
// text by its numbers' bits (and the dimension names), so an answer built from the cache is byte for
// byte the one written afresh; continuous scenes, where trajectories never recur, pay a hash and a
// bounded insertion per trajectory.
//
// Thread-safe: shards, each a mutex over a map and its insertion order; when a shard is full its
// oldest entries go first. The capacity counts keys, texts and a per-entry overhead.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>

namespace mpseq::api {

class TextCache {
 public:
  struct Stats {
    std::uint64_t hits = 0;
    std::uint64_t misses = 0;
    std::uint64_t evictions = 0;
    std::size_t entries = 0;
    std::size_t bytes = 0;
  };

  // Entries are found by a hash of the key; equal hashes are told apart by comparing the keys.
  using Hash = std::uint64_t (*)(std::string_view key);
  static std::uint64_t hash_bytes(std::string_view key);

  explicit TextCache(std::size_t capacity_bytes, Hash hash = hash_bytes);
  TextCache(const TextCache&) = delete;
  TextCache& operator=(const TextCache&) = delete;

  // The text kept under `key` appended to `out` (true), or nothing (false: a miss, counted).
  bool append(std::string& out, std::string_view key);
  // Keeps `text` under `key`, unless an entry would exceed a shard's share of the capacity.
  void put(std::string_view key, std::string_view text);

  Stats stats() const;
  std::size_t capacity_bytes() const { return capacity_bytes_; }

  // What an entry is charged beyond its key and text (map node, order slot, allocation).
  static constexpr std::size_t kEntryOverhead = 96;

 private:
  struct Entry {
    std::string data;  // the key, then the text: one allocation, read front to back on a hit
    std::size_t key_size = 0;
    std::string_view key() const { return std::string_view(data).substr(0, key_size); }
    std::string_view text() const { return std::string_view(data).substr(key_size); }
  };
  struct Shard {
    mutable std::mutex mutex;
    std::unordered_map<std::uint64_t, Entry> entries;  // by the key's hash
    std::deque<std::uint64_t> order;                   // hashes, oldest first
    std::size_t bytes = 0;
  };
  static constexpr std::size_t kShards = 16;

  std::size_t shard_capacity() const { return capacity_bytes_ / kShards; }

  std::size_t capacity_bytes_;
  Hash hash_;
  std::array<Shard, kShards> shards_;
  std::atomic<std::uint64_t> hits_{0}, misses_{0}, evictions_{0};
};

}  // namespace mpseq::api
