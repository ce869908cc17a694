#include "server/store/postgres_pool.hpp"

#include <libpq-fe.h>

#include <algorithm>
#include <cstdlib>

namespace mpseq::server {
namespace {

using Clock = std::chrono::steady_clock;

Error unavailable(const std::string& why) {
  return Error{ErrorCode::unavailable, "the database is unavailable: " + why, {}};
}

std::string trimmed(const char* message) {
  std::string text = message ? message : "";
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// SQLSTATE classes that mean "the server, not the statement": connection exceptions (08),
// insufficient resources (53), operator intervention such as a shutdown (57), system errors (58),
// and a statement timeout or lock timeout (57014 is in 57; 55P03 lock_not_available).
bool server_side(const char* sqlstate) {
  if (!sqlstate) return true;
  const std::string s = sqlstate;
  return s.starts_with("08") || s.starts_with("53") || s.starts_with("57") || s.starts_with("58") ||
         s == "55P03";
}

}  // namespace

PgRows::~PgRows() {
  PQclear(result_);
}
int PgRows::size() const {
  return PQntuples(result_);
}
bool PgRows::null(int row, int column) const {
  return PQgetisnull(result_, row, column) != 0;
}
std::string PgRows::text(int row, int column) const {
  return std::string(PQgetvalue(result_, row, column),
                     static_cast<std::size_t>(PQgetlength(result_, row, column)));
}
std::int64_t PgRows::integer(int row, int column) const {
  return std::strtoll(PQgetvalue(result_, row, column), nullptr, 10);
}
double PgRows::real(int row, int column) const {
  return std::strtod(PQgetvalue(result_, row, column), nullptr);
}
std::int64_t PgRows::affected() const {
  return std::strtoll(PQcmdTuples(result_), nullptr, 10);
}

PostgresPool::PostgresPool(PostgresPoolOptions options) : options_(std::move(options)) {
  options_.max_connections = std::max<std::size_t>(1, options_.max_connections);
}

PostgresPool::~PostgresPool() {
  std::lock_guard lock(mutex_);
  for (auto* c : idle_) {
    PQfinish(c->pg);
    delete c;
  }
}

Expected<PostgresPool::Connection*> PostgresPool::connect() {
  // connect_timeout first: the conninfo's own setting, if any, comes later and wins.
  const char* keys[] = {"connect_timeout", "application_name", "dbname", nullptr};
  const char* values[] = {"3", "mpseq", options_.conninfo.c_str(), nullptr};
  PGconn* c = PQconnectdbParams(keys, values, 1);
  if (!c || PQstatus(c) != CONNECTION_OK) {
    auto e = unavailable(trimmed(c ? PQerrorMessage(c) : "out of memory"));
    PQfinish(c);
    return e;
  }
  const std::string setup = "SET statement_timeout = " + std::to_string(options_.statement_timeout_ms) +
                            "; SET lock_timeout = " + std::to_string(options_.statement_timeout_ms) +
                            "; SET client_min_messages = warning;";
  PGresult* r = PQexec(c, setup.c_str());
  const bool ok = PQresultStatus(r) == PGRES_COMMAND_OK;
  PQclear(r);
  if (!ok) {
    auto e = unavailable(trimmed(PQerrorMessage(c)));
    PQfinish(c);
    return e;
  }
  return new Connection{c, {}};
}

Expected<PostgresPool::Lease> PostgresPool::acquire() {
  std::unique_lock lock(mutex_);
  const auto give_up = Clock::now() + options_.acquire_timeout;
  while (idle_.empty() && open_ >= options_.max_connections)
    if (returned_.wait_until(lock, give_up) == std::cv_status::timeout && idle_.empty() &&
        open_ >= options_.max_connections)
      return unavailable("all " + std::to_string(options_.max_connections) + " connections are busy");
  if (!idle_.empty()) {
    Connection* c = idle_.back();
    idle_.pop_back();
    ++in_use_;
    return Lease(*this, c);
  }
  if (Clock::now() < retry_at_) return unavailable(last_error_);
  ++open_;  // the slot is taken while connecting, outside the lock
  lock.unlock();
  auto c = connect();
  lock.lock();
  if (!c) {
    --open_;
    backoff_ = std::min(options_.max_backoff, std::max(std::chrono::milliseconds(100), backoff_ * 2));
    retry_at_ = Clock::now() + backoff_;
    last_error_ = c.error().message.substr(c.error().message.find(": ") + 2);
    returned_.notify_one();
    return c.take_error();
  }
  backoff_ = std::chrono::milliseconds(0);
  retry_at_ = {};
  ++in_use_;
  return Lease(*this, *c);
}

void PostgresPool::release(Connection* connection, bool broken) {
  std::lock_guard lock(mutex_);
  --in_use_;
  if (broken || PQstatus(connection->pg) != CONNECTION_OK ||
      PQtransactionStatus(connection->pg) != PQTRANS_IDLE) {
    PQfinish(connection->pg);
    delete connection;
    --open_;
  } else {
    idle_.push_back(connection);
  }
  returned_.notify_one();
}

PostgresPool::Lease::~Lease() {
  if (connection_) pool_->release(connection_, broken_);
}

Expected<PgRows> PostgresPool::Lease::run(const char* sql,
                                          const std::vector<std::optional<std::string>>& params) {
  PGconn* pg = connection_->pg;
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const auto& p : params) values.push_back(p ? p->c_str() : nullptr);
  const auto start = Clock::now();
  PGresult* result = nullptr;
  if (values.empty()) {
    result = PQexec(pg, sql);  // the simple protocol: it takes several statements (a migration) at once
  } else {
    auto [it, added] = connection_->prepared.try_emplace(sql, "");
    if (added) {
      it->second = "mpseq_" + std::to_string(connection_->prepared.size());
      PGresult* prepared = PQprepare(pg, it->second.c_str(), sql, static_cast<int>(values.size()), nullptr);
      if (PQresultStatus(prepared) != PGRES_COMMAND_OK) {
        connection_->prepared.erase(it);
        result = prepared;  // reported below like any failed statement
      } else {
        PQclear(prepared);
      }
    }
    if (!result)
      result = PQexecPrepared(pg, it->second.c_str(), static_cast<int>(values.size()), values.data(), nullptr,
                              nullptr, 0);
  }
  if (pool_->options_.observe_query)
    pool_->options_.observe_query(std::chrono::duration<double>(Clock::now() - start).count());
  PgRows rows(result);
  const auto status = PQresultStatus(result);
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return rows;
  const char* sqlstate = result ? PQresultErrorField(result, PG_DIAG_SQLSTATE) : nullptr;
  const std::string message = trimmed(PQerrorMessage(pg));
  if (PQstatus(pg) != CONNECTION_OK || server_side(sqlstate)) {
    broken_ = PQstatus(pg) != CONNECTION_OK;
    if (!broken_) PQclear(PQexec(pg, "ROLLBACK"));  // leaves the connection reusable
    return unavailable(message);
  }
  return Error{ErrorCode::internal, "database: " + message, {}};
}

Expected<PgRows> PostgresPool::run(const char* sql, const std::vector<std::optional<std::string>>& params) {
  auto lease = acquire();
  if (!lease) return lease.take_error();
  return lease->run(sql, params);
}

PoolStats PostgresPool::stats() const {
  std::lock_guard lock(mutex_);
  return PoolStats{open_, in_use_, options_.max_connections, backoff_.count() == 0};
}

}  // namespace mpseq::server
