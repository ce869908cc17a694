#pragma once
// The two store backends as the conformance suite opens them, each as two "replicas": for
// PostgreSQL two stores with pools of their own on one database (what two mpseq processes are);
// for SQLite, which one process owns (an exclusive lock on its directory), the same store twice.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "api/resource_handlers.hpp"
#include "server/store/postgres_store.hpp"
#include "server/store/sqlite_store.hpp"
#include "support/store/postgres_server.hpp"

namespace mpseq::testing {

// One PostgreSQL server for this test process, started on first use.
inline PostgresServer& shared_postgres() {
  static std::string error;
  static std::unique_ptr<PostgresServer> server = PostgresServer::start_new(error);
  if (!server) {
    ADD_FAILURE() << error;
    std::abort();
  }
  return *server;
}

inline std::shared_ptr<server::PostgresPool> postgres_pool(const std::string& uri,
                                                           std::size_t connections = 8) {
  server::PostgresPoolOptions options;
  options.conninfo = uri;
  options.max_connections = connections;
  options.max_backoff = std::chrono::milliseconds(200);
  return std::make_shared<server::PostgresPool>(options);
}

class PostgresBackend {
 public:
  static constexpr bool shared = true;  // b() is another process's view of the same data
  api::ResourceStore& a() { return *a_; }
  api::ResourceStore& b() { return *b_; }

 private:
  std::unique_ptr<api::ResourceStore> open() {
    auto store = server::PostgresStore::open(postgres_pool(shared_postgres().uri(database_)), 1000);
    if (!store) ADD_FAILURE() << store.error().message;
    return store ? std::move(*store) : nullptr;
  }
  std::string database_ = shared_postgres().create_database();
  std::unique_ptr<api::ResourceStore> a_ = open();
  std::unique_ptr<api::ResourceStore> b_ = open();
};

class SqliteBackend {
 public:
  static constexpr bool shared = false;
  SqliteBackend() {
    std::string pattern = (std::filesystem::temp_directory_path() / "mpseq-store-XXXXXX").string();
    dir_ = mkdtemp(pattern.data());
    auto store = server::SqliteStore::open(dir_, 1000);
    if (!store) ADD_FAILURE() << store.error().message;
    if (store) store_ = std::move(*store);
  }
  ~SqliteBackend() {
    store_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  api::ResourceStore& a() { return *store_; }
  api::ResourceStore& b() { return *store_; }

 private:
  std::string dir_;
  std::unique_ptr<server::SqliteStore> store_;
};

// A small grammar whose content (and so id) is told by `word`.
inline api::StoredResource grammar_named(const std::string& name, const std::string& word) {
  api::Request request;
  request.body =
      R"({"name": ")" + name + R"(", "rules": [{"lhs": "S", "rhs": [")" + word + R"("], "p": 1}]})";
  request.content_type = "application/json";
  auto record = api::prepare_resource(api::ResourceKind::grammar, request);
  EXPECT_TRUE(record) << record.error().message;
  return record ? std::move(*record) : api::StoredResource{};
}

}  // namespace mpseq::testing
