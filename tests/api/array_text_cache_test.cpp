// api::ArrayTextCache: its text is append_json_numbers's for the same bits, whether written afresh or
// taken from the cache, under hash collisions, eviction and threads; it stays within its capacity.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "api/array_text_cache.hpp"
#include "api/json_writer.hpp"

namespace mpseq::api {
namespace {

std::string reference(const std::vector<double>& v) {
  std::string out;
  append_json_numbers(out, v.data(), v.size());
  return out;
}

std::string through(ArrayTextCache& cache, const std::vector<double>& v, const std::string& before = "") {
  std::string out = before;
  cache.append(out, v.data(), v.size());
  return out;
}

// Arrays like a trajectory's: 50 doubles of all magnitudes, and some with every kind of value.
std::vector<std::vector<double>> arrays(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 bits(seed);
  std::vector<std::vector<double>> out;
  for (std::size_t a = 0; a < count; ++a) {
    std::vector<double> v(50);
    for (auto& x : v) {
      const double mantissa = static_cast<double>(bits() >> 11) * 0x1p-53;
      x = std::ldexp(mantissa, static_cast<int>(bits() % 40) - 20) * ((bits() & 1) ? -1 : 1);
    }
    out.push_back(std::move(v));
  }
  out.push_back({0.0, -0.0, 1.0, 1e21, 5e-324, std::numeric_limits<double>::quiet_NaN(),
                 std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
  out.push_back({});
  return out;
}

TEST(ArrayTextCache, TextIsAppendJsonNumbersFirstAndAgain) {
  ArrayTextCache cache(1 << 20);
  const auto all = arrays(40, 1);
  for (const auto& v : all) EXPECT_EQ(through(cache, v, "prefix,"), "prefix," + reference(v));
  auto stats = cache.stats();
  EXPECT_EQ(stats.misses, all.size());
  EXPECT_EQ(stats.hits, 0u);
  EXPECT_EQ(stats.entries, all.size());
  for (const auto& v : all) EXPECT_EQ(through(cache, v, "[1,"), "[1," + reference(v));
  stats = cache.stats();
  EXPECT_EQ(stats.hits, all.size());
  EXPECT_EQ(stats.misses, all.size());
}

TEST(ArrayTextCache, ArraysDifferingInOneBitAreTwoEntries) {
  ArrayTextCache cache(1 << 20);
  std::vector<double> a(50, 0.25), b = a, zero{0.0}, negative_zero{-0.0};
  b[37] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(b[37]) + 1);
  EXPECT_EQ(through(cache, a), reference(a));
  EXPECT_EQ(through(cache, b), reference(b));
  EXPECT_NE(reference(a), reference(b));
  EXPECT_EQ(through(cache, zero), "[0.0]");
  EXPECT_EQ(through(cache, negative_zero), "[-0.0]");
  EXPECT_EQ(through(cache, zero), "[0.0]");
  EXPECT_EQ(through(cache, negative_zero), "[-0.0]");
  EXPECT_EQ(cache.stats().entries, 4u);
  EXPECT_EQ(cache.stats().hits, 2u);
}

// Every array has the same hash: the bits decide, and the last one written holds the slot.
TEST(ArrayTextCache, ArraysWithTheSameHashAreToldApartByTheirBits) {
  ArrayTextCache cache(1 << 20, 4096, [](const double*, std::size_t) -> std::uint64_t { return 7; });
  const auto all = arrays(10, 2);
  for (int round = 0; round < 3; ++round)
    for (const auto& v : all) EXPECT_EQ(through(cache, v), reference(v));
  EXPECT_EQ(cache.stats().entries, 1u);
  EXPECT_EQ(cache.stats().hits, 0u);
  EXPECT_EQ(through(cache, all.back()), reference(all.back()));
  EXPECT_EQ(cache.stats().hits, 1u);
}

TEST(ArrayTextCache, StaysWithinItsCapacityOldestFirst) {
  const std::size_t capacity = 64 << 10;
  ArrayTextCache cache(capacity);
  const auto all = arrays(400, 3);  // ~1.5 KB each: ~600 KB against 64 KB
  for (const auto& v : all) {
    EXPECT_EQ(through(cache, v), reference(v));
    EXPECT_LE(cache.stats().bytes, capacity);
  }
  const auto stats = cache.stats();
  EXPECT_GT(stats.evictions, 0u);
  EXPECT_EQ(stats.entries + stats.evictions, all.size());
  EXPECT_GT(stats.bytes, capacity / 2);  // the shards are filled, not emptied
  // The first arrays went first: writing them again misses; the last ones are still there.
  const auto misses = cache.stats().misses;
  EXPECT_EQ(through(cache, all.front()), reference(all.front()));
  EXPECT_EQ(cache.stats().misses, misses + 1);
  EXPECT_EQ(through(cache, all[all.size() - 3]), reference(all[all.size() - 3]));
  EXPECT_EQ(cache.stats().hits, 1u);
}

TEST(ArrayTextCache, LongArraysAndATinyCapacityBypassIt) {
  ArrayTextCache cache(1 << 20, 10);
  const std::vector<double> long_one(11, 0.5), short_one(10, 0.5);
  EXPECT_EQ(through(cache, long_one), reference(long_one));
  EXPECT_EQ(through(cache, short_one), reference(short_one));
  EXPECT_EQ(cache.stats().entries, 1u);

  ArrayTextCache none(0);
  EXPECT_EQ(through(none, short_one), reference(short_one));
  EXPECT_EQ(through(none, short_one), reference(short_one));
  EXPECT_EQ(none.stats().entries, 0u);
  EXPECT_EQ(none.stats().bytes, 0u);
}

TEST(ArrayTextCache, ThreadsSharingItGetTheSameText) {
  ArrayTextCache cache(256 << 10);  // small enough that threads evict while others read
  const auto all = arrays(300, 4);
  std::vector<std::string> expected;
  for (const auto& v : all) expected.push_back(reference(v));
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 5; ++round)
        for (std::size_t i = 0; i < all.size(); ++i) {
          const std::size_t k = (i * 7 + static_cast<std::size_t>(t) * 31) % all.size();
          if (through(cache, all[k]) != expected[k]) ++wrong[static_cast<std::size_t>(t)];
        }
    });
  for (auto& th : threads) th.join();
  for (const int w : wrong) EXPECT_EQ(w, 0);
  const auto stats = cache.stats();
  EXPECT_EQ(stats.hits + stats.misses, 4u * 5u * all.size());
  EXPECT_GT(stats.hits, 0u);
  EXPECT_LE(stats.bytes, cache.capacity_bytes());
}

}  // namespace
}  // namespace mpseq::api
