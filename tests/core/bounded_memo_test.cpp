// BoundedMemo: a hash collision is a miss and never a wrong answer, a full shard drops its oldest
// entries first, nothing larger than a shard is kept, and the counts say what happened.
#include "engine/core/bounded_memo.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mpseq {
namespace {

struct Entry {
  int input = 0;
  std::string answer;
};

bool same_inputs(const Entry& a, const Entry& b) {
  return a.input == b.input;
}

// The answer kept for `input` under `hash`, or "" on a miss.
std::string lookup(BoundedMemo<Entry>& memo, std::uint64_t hash, int input) {
  std::string out;
  memo.find(
      hash, [input](const Entry& e) { return e.input == input; }, [&out](const Entry& e) { out = e.answer; });
  return out;
}

TEST(BoundedMemo, ACollisionIsAMissNeverAWrongAnswer) {
  BoundedMemo<Entry> memo(16 << 10);
  memo.insert(42, Entry{1, "one"}, 100, same_inputs);
  EXPECT_EQ(lookup(memo, 42, 1), "one");
  EXPECT_EQ(lookup(memo, 42, 2), "");                  // same hash, other input
  memo.insert(42, Entry{2, "two"}, 100, same_inputs);  // replaces the colliding entry
  EXPECT_EQ(lookup(memo, 42, 2), "two");
  EXPECT_EQ(lookup(memo, 42, 1), "");
  memo.insert(42, Entry{2, "again"}, 100, same_inputs);  // already there: kept as it was
  EXPECT_EQ(lookup(memo, 42, 2), "two");
  const auto s = memo.stats();
  EXPECT_EQ(s.hits, 3u);
  EXPECT_EQ(s.misses, 2u);
  EXPECT_EQ(s.entries, 1u);
  EXPECT_EQ(s.bytes, 100u);
  EXPECT_EQ(s.evictions, 0u);
}

TEST(BoundedMemo, AFullShardDropsItsOldestFirst) {
  BoundedMemo<Entry> memo(16 * 300);  // 300 bytes a shard
  // Hashes 0, 16, 32, ... all fall in shard 0.
  for (int i = 0; i < 5; ++i)
    memo.insert(16u * static_cast<unsigned>(i), Entry{i, std::to_string(i)}, 100, same_inputs);
  EXPECT_EQ(lookup(memo, 0, 0), "");
  EXPECT_EQ(lookup(memo, 16, 1), "");
  for (int i = 2; i < 5; ++i) EXPECT_EQ(lookup(memo, 16u * static_cast<unsigned>(i), i), std::to_string(i));
  const auto s = memo.stats();
  EXPECT_EQ(s.evictions, 2u);
  EXPECT_EQ(s.entries, 3u);
  EXPECT_EQ(s.bytes, 300u);
  // Another shard is not touched by shard 0 being full.
  memo.insert(1, Entry{9, "nine"}, 300, same_inputs);
  EXPECT_EQ(lookup(memo, 1, 9), "nine");
  EXPECT_EQ(memo.stats().evictions, 2u);
}

TEST(BoundedMemo, NothingLargerThanAShardIsKept) {
  BoundedMemo<Entry> memo(16 * 300);
  memo.insert(3, Entry{1, "big"}, 301, same_inputs);
  EXPECT_EQ(lookup(memo, 3, 1), "");
  EXPECT_EQ(memo.stats().entries, 0u);
  EXPECT_EQ(memo.stats().bytes, 0u);
}

TEST(BoundedMemo, WordHashSeesEveryWordAndTheCount) {
  auto hash = [](std::initializer_list<std::uint64_t> words) {
    WordHash h(words.size());
    for (auto w : words) h.add(w);
    return h.value();
  };
  EXPECT_EQ(hash({1, 2, 3}), hash({1, 2, 3}));
  EXPECT_NE(hash({1, 2, 3}), hash({1, 2, 4}));
  EXPECT_NE(hash({1, 2, 3}), hash({2, 1, 3}));
  EXPECT_NE(hash({0}), hash({0, 0}));
}

}  // namespace
}  // namespace mpseq
