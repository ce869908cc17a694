#pragma once
// The shared store: one PostgreSQL database for every replica. The database is the truth for what
// exists and what a name means, asked on every lookup, so an upload, a rename or a delete through
// one replica is seen by all at once. Parsed models are immutable and content-addressed, so each
// replica keeps the ones it has used in memory (api::MemoryResourceStore) and parses a resource
// once; while the database is down, lookups answer from those and writes fail `unavailable`.
#include <atomic>
#include <memory>
#include <string>

#include "api/resource_store.hpp"
#include "engine/core/expected.hpp"
#include "server/store/postgres_pool.hpp"

namespace mpseq::server {

// The schema version this binary writes; a database with a newer one is refused.
constexpr int kPostgresSchemaVersion = 2;

// Applies the migrations the database lacks, in order, in one transaction under an advisory lock
// (replicas starting together take turns); refuses a database whose schema is newer.
Expected<int> migrate_postgres(PostgresPool& pool);

class PostgresStore : public api::ResourceStore {
 public:
  // Connects, migrates, and keeps `pool` for every later statement.
  static Expected<std::unique_ptr<PostgresStore>> open(std::shared_ptr<PostgresPool> pool,
                                                       std::size_t max_sequences);

  Expected<api::PutOutcome> put(api::StoredResource resource) override;
  api::StoredResourcePtr find(api::ResourceKind kind, std::string_view id_or_name) const override;
  api::ResourcePage list(api::ResourceKind kind, std::int64_t after, std::size_t limit) const override;
  Expected<bool> remove(api::ResourceKind kind, std::string_view id) override;
  std::size_t count(api::ResourceKind kind) const override;
  Expected<void> check() const override;
  Expected<void> put_sequence(const std::string& id, const std::string& body) override;
  Expected<std::optional<std::string>> sequence(std::string_view id) const override;
  Expected<bool> remove_sequence(std::string_view id) override;

  PostgresPool& pool() const { return *pool_; }

 private:
  explicit PostgresStore(std::shared_ptr<PostgresPool> pool, std::size_t max_sequences)
      : pool_(std::move(pool)), max_sequences_(max_sequences) {}
  // The model of a row the database named: from memory when this replica has parsed it, else
  // its canonical text is read and parsed once.
  api::StoredResourcePtr resolve(api::ResourceKind kind, const PgRows& rows, int row) const;

  std::shared_ptr<PostgresPool> pool_;
  std::size_t max_sequences_;
  std::atomic<std::size_t> sequence_writes_{0};
  // Parsed models by id: a cache of immutable content, filled as the database names resources.
  mutable api::MemoryResourceStore models_;
};

}  // namespace mpseq::server
