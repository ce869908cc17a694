#include "server/store/sqlite_store.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "api/resource_handlers.hpp"

namespace mpseq::server {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS resources (
  kind TEXT NOT NULL,
  id TEXT NOT NULL,
  name TEXT NOT NULL,
  canonical TEXT NOT NULL,
  sequence INTEGER NOT NULL,
  uploaded INTEGER NOT NULL,
  created TEXT NOT NULL,
  PRIMARY KEY (kind, id)
);
CREATE TABLE IF NOT EXISTS sequences (id TEXT PRIMARY KEY, body TEXT NOT NULL, created INTEGER NOT NULL);
CREATE INDEX IF NOT EXISTS sequences_by_time ON sequences (created);
INSERT OR IGNORE INTO meta (key, value) VALUES ('schema_version', '1');
)sql";

// A prepared statement that finalizes itself.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  explicit operator bool() const { return stmt_ != nullptr; }
  sqlite3_stmt* get() const { return stmt_; }
  void bind(int i, std::string_view text) {
    sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  }
  void bind(int i, std::int64_t value) { sqlite3_bind_int64(stmt_, i, value); }
  int step() { return sqlite3_step(stmt_); }
  std::string text(int column) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
  }
  std::int64_t integer(int column) const { return sqlite3_column_int64(stmt_, column); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

Error db_error(sqlite3* db, const std::string& what) {
  return Error{ErrorCode::internal, what + ": " + (db ? sqlite3_errmsg(db) : "no database"), {}};
}

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

api::ResourceKind kind_of(const std::string& text) {
  return text == "library" ? api::ResourceKind::library : api::ResourceKind::grammar;
}

}  // namespace

Expected<std::unique_ptr<SqliteStore>> SqliteStore::open(const std::string& dir, std::size_t max_sequences,
                                                         StoreLoadReport* report) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{ErrorCode::internal, "cannot create the data directory " + dir + ": " + ec.message(), {}};
  std::unique_ptr<SqliteStore> store(new SqliteStore());
  store->max_sequences_ = max_sequences;
  const auto lock_path = (std::filesystem::path(dir) / "mpseq.lock").string();
  store->lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  // The cause named: a read-only or unwritable directory is not the same fix as a second server.
  if (store->lock_fd_ < 0)
    return Error{ErrorCode::internal,
                 "the data directory " + dir + " is not writable: cannot open " + lock_path + ": " +
                     std::strerror(errno),
                 {}};
  if (flock(store->lock_fd_, LOCK_EX | LOCK_NB) != 0)
    return Error{ErrorCode::internal, "the data directory " + dir + " is in use by another mpseq", {}};
  const auto path = (std::filesystem::path(dir) / "mpseq.sqlite3").string();
  if (sqlite3_open_v2(path.c_str(), &store->db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
    return db_error(store->db_, "cannot open " + path);
  sqlite3_busy_timeout(store->db_, 5000);
  // WAL: readers never block the writer; synchronous=FULL: an acknowledged upload survives a power cut.
  for (const char* pragma : {"PRAGMA journal_mode=WAL;", "PRAGMA synchronous=FULL;", "PRAGMA foreign_keys=ON;"})
    if (auto ok = store->exec(pragma); !ok) return ok.error();
  {
    Statement check(store->db_, "PRAGMA quick_check;");
    if (!check || check.step() != SQLITE_ROW) return db_error(store->db_, "integrity check of " + path + " failed");
    if (const auto verdict = check.text(0); verdict != "ok")
      return Error{ErrorCode::internal, "the store " + path + " is damaged (" + verdict + "); restore it from a backup", {}};
  }
  if (auto ok = store->exec(kSchema); !ok) return ok.error();
  StoreLoadReport local;
  if (auto ok = store->load(report ? *report : local); !ok) return ok.error();
  return store;
}

SqliteStore::~SqliteStore() {
  close();
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void SqliteStore::close() {
  std::lock_guard lock(db_mutex_);
  if (!db_) return;
  sqlite3_exec(db_, "PRAGMA wal_checkpoint(TRUNCATE);", nullptr, nullptr, nullptr);
  sqlite3_close_v2(db_);
  db_ = nullptr;
}

Expected<void> SqliteStore::exec(const char* sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    Error e{ErrorCode::internal, std::string("store: ") + (message ? message : "failed"), {}};
    sqlite3_free(message);
    return e;
  }
  return {};
}

Expected<void> SqliteStore::load(StoreLoadReport& report) {
  Statement rows(db_, "SELECT kind, id, name, canonical, sequence, uploaded, created FROM resources ORDER BY sequence;");
  if (!rows) return db_error(db_, "cannot read resources");
  int rc;
  while ((rc = rows.step()) == SQLITE_ROW) {
    const auto kind = kind_of(rows.text(0));
    const auto id = rows.text(1);
    auto record = api::load_resource(kind, id, rows.text(3));
    if (!record) {
      report.skipped.push_back(std::string(api::to_string(kind)) + " " + id + ": " + record.error().message);
      continue;
    }
    record->sequence = rows.integer(4);
    record->created = rows.text(6);
    index_.insert_loaded(std::move(*record), rows.integer(5));
    (kind == api::ResourceKind::grammar ? report.grammars : report.libraries)++;
  }
  if (rc != SQLITE_DONE) return db_error(db_, "cannot read resources");
  Statement count(db_, "SELECT count(*) FROM sequences;");
  if (count && count.step() == SQLITE_ROW) report.sequences = static_cast<std::size_t>(count.integer(0));
  return {};
}

Expected<api::PutOutcome> SqliteStore::put(api::StoredResource resource) {
  std::lock_guard lock(db_mutex_);
  if (!db_) return Error{ErrorCode::internal, "the store is closed", {}};
  const std::int64_t order = index_.next_sequence();
  if (auto existing = index_.find_id(resource.kind, resource.id)) {
    // The same content again: no new row, but it becomes the newest upload of its name.
    Statement touch(db_, "UPDATE resources SET uploaded = ? WHERE kind = ? AND id = ?;");
    touch.bind(1, order);
    touch.bind(2, api::to_string(resource.kind));
    touch.bind(3, resource.id);
    if (touch.step() != SQLITE_DONE) return db_error(db_, "cannot update the upload order");
    index_.touch(resource.kind, resource.id, order);
    return api::PutOutcome{existing, false};
  }
  resource.sequence = order;
  resource.created = api::MemoryResourceStore::now_rfc3339();
  if (auto ok = exec("BEGIN IMMEDIATE;"); !ok) return ok.error();
  Statement insert(db_,
                   "INSERT INTO resources (kind, id, name, canonical, sequence, uploaded, created) "
                   "VALUES (?, ?, ?, ?, ?, ?, ?);");
  insert.bind(1, api::to_string(resource.kind));
  insert.bind(2, resource.id);
  insert.bind(3, resource.name);
  insert.bind(4, resource.canonical);
  insert.bind(5, order);
  insert.bind(6, order);
  insert.bind(7, resource.created);
  if (insert.step() != SQLITE_DONE) {
    auto e = db_error(db_, "cannot store the " + std::string(api::to_string(resource.kind)));
    (void)exec("ROLLBACK;");
    return e;
  }
  if (auto ok = exec("COMMIT;"); !ok) {
    (void)exec("ROLLBACK;");
    return ok.error();
  }
  const auto kind = resource.kind;
  const auto id = resource.id;
  index_.insert_loaded(std::move(resource), order);
  return api::PutOutcome{index_.find_id(kind, id), true};
}

api::StoredResourcePtr SqliteStore::find(api::ResourceKind kind, std::string_view id_or_name) const {
  return index_.find(kind, id_or_name);
}

api::ResourcePage SqliteStore::list(api::ResourceKind kind, std::int64_t after, std::size_t limit) const {
  return index_.list(kind, after, limit);
}

Expected<bool> SqliteStore::remove(api::ResourceKind kind, std::string_view id) {
  std::lock_guard lock(db_mutex_);
  if (!db_) return Error{ErrorCode::internal, "the store is closed", {}};
  Statement del(db_, "DELETE FROM resources WHERE kind = ? AND id = ?;");
  del.bind(1, api::to_string(kind));
  del.bind(2, id);
  if (del.step() != SQLITE_DONE) return db_error(db_, "cannot delete");
  return index_.remove(kind, id);
}

Expected<void> SqliteStore::put_sequence(const std::string& id, const std::string& body) {
  std::lock_guard lock(db_mutex_);
  if (!db_) return Error{ErrorCode::internal, "the store is closed", {}};
  Statement insert(db_, "INSERT OR REPLACE INTO sequences (id, body, created) VALUES (?, ?, ?);");
  insert.bind(1, id);
  insert.bind(2, body);
  insert.bind(3, now_ms());
  if (insert.step() != SQLITE_DONE) return db_error(db_, "cannot store the sequence");
  // Keep the newest max_sequences_ results; pruning now and then keeps writes cheap.
  if (++sequence_writes_ % 64 == 0) {
    Statement prune(db_,
                    "DELETE FROM sequences WHERE id IN (SELECT id FROM sequences ORDER BY created DESC "
                    "LIMIT -1 OFFSET ?);");
    prune.bind(1, static_cast<std::int64_t>(max_sequences_));
    prune.step();
  }
  return {};
}

Expected<std::optional<std::string>> SqliteStore::sequence(std::string_view id) const {
  std::lock_guard lock(db_mutex_);
  if (!db_) return Error{ErrorCode::internal, "the store is closed", {}};
  Statement select(db_, "SELECT body FROM sequences WHERE id = ?;");
  select.bind(1, id);
  const int rc = select.step();
  if (rc == SQLITE_DONE) return std::optional<std::string>();
  if (rc != SQLITE_ROW) return db_error(db_, "cannot read the sequence");
  return std::optional<std::string>(select.text(0));
}

Expected<bool> SqliteStore::remove_sequence(std::string_view id) {
  std::lock_guard lock(db_mutex_);
  if (!db_) return Error{ErrorCode::internal, "the store is closed", {}};
  Statement del(db_, "DELETE FROM sequences WHERE id = ?;");
  del.bind(1, id);
  if (del.step() != SQLITE_DONE) return db_error(db_, "cannot delete the sequence");
  return sqlite3_changes(db_) > 0;
}

}  // namespace mpseq::server
