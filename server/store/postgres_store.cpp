#include "server/store/postgres_store.hpp"

#include <limits>

#include "api/resource_handlers.hpp"

namespace mpseq::server {
namespace {

// Migration N takes a database at version N-1 to version N. Append only: a released migration
// never changes, so every replica agrees on what a version means.
constexpr const char* kMigrations[] = {
    // 1: resources, name aliases (the newest upload of a name), finished results.
    R"sql(
CREATE SEQUENCE resource_order;
CREATE TABLE resources (
  kind text NOT NULL,
  id text NOT NULL,
  name text NOT NULL,
  canonical text NOT NULL,
  sequence bigint NOT NULL,
  uploaded bigint NOT NULL,
  created text NOT NULL,
  PRIMARY KEY (kind, id)
);
CREATE INDEX resources_by_name ON resources (kind, name, uploaded DESC);
CREATE INDEX resources_by_sequence ON resources (kind, sequence);
CREATE TABLE results (id text PRIMARY KEY, body text NOT NULL, created timestamptz NOT NULL DEFAULT now());
CREATE INDEX results_by_time ON results (created);
)sql",
    // 2: asynchronous jobs, claimed by one replica at a time under a lease.
    R"sql(
CREATE TABLE jobs (
  id text PRIMARY KEY,
  kind text NOT NULL,
  request text NOT NULL,
  state text NOT NULL DEFAULT 'queued' CHECK (state IN ('queued', 'running')),
  owner text,
  lease_until timestamptz,
  claims integer NOT NULL DEFAULT 0,
  progress bigint NOT NULL DEFAULT 0,
  best_score double precision,
  cancel boolean NOT NULL DEFAULT false,
  created timestamptz NOT NULL DEFAULT clock_timestamp()
);
CREATE INDEX jobs_claimable ON jobs (state, lease_until, created);
)sql",
};
static_assert(std::size(kMigrations) == kPostgresSchemaVersion);

// Any fixed key: every mpseq replica takes the same lock, nothing else uses it.
constexpr const char* kMigrationLock = "SELECT pg_advisory_xact_lock(7242019190001)";

std::string text_of(std::int64_t n) {
  return std::to_string(n);
}

}  // namespace

Expected<int> migrate_postgres(PostgresPool& pool) {
  auto lease = pool.acquire();
  if (!lease) return lease.take_error();
  auto rollback = [&](Error e) -> Expected<int> {
    (void)lease->run("ROLLBACK");
    return e;
  };
  if (auto ok = lease->run("BEGIN"); !ok) return ok.take_error();
  if (auto ok = lease->run(kMigrationLock); !ok) return rollback(ok.take_error());
  if (auto ok = lease->run("CREATE TABLE IF NOT EXISTS mpseq_schema (version integer PRIMARY KEY)"); !ok)
    return rollback(ok.take_error());
  auto current = lease->run("SELECT coalesce(max(version), 0) FROM mpseq_schema");
  if (!current) return rollback(current.take_error());
  const auto version = static_cast<int>(current->integer(0, 0));
  if (version > kPostgresSchemaVersion)
    return rollback(Error{ErrorCode::internal,
                          "the database's schema is version " + std::to_string(version) +
                              ", newer than the " + std::to_string(kPostgresSchemaVersion) +
                              " this mpseq knows: run a newer mpseq (or another database)",
                          {}});
  for (int next = version + 1; next <= kPostgresSchemaVersion; ++next) {
    if (auto ok = lease->run(kMigrations[next - 1]); !ok) return rollback(ok.take_error());
    if (auto ok = lease->run("INSERT INTO mpseq_schema (version) VALUES ($1)", {std::to_string(next)}); !ok)
      return rollback(ok.take_error());
  }
  if (auto ok = lease->run("COMMIT"); !ok) return ok.take_error();
  return kPostgresSchemaVersion;
}

Expected<std::unique_ptr<PostgresStore>> PostgresStore::open(std::shared_ptr<PostgresPool> pool,
                                                             std::size_t max_sequences) {
  if (auto migrated = migrate_postgres(*pool); !migrated) return migrated.take_error();
  return std::unique_ptr<PostgresStore>(new PostgresStore(std::move(pool), max_sequences));
}

// Rows of (id, name, sequence, uploaded, created).
api::StoredResourcePtr PostgresStore::resolve(api::ResourceKind kind, const PgRows& rows, int row) const {
  const auto id = rows.text(row, 0);
  const auto uploaded = rows.integer(row, 3);
  if (auto cached = models_.find_id(kind, id)) {
    if (cached->sequence == rows.integer(row, 2)) {
      models_.touch(kind, id, uploaded);
      return cached;
    }
    (void)models_.remove(kind, id);  // deleted and uploaded again since: a new sequence and time
  }
  auto canonical =
      pool_->run("SELECT canonical FROM resources WHERE kind = $1 AND id = $2", {api::to_string(kind), id});
  if (!canonical || canonical->size() == 0) return nullptr;  // deleted meanwhile, or the database went away
  auto record = api::load_resource(kind, id, canonical->text(0, 0));
  if (!record) return nullptr;  // does not hash to its id: never served
  record->sequence = rows.integer(row, 2);
  record->created = rows.text(row, 4);
  models_.insert_loaded(std::move(*record), uploaded);
  return models_.find_id(kind, id);
}

Expected<api::PutOutcome> PostgresStore::put(api::StoredResource resource) {
  resource.created = api::MemoryResourceStore::now_rfc3339();
  // One statement: concurrent identical uploads from any replica meet at the primary key, one
  // inserts, the others make it the newest upload of its name.
  auto row = pool_->run(
      "WITH next AS (SELECT nextval('resource_order') AS n) "
      "INSERT INTO resources (kind, id, name, canonical, sequence, uploaded, created) "
      "SELECT $1, $2, $3, $4, n, n, $5 FROM next "
      "ON CONFLICT (kind, id) DO UPDATE SET uploaded = EXCLUDED.uploaded "
      "RETURNING sequence, uploaded, created, (xmax = 0)",
      {api::to_string(resource.kind), resource.id, resource.name, resource.canonical, resource.created});
  if (!row) return row.take_error();
  const bool created = row->boolean(0, 3);
  const auto uploaded = row->integer(0, 1);
  const auto kind = resource.kind;
  const auto id = resource.id;
  if (!models_.find_id(kind, id)) {
    resource.sequence = row->integer(0, 0);
    resource.created = row->text(0, 2);
    models_.insert_loaded(std::move(resource), uploaded);
  } else {
    models_.touch(kind, id, uploaded);
  }
  return api::PutOutcome{models_.find_id(kind, id), created};
}

api::StoredResourcePtr PostgresStore::find(api::ResourceKind kind, std::string_view id_or_name) const {
  if (id_or_name.empty()) return nullptr;
  const std::string key(id_or_name);
  auto rows = pool_->run(
      "SELECT id, name, sequence, uploaded, created FROM resources WHERE kind = $1 AND (id = $2 OR name = "
      "$2) "
      "ORDER BY (id = $2) DESC, uploaded DESC LIMIT 1",
      {api::to_string(kind), key});
  if (!rows) return models_.find(kind, id_or_name);  // the database is away: what this replica knows
  if (rows->size() == 0) {
    (void)models_.remove(kind, id_or_name);  // deleted through another replica
    return nullptr;
  }
  return resolve(kind, *rows, 0);
}

api::ResourcePage PostgresStore::list(api::ResourceKind kind, std::int64_t after, std::size_t limit) const {
  const auto bounded = std::min<std::size_t>(limit, std::numeric_limits<std::int32_t>::max() - 1);
  auto rows = pool_->run(
      "SELECT id, name, sequence, uploaded, created FROM resources WHERE kind = $1 AND sequence > $2 "
      "ORDER BY sequence LIMIT $3",
      {api::to_string(kind), text_of(after), text_of(static_cast<std::int64_t>(bounded) + 1)});
  if (!rows) return models_.list(kind, after, limit);
  api::ResourcePage page;
  for (int i = 0; i < rows->size(); ++i) {
    if (page.items.size() == bounded) {
      page.next = page.items.back()->sequence;
      break;
    }
    if (auto r = resolve(kind, *rows, i)) page.items.push_back(std::move(r));
  }
  return page;
}

Expected<bool> PostgresStore::remove(api::ResourceKind kind, std::string_view id) {
  auto done = pool_->run("DELETE FROM resources WHERE kind = $1 AND id = $2",
                         {api::to_string(kind), std::string(id)});
  if (!done) return done.take_error();
  (void)models_.remove(kind, id);
  return done->affected() > 0;
}

std::size_t PostgresStore::count(api::ResourceKind kind) const {
  auto rows = pool_->run("SELECT count(*) FROM resources WHERE kind = $1", {api::to_string(kind)});
  return rows ? static_cast<std::size_t>(rows->integer(0, 0)) : models_.count(kind);
}

Expected<void> PostgresStore::check() const {
  if (auto ok = pool_->run("SELECT 1"); !ok) return ok.take_error();
  return {};
}

Expected<void> PostgresStore::put_sequence(const std::string& id, const std::string& body) {
  auto done = pool_->run(
      "INSERT INTO results (id, body) VALUES ($1, $2) ON CONFLICT (id) DO UPDATE SET body = EXCLUDED.body, "
      "created = now()",
      {id, body});
  if (!done) return done.take_error();
  // Keep the newest max_sequences_ results; pruning now and then keeps writes cheap.
  if (++sequence_writes_ % 64 == 0)
    (void)pool_->run(
        "DELETE FROM results WHERE id IN (SELECT id FROM results ORDER BY created DESC OFFSET $1)",
        {text_of(static_cast<std::int64_t>(max_sequences_))});
  return {};
}

Expected<std::optional<std::string>> PostgresStore::sequence(std::string_view id) const {
  auto rows = pool_->run("SELECT body FROM results WHERE id = $1", {std::string(id)});
  if (!rows) return rows.take_error();
  if (rows->size() == 0) return std::optional<std::string>();
  return std::optional<std::string>(rows->text(0, 0));
}

Expected<bool> PostgresStore::remove_sequence(std::string_view id) {
  auto done = pool_->run("DELETE FROM results WHERE id = $1", {std::string(id)});
  if (!done) return done.take_error();
  return done->affected() > 0;
}

}  // namespace mpseq::server
