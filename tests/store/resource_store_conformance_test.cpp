// One behaviour for both stores: the same typed suite runs against SQLite and a real PostgreSQL
// (started by the test, see tests/support/store/postgres_server.hpp). "b" is a second replica where
// the backend has replicas, so what one replica writes is asserted visible through the other.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include "store/store_backends.hpp"

namespace mpseq::testing {
namespace {

using api::ResourceKind;

template <class Backend>
class StoreConformance : public ::testing::Test {
 protected:
  Backend backend;
};

using Backends = ::testing::Types<SqliteBackend, PostgresBackend>;
class BackendNames {
 public:
  template <class T>
  static std::string GetName(int) {
    return std::is_same_v<T, SqliteBackend> ? "Sqlite" : "Postgres";
  }
};
TYPED_TEST_SUITE(StoreConformance, Backends, BackendNames);

TYPED_TEST(StoreConformance, AnUploadIsContentAddressedAndIdempotent) {
  auto& a = this->backend.a();
  auto& b = this->backend.b();
  auto first = a.put(grammar_named("g", "x"));
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_TRUE(first->created);
  EXPECT_EQ(first->resource->id.size(), 64u);
  auto again = b.put(grammar_named("g", "x"));
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_FALSE(again->created);
  EXPECT_EQ(again->resource->id, first->resource->id);
  EXPECT_EQ(again->resource->sequence, first->resource->sequence);
  EXPECT_EQ(again->resource->created, first->resource->created);
  EXPECT_EQ(a.count(ResourceKind::grammar), 1u);
  EXPECT_EQ(b.count(ResourceKind::grammar), 1u);
  EXPECT_EQ(b.count(ResourceKind::library), 0u);
  const auto found = b.find(ResourceKind::grammar, first->resource->id);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->canonical, first->resource->canonical);
  ASSERT_TRUE(found->grammar);  // the model, parsed, ready for evaluation
  EXPECT_FALSE(b.find(ResourceKind::library, first->resource->id));  // kinds are apart
}

TYPED_TEST(StoreConformance, ConcurrentIdenticalUploadsFromBothReplicasMakeOneResource) {
  auto& a = this->backend.a();
  auto& b = this->backend.b();
  constexpr int kThreads = 8;
  constexpr int kEach = 25;
  std::atomic<int> created{0};
  std::atomic<int> failed{0};
  std::vector<std::string> ids(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      auto& store = t % 2 == 0 ? a : b;
      for (int i = 0; i < kEach; ++i) {
        auto outcome = store.put(grammar_named("same", "y"));
        if (!outcome) {
          ++failed;
          continue;
        }
        if (outcome->created) ++created;
        ids[static_cast<std::size_t>(t)] = outcome->resource->id;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failed.load(), 0);
  EXPECT_EQ(created.load(), 1);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 1u);
  EXPECT_EQ(a.count(ResourceKind::grammar), 1u);
  EXPECT_EQ(a.list(ResourceKind::grammar, 0, 100).items.size(), 1u);
}

TYPED_TEST(StoreConformance, ANameMeansItsNewestUploadOnEveryReplica) {
  auto& a = this->backend.a();
  auto& b = this->backend.b();
  auto v1 = a.put(grammar_named("alias", "one"));
  auto v2 = b.put(grammar_named("alias", "two"));
  ASSERT_TRUE(v1 && v2);
  ASSERT_NE(v1->resource->id, v2->resource->id);
  EXPECT_EQ(a.find(ResourceKind::grammar, "alias")->id, v2->resource->id);
  EXPECT_EQ(b.find(ResourceKind::grammar, "alias")->id, v2->resource->id);
  // Uploading v1 again makes it the newest upload of the name, for both replicas at once.
  ASSERT_TRUE(b.put(grammar_named("alias", "one")));
  EXPECT_EQ(a.find(ResourceKind::grammar, "alias")->id, v1->resource->id);
  EXPECT_EQ(b.find(ResourceKind::grammar, "alias")->id, v1->resource->id);
  // Deleting it hands the name back to v2.
  auto removed = a.remove(ResourceKind::grammar, v1->resource->id);
  ASSERT_TRUE(removed);
  EXPECT_TRUE(*removed);
  EXPECT_EQ(b.find(ResourceKind::grammar, "alias")->id, v2->resource->id);
  EXPECT_FALSE(b.find(ResourceKind::grammar, "nobody-has-this-name"));
  EXPECT_FALSE(b.find(ResourceKind::grammar, ""));
}

TYPED_TEST(StoreConformance, ADeleteIsSeenEverywhere) {
  auto& a = this->backend.a();
  auto& b = this->backend.b();
  auto put = a.put(grammar_named("doomed", "z"));
  ASSERT_TRUE(put);
  const auto id = put->resource->id;
  ASSERT_TRUE(b.find(ResourceKind::grammar, id));  // b has it in memory now
  ASSERT_TRUE(b.find(ResourceKind::grammar, "doomed"));
  auto removed = a.remove(ResourceKind::grammar, id);
  ASSERT_TRUE(removed);
  EXPECT_TRUE(*removed);
  EXPECT_FALSE(b.find(ResourceKind::grammar, id));
  EXPECT_FALSE(b.find(ResourceKind::grammar, "doomed"));
  EXPECT_TRUE(b.list(ResourceKind::grammar, 0, 10).items.empty());
  EXPECT_EQ(b.count(ResourceKind::grammar), 0u);
  auto twice = b.remove(ResourceKind::grammar, id);
  ASSERT_TRUE(twice);
  EXPECT_FALSE(*twice);
  // Uploaded again, it is new: created again, later in the listing.
  auto back = b.put(grammar_named("doomed", "z"));
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->created);
  EXPECT_GT(back->resource->sequence, put->resource->sequence);
  ASSERT_TRUE(a.find(ResourceKind::grammar, id));
  EXPECT_EQ(a.find(ResourceKind::grammar, id)->sequence, back->resource->sequence);
}

TYPED_TEST(StoreConformance, ListingPagesInCreationOrderOnBothReplicas) {
  auto& a = this->backend.a();
  auto& b = this->backend.b();
  std::vector<std::string> ids;
  for (const char* word : {"p1", "p2", "p3", "p4", "p5"}) {
    auto put = (ids.size() % 2 ? b : a).put(grammar_named(std::string("n") + word, word));
    ASSERT_TRUE(put);
    ids.push_back(put->resource->id);
  }
  ASSERT_TRUE(a.put(grammar_named("np2", "p2")));  // an upload again does not move it
  for (auto* store : {&a, &b}) {
    std::vector<std::string> seen;
    std::int64_t cursor = 0;
    int pages = 0;
    while (true) {
      const auto page = store->list(ResourceKind::grammar, cursor, 2);
      ++pages;
      for (const auto& r : page.items) seen.push_back(r->id);
      if (!page.next) break;
      ASSERT_EQ(page.items.size(), 2u);
      cursor = *page.next;
    }
    EXPECT_EQ(seen, ids);
    EXPECT_EQ(pages, 3);
  }
  EXPECT_TRUE(a.list(ResourceKind::library, 0, 10).items.empty());
  const auto all = b.list(ResourceKind::grammar, 0, 5);
  EXPECT_EQ(all.items.size(), 5u);
  EXPECT_FALSE(all.next);
}

TYPED_TEST(StoreConformance, SequenceResultsAreSharedAndRemovable) {
  auto& a = this->backend.a();
  auto& b = this->backend.b();
  ASSERT_TRUE(a.put_sequence("r1", R"({"id":"r1","n":1})"));
  auto read = b.sequence("r1");
  ASSERT_TRUE(read);
  ASSERT_TRUE(*read);
  EXPECT_EQ(**read, R"({"id":"r1","n":1})");
  ASSERT_TRUE(b.put_sequence("r1", R"({"id":"r1","n":2})"));
  EXPECT_EQ(**a.sequence("r1"), R"({"id":"r1","n":2})");
  auto missing = a.sequence("r2");
  ASSERT_TRUE(missing);
  EXPECT_FALSE(*missing);
  auto removed = b.remove_sequence("r1");
  ASSERT_TRUE(removed);
  EXPECT_TRUE(*removed);
  EXPECT_FALSE(*a.sequence("r1"));
  EXPECT_FALSE(*a.remove_sequence("r1"));
  EXPECT_TRUE(a.check());
}

}  // namespace
}  // namespace mpseq::testing
