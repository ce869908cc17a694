#pragma once
// A real PostgreSQL server of Debian's packages for one test process: its own data directory
// (copied from a template that initdb makes once per machine, since initdb takes seconds), a Unix
// socket in that directory (so parallel tests never share a port), run as an unprivileged user
// when the tests run as root (PostgreSQL refuses root), stopped and removed on destruction.
#include <sys/types.h>

#include <memory>
#include <string>

namespace mpseq::testing {

class PostgresServer {
 public:
  // Starts a new server; nullptr with `error` set when PostgreSQL is not installed or fails.
  static std::unique_ptr<PostgresServer> start_new(std::string& error);
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // libpq URI of `database` (created by create_database, or "postgres").
  std::string uri(const std::string& database) const;
  // A new empty database with a fresh name; its name.
  std::string create_database();
  // Fast shutdown (SIGINT) and a new start on the same data: an outage and its end.
  bool stop();
  bool start();
  bool running() const { return pid_ > 0; }
  // psql's output of `sql` run in `database` (tuples only, unaligned), for checks from outside.
  std::string query(const std::string& database, const std::string& sql) const;
  std::string log() const;

 private:
  PostgresServer() = default;
  std::string dir_;  // data in dir_/data, socket in dir_, log in dir_/log
  std::string bin_;
  pid_t pid_ = -1;
  int databases_ = 0;
};

}  // namespace mpseq::testing
