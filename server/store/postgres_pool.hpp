#pragma once
// A bounded pool of libpq connections to one PostgreSQL database. A connection is opened when one
// is needed and none is idle; one that fails is closed, and while the database cannot be reached
// new attempts wait out a backoff (doubling to a cap), so an outage costs each request a fast
// ErrorCode::unavailable rather than a hang. Every statement runs under a statement timeout.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/core/expected.hpp"

typedef struct pg_conn PGconn;
typedef struct pg_result PGresult;

namespace mpseq::server {

struct PostgresPoolOptions {
  std::string conninfo;  // a postgresql:// URI or key=value string, as libpq reads it
  std::size_t max_connections = 8;
  int statement_timeout_ms = 5000;
  std::chrono::milliseconds acquire_timeout{2000};  // waiting for a busy pool's connection
  std::chrono::milliseconds max_backoff{2000};
  // Called after every statement with its duration, for /metrics.
  std::function<void(double seconds)> observe_query;
};

// One query's rows, owned (PQclear on destruction).
class PgRows {
 public:
  explicit PgRows(PGresult* result) : result_(result) {}
  ~PgRows();
  PgRows(PgRows&& other) noexcept : result_(other.result_) { other.result_ = nullptr; }
  PgRows& operator=(PgRows&&) = delete;
  PgRows(const PgRows&) = delete;
  int size() const;
  bool null(int row, int column) const;
  std::string text(int row, int column) const;
  std::int64_t integer(int row, int column) const;
  double real(int row, int column) const;
  bool boolean(int row, int column) const { return text(row, column) == "t"; }
  // Rows a command changed (UPDATE, DELETE, INSERT without RETURNING).
  std::int64_t affected() const;

 private:
  PGresult* result_;
};

struct PoolStats {
  std::size_t open = 0;
  std::size_t in_use = 0;
  std::size_t max = 0;
  bool reachable = true;  // as of the last attempt
};

class PostgresPool {
  // A connection and the statements prepared on it (by their text): each statement is parsed and
  // planned once per connection rather than once per call.
  struct Connection {
    PGconn* pg = nullptr;
    std::unordered_map<std::string, std::string> prepared;
  };

 public:
  explicit PostgresPool(PostgresPoolOptions options);
  ~PostgresPool();
  PostgresPool(const PostgresPool&) = delete;
  PostgresPool& operator=(const PostgresPool&) = delete;

  // A connection held for a sequence of statements (a transaction); back to the pool on destruction,
  // or closed when a statement found it broken.
  class Lease {
   public:
    Lease(PostgresPool& pool, Connection* connection) : pool_(&pool), connection_(connection) {}
    Lease(Lease&& other) noexcept
        : pool_(other.pool_), connection_(other.connection_), broken_(other.broken_) {
      other.connection_ = nullptr;
    }
    Lease& operator=(Lease&&) = delete;
    Lease(const Lease&) = delete;
    ~Lease();
    // Runs one statement with text parameters (nullopt: SQL NULL). A failure is `unavailable`
    // when the connection or the server is the cause, `internal` otherwise.
    Expected<PgRows> run(const char* sql, const std::vector<std::optional<std::string>>& params = {});

   private:
    PostgresPool* pool_;
    Connection* connection_;
    bool broken_ = false;
  };

  Expected<Lease> acquire();
  // One statement on a connection of its own (autocommit).
  Expected<PgRows> run(const char* sql, const std::vector<std::optional<std::string>>& params = {});
  PoolStats stats() const;

 private:
  Expected<Connection*> connect();
  void release(Connection* connection, bool broken);

  PostgresPoolOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable returned_;
  std::vector<Connection*> idle_;
  std::size_t open_ = 0;
  std::size_t in_use_ = 0;
  // Reconnect backoff: no attempt before retry_at_ once an attempt failed.
  std::chrono::steady_clock::time_point retry_at_{};
  std::chrono::milliseconds backoff_{0};
  std::string last_error_;
};

}  // namespace mpseq::server
