#pragma once
// The JSON text of arrays of doubles, kept by their exact bits and shared by the requests a server
// answers. A tic-tac-toe scene has finitely many targets, so the robot's adapted primitives, and
// the trajectories they are sampled at, recur from move to move: in a load run 93 % of the
// trajectory arrays written are ones written before (840 distinct of 12 000 in 300 moves), and
// writing their ~2 000 numbers afresh is a fifth of the server's time per move. The text is a pure
// function of the bits, so an answer built from the cache is byte for byte the one written afresh;
// continuous scenes, where arrays never recur, pay a hash and a bounded insertion per array.
//
// Thread-safe and bounded (engine/core/bounded_memo.hpp): when full, the oldest arrays go first. The
// capacity counts the numbers, their text and a per-entry overhead.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/bounded_memo.hpp"

namespace mpseq::api {

class ArrayTextCache {
 public:
  using Stats = MemoStats;

  // The key of an array: a hash of its bits; equal hashes are told apart by comparing the bits.
  using Hash = std::uint64_t (*)(const double* values, std::size_t n);
  static std::uint64_t hash_bits(const double* values, std::size_t n);

  // Arrays longer than max_length (or larger than a shard) are written without the cache.
  explicit ArrayTextCache(std::size_t capacity_bytes, std::size_t max_length = 4096, Hash hash = hash_bits);
  ArrayTextCache(const ArrayTextCache&) = delete;
  ArrayTextCache& operator=(const ArrayTextCache&) = delete;

  // Appends "[a,b,...]" for values[0..n) to out, as append_json_numbers writes it.
  void append(std::string& out, const double* values, std::size_t n);

  Stats stats() const;
  std::size_t capacity_bytes() const { return memo_.capacity_bytes(); }

  // What an entry is charged beyond its numbers and text (map node, order slot, allocations).
  static constexpr std::size_t kEntryOverhead = 96;

 private:
  struct Entry {
    std::vector<double> values;
    std::string text;
  };

  std::size_t max_length_;
  Hash hash_;
  BoundedMemo<Entry> memo_;
};

}  // namespace mpseq::api
