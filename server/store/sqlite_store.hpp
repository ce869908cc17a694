#pragma once
// The embedded store: SQLite in --data-dir (WAL, each upload one transaction), with every resource
// parsed once and kept immutable in memory (api::MemoryResourceStore) for evaluation.
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "api/resource_store.hpp"
#include "engine/core/expected.hpp"

struct sqlite3;

namespace mpseq::server {

struct StoreLoadReport {
  std::size_t grammars = 0;
  std::size_t libraries = 0;
  std::size_t sequences = 0;
  std::vector<std::string> skipped;  // rows that failed their integrity check, with the reason
};

class SqliteStore : public api::ResourceStore {
 public:
  // Opens (creating) <dir>/mpseq.sqlite3, checks the database's integrity, and loads every
  // resource, re-checking that its content still hashes to its id. Holds an exclusive lock on
  // the directory so two servers cannot share one store.
  static Expected<std::unique_ptr<SqliteStore>> open(const std::string& dir, std::size_t max_sequences,
                                                     StoreLoadReport* report = nullptr);
  ~SqliteStore() override;
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  Expected<api::PutOutcome> put(api::StoredResource resource) override;
  api::StoredResourcePtr find(api::ResourceKind kind, std::string_view id_or_name) const override;
  api::ResourcePage list(api::ResourceKind kind, std::int64_t after, std::size_t limit) const override;
  Expected<bool> remove(api::ResourceKind kind, std::string_view id) override;
  Expected<void> put_sequence(const std::string& id, const std::string& body) override;
  Expected<std::optional<std::string>> sequence(std::string_view id) const override;
  Expected<bool> remove_sequence(std::string_view id) override;

  std::size_t count(api::ResourceKind kind) const override { return index_.count(kind); }
  // Checkpoints the WAL and closes the database; later writes fail. Idempotent.
  void close();

 private:
  SqliteStore() = default;
  Expected<void> exec(const char* sql) const;
  Expected<void> load(StoreLoadReport& report);

  sqlite3* db_ = nullptr;
  int lock_fd_ = -1;
  std::size_t max_sequences_ = 10000;
  std::size_t sequence_writes_ = 0;
  mutable std::mutex db_mutex_;  // one connection, used by one thread at a time
  api::MemoryResourceStore index_;
};

}  // namespace mpseq::server
