// api::TextCache: what was put under a key comes back for exactly that key (byte for byte), under
// hash collisions, eviction and threads, within its capacity.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "api/text_cache.hpp"

namespace mpseq::api {
namespace {

struct Item {
  std::string key, text;
};

// Keys like a trajectory's (a few KB of bits, with zero bytes), texts of varied length.
std::vector<Item> items(std::size_t count, std::size_t key_size, std::uint64_t seed) {
  std::mt19937_64 bits(seed);
  std::vector<Item> out;
  for (std::size_t i = 0; i < count; ++i) {
    Item item;
    for (std::size_t b = 0; b < key_size + i % 9; ++b) item.key += static_cast<char>(bits() & 0xff);
    item.text = "[" + std::to_string(bits()) + std::string(i % 50, 'x') + "]";
    out.push_back(std::move(item));
  }
  return out;
}

std::string looked_up(TextCache& cache, const std::string& key, const std::string& before = "") {
  std::string out = before;
  if (!cache.append(out, key)) return "<miss:" + out + ">";
  return out;
}

TEST(TextCache, WhatWasPutComesBackAfterWhatTheOutputHeld) {
  TextCache cache(1 << 20);
  const auto all = items(40, 400, 1);
  for (const auto& item : all) EXPECT_EQ(looked_up(cache, item.key, "p,"), "<miss:p,>");
  for (const auto& item : all) cache.put(item.key, item.text);
  for (const auto& item : all) EXPECT_EQ(looked_up(cache, item.key, "p,"), "p," + item.text);
  const auto stats = cache.stats();
  EXPECT_EQ(stats.misses, all.size());
  EXPECT_EQ(stats.hits, all.size());
  EXPECT_EQ(stats.entries, all.size());
}

TEST(TextCache, KeysDifferingInOneByteOrInLengthAreDifferentEntries) {
  TextCache cache(1 << 20);
  std::string a(400, '\0'), b = a, shorter = a.substr(0, 399);
  b[123] = '\x01';
  cache.put(a, "A");
  cache.put(b, "B");
  cache.put(shorter, "S");
  cache.put("", "E");
  EXPECT_EQ(looked_up(cache, a), "A");
  EXPECT_EQ(looked_up(cache, b), "B");
  EXPECT_EQ(looked_up(cache, shorter), "S");
  EXPECT_EQ(looked_up(cache, ""), "E");
  EXPECT_EQ(looked_up(cache, a + '\0'), "<miss:>");
  EXPECT_EQ(cache.stats().entries, 4u);
}

// Every key has the same hash: the keys decide, and the last one put holds the slot.
TEST(TextCache, KeysWithTheSameHashAreToldApart) {
  TextCache cache(1 << 20, [](std::string_view) -> std::uint64_t { return 7; });
  const auto all = items(10, 64, 2);
  for (const auto& item : all) {
    cache.put(item.key, item.text);
    EXPECT_EQ(looked_up(cache, item.key), item.text);
  }
  for (std::size_t i = 0; i + 1 < all.size(); ++i) EXPECT_EQ(looked_up(cache, all[i].key), "<miss:>");
  EXPECT_EQ(cache.stats().entries, 1u);
  EXPECT_EQ(looked_up(cache, all.back().key), all.back().text);
  // Putting what is there already changes nothing.
  cache.put(all.back().key, "other");
  EXPECT_EQ(looked_up(cache, all.back().key), all.back().text);
}

TEST(TextCache, StaysWithinItsCapacityOldestFirst) {
  const std::size_t capacity = 64 << 10;
  TextCache cache(capacity);
  const auto all = items(400, 1000, 3);  // ~1.1 KB each: ~450 KB against 64 KB
  for (const auto& item : all) {
    cache.put(item.key, item.text);
    EXPECT_LE(cache.stats().bytes, capacity);
  }
  const auto stats = cache.stats();
  EXPECT_GT(stats.evictions, 0u);
  EXPECT_EQ(stats.entries + stats.evictions, all.size());
  EXPECT_GT(stats.bytes, capacity / 2);  // the shards are filled, not emptied
  EXPECT_EQ(looked_up(cache, all.front().key), "<miss:>");  // the first went first
  EXPECT_EQ(looked_up(cache, all.back().key), all.back().text);
}

TEST(TextCache, AnEntryLargerThanAShardOrAZeroCapacityKeepsNothing) {
  TextCache small(16 * 1024);  // 1 KiB a shard
  small.put(std::string(2000, 'k'), "t");
  small.put("k", std::string(2000, 't'));
  small.put("k", "t");
  EXPECT_EQ(small.stats().entries, 1u);
  EXPECT_EQ(looked_up(small, "k"), "t");

  TextCache none(0);
  none.put("k", "t");
  EXPECT_EQ(looked_up(none, "k"), "<miss:>");
  EXPECT_EQ(none.stats().entries, 0u);
  EXPECT_EQ(none.stats().bytes, 0u);
}

TEST(TextCache, ThreadsSharingItGetWhatWasPut) {
  TextCache cache(256 << 10);  // small enough that threads evict while others read
  const auto all = items(300, 1000, 4);
  std::vector<int> wrong(4, 0), found(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      const auto mine = static_cast<std::size_t>(t);
      for (int round = 0; round < 5; ++round)
        for (std::size_t i = 0; i < all.size(); ++i) {
          const auto& item = all[(i * 7 + mine * 31) % all.size()];
          std::string out;
          if (cache.append(out, item.key)) {
            ++found[mine];
            if (out != item.text) ++wrong[mine];
          } else {
            cache.put(item.key, item.text);
          }
        }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(wrong[static_cast<std::size_t>(t)], 0);
    EXPECT_GT(found[static_cast<std::size_t>(t)], 0);
  }
  const auto stats = cache.stats();
  EXPECT_EQ(stats.hits + stats.misses, 4u * 5u * all.size());
  EXPECT_LE(stats.bytes, cache.capacity_bytes());
}

}  // namespace
}  // namespace mpseq::api
