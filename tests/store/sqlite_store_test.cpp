// The SQLite store beyond what every store does (resource_store_conformance_test.cpp): what it
// holds outlives the process, one directory has one owner, a directory it cannot use and a damaged
// row are clear errors, and concurrent writers all land.
#include "server/store/sqlite_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "store/store_backends.hpp"
#include "support/server/temp_dir.hpp"

namespace mpseq::testing {
namespace {

using api::ResourceKind;
using server::SqliteStore;
using server::StoreLoadReport;

std::unique_ptr<SqliteStore> open_store(const TempDir& dir, StoreLoadReport* report = nullptr,
                                        std::size_t max_sequences = 1000) {
  auto store = SqliteStore::open(dir.str(), max_sequences, report);
  EXPECT_TRUE(store) << store.error().message;
  return store ? std::move(*store) : nullptr;
}

// Runs one statement on the database file behind the store's back (the store must be closed).
void tamper(const TempDir& dir, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "mpseq.sqlite3").c_str(), &db), SQLITE_OK);
  char* message = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message), SQLITE_OK) << (message ? message : "");
  sqlite3_free(message);
  sqlite3_close(db);
}

TEST(SqliteStore, WhatItHoldsSurvivesAReopen) {
  TempDir dir;
  std::string first_id, second_id, deleted_id;
  {
    auto store = open_store(dir);
    ASSERT_TRUE(store);
    auto first = store->put(grammar_named("g", "x"));
    auto second = store->put(grammar_named("g", "y"));  // "g" now means the second
    auto deleted = store->put(grammar_named("gone", "z"));
    ASSERT_TRUE(first && second && deleted);
    first_id = first->resource->id;
    second_id = second->resource->id;
    deleted_id = deleted->resource->id;
    ASSERT_TRUE(store->put(grammar_named("g", "x")));  // the same content again: "g" means the first
    ASSERT_TRUE(store->remove(ResourceKind::grammar, deleted_id));
    ASSERT_TRUE(store->put_sequence("seq-1", R"({"status": "solved"})"));
    ASSERT_TRUE(store->put_sequence("seq-2", R"({"status": "unsolvable"})"));
    ASSERT_TRUE(store->remove_sequence("seq-2"));
  }
  StoreLoadReport report;
  auto store = open_store(dir, &report);
  ASSERT_TRUE(store);
  EXPECT_EQ(report.grammars, 2u);
  EXPECT_EQ(report.libraries, 0u);
  EXPECT_EQ(report.sequences, 1u);
  EXPECT_TRUE(report.skipped.empty());
  const auto first = store->find(ResourceKind::grammar, first_id);
  ASSERT_TRUE(first);
  ASSERT_TRUE(first->grammar);  // parsed again on load, ready for evaluation
  EXPECT_EQ(first->canonical, grammar_named("g", "x").canonical);
  ASSERT_TRUE(store->find(ResourceKind::grammar, "g"));
  EXPECT_EQ(store->find(ResourceKind::grammar, "g")->id, first_id) << "the upload order is kept";
  EXPECT_FALSE(store->find(ResourceKind::grammar, deleted_id));
  EXPECT_FALSE(store->find(ResourceKind::grammar, "gone"));
  // Creation order and the listing cursor carry on where they were.
  const auto page = store->list(ResourceKind::grammar, 0, 10);
  ASSERT_EQ(page.items.size(), 2u);
  EXPECT_EQ(page.items[0]->id, first_id);
  EXPECT_EQ(page.items[1]->id, second_id);
  auto next = store->put(grammar_named("h", "w"));
  ASSERT_TRUE(next);
  EXPECT_GT(next->resource->sequence, page.items[1]->sequence);
  EXPECT_GT(next->resource->sequence, store->find(ResourceKind::grammar, first_id)->sequence);
  auto kept = store->sequence("seq-1");
  ASSERT_TRUE(kept);
  EXPECT_EQ(*kept, std::optional<std::string>(R"({"status": "solved"})"));
  auto removed = store->sequence("seq-2");
  ASSERT_TRUE(removed);
  EXPECT_FALSE(*removed);
}

TEST(SqliteStore, OneDirectoryHasOneOwnerAtATime) {
  TempDir dir;
  auto owner = open_store(dir);
  ASSERT_TRUE(owner);
  auto second = SqliteStore::open(dir.str(), 1000);
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("in use by another mpseq"), std::string::npos)
      << second.error().message;
  owner.reset();
  EXPECT_TRUE(open_store(dir)) << "the lock goes with its owner";
}

TEST(SqliteStore, ADirectoryItCannotUseIsAClearError) {
  TempDir dir;
  // A file where the directory should be.
  const auto file = dir.write("not-a-dir", "x");
  auto over_file = SqliteStore::open((file / "data").string(), 1000);
  ASSERT_FALSE(over_file);
  EXPECT_NE(over_file.error().message.find("cannot create the data directory"), std::string::npos)
      << over_file.error().message;
  // A lock file it cannot open for writing (a directory in its place: unwritable even for root).
  std::filesystem::create_directories(dir.path() / "data" / "mpseq.lock");
  auto unwritable = SqliteStore::open((dir.path() / "data").string(), 1000);
  ASSERT_FALSE(unwritable);
  EXPECT_NE(unwritable.error().message.find("is not writable"), std::string::npos)
      << unwritable.error().message;
}

TEST(SqliteStore, ADamagedDatabaseFileIsRefusedNotRead) {
  TempDir dir;
  dir.write("mpseq.sqlite3", std::string(8192, '\x5a'));
  auto store = SqliteStore::open(dir.str(), 1000);
  ASSERT_FALSE(store);
  EXPECT_FALSE(store.error().message.empty());
}

TEST(SqliteStore, ARowWhoseContentNoLongerHashesToItsIdIsSkippedAndReported) {
  TempDir dir;
  std::string good_id, bad_id;
  {
    auto store = open_store(dir);
    ASSERT_TRUE(store);
    auto good = store->put(grammar_named("good", "x"));
    auto bad = store->put(grammar_named("bad", "y"));
    ASSERT_TRUE(good && bad);
    good_id = good->resource->id;
    bad_id = bad->resource->id;
  }
  tamper(dir, "UPDATE resources SET canonical = replace(canonical, '\"y\"', '\"q\"') WHERE id = '" + bad_id +
                  "';");
  StoreLoadReport report;
  auto store = open_store(dir, &report);
  ASSERT_TRUE(store);
  EXPECT_EQ(report.grammars, 1u);
  ASSERT_EQ(report.skipped.size(), 1u);
  EXPECT_NE(report.skipped[0].find(bad_id), std::string::npos) << report.skipped[0];
  EXPECT_TRUE(store->find(ResourceKind::grammar, good_id));
  EXPECT_FALSE(store->find(ResourceKind::grammar, bad_id));
  EXPECT_FALSE(store->find(ResourceKind::grammar, "bad"));
}

TEST(SqliteStore, ConcurrentWritersAllLandAndSurviveAReopen) {
  TempDir dir;
  constexpr int kThreads = 8, kEach = 12;
  {
    auto store = open_store(dir);
    ASSERT_TRUE(store);
    std::vector<std::thread> writers;
    std::atomic<int> failures{0};
    for (int t = 0; t < kThreads; ++t)
      writers.emplace_back([&, t] {
        for (int k = 0; k < kEach; ++k) {
          const auto word = "w" + std::to_string(t) + "_" + std::to_string(k);
          if (!store->put(grammar_named("n" + std::to_string(t), word))) ++failures;
          if (!store->put_sequence("s" + word, "{\"word\": \"" + word + "\"}")) ++failures;
          if (!store->sequence("s" + word)) ++failures;
        }
      });
    for (auto& w : writers) w.join();
    EXPECT_EQ(failures.load(), 0);
    EXPECT_EQ(store->count(ResourceKind::grammar), static_cast<std::size_t>(kThreads * kEach));
  }
  StoreLoadReport report;
  auto store = open_store(dir, &report);
  ASSERT_TRUE(store);
  EXPECT_EQ(report.grammars, static_cast<std::size_t>(kThreads * kEach));
  EXPECT_EQ(report.sequences, static_cast<std::size_t>(kThreads * kEach));
  std::set<std::int64_t> orders;
  for (const auto& item : store->list(ResourceKind::grammar, 0, 1000).items) orders.insert(item->sequence);
  EXPECT_EQ(orders.size(), static_cast<std::size_t>(kThreads * kEach)) << "every upload has its own place";
  for (int t = 0; t < kThreads; ++t) {
    const auto last = "w" + std::to_string(t) + "_" + std::to_string(kEach - 1);
    ASSERT_TRUE(store->find(ResourceKind::grammar, "n" + std::to_string(t)));
    EXPECT_EQ(store->find(ResourceKind::grammar, "n" + std::to_string(t))->canonical,
              grammar_named("n" + std::to_string(t), last).canonical)
        << "a name means the newest upload of its writer";
    auto body = store->sequence("s" + last);
    ASSERT_TRUE(body && *body);
    EXPECT_EQ(**body, "{\"word\": \"" + last + "\"}");
  }
}

TEST(SqliteStore, OnlyTheNewestSequenceResultsAreKept) {
  TempDir dir;
  {
    auto store = open_store(dir, nullptr, 10);
    ASSERT_TRUE(store);
    for (int k = 0; k < 128; ++k) ASSERT_TRUE(store->put_sequence("s" + std::to_string(k), "{}"));
  }
  StoreLoadReport report;
  ASSERT_TRUE(open_store(dir, &report));
  EXPECT_EQ(report.sequences, 10u);
}

TEST(SqliteStore, AClosedStoreRefusesWritesWithAnError) {
  TempDir dir;
  auto store = open_store(dir);
  ASSERT_TRUE(store);
  ASSERT_TRUE(store->put(grammar_named("g", "x")));
  store->close();
  store->close();  // idempotent
  auto put = store->put(grammar_named("g", "y"));
  ASSERT_FALSE(put);
  EXPECT_NE(put.error().message.find("closed"), std::string::npos);
  EXPECT_FALSE(store->put_sequence("s", "{}"));
  EXPECT_FALSE(store->sequence("s"));
  EXPECT_FALSE(store->remove(ResourceKind::grammar, "x"));
  EXPECT_TRUE(store->find(ResourceKind::grammar, "g")) << "what was loaded stays readable";
}

}  // namespace
}  // namespace mpseq::testing
