#pragma once
// Everything `mpseq serve` can be told, by flag or by MPSEQ_* environment variable (flags win).
#include <cstddef>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "api/limits.hpp"
#include "engine/core/expected.hpp"

namespace mpseq::server {

struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (printed in the "listening" log line)
  std::string data_dir = "./data";
  // Empty: SQLite in data_dir. postgresql://...: one PostgreSQL database shared by every replica
  // (libpq reads the URI, its PG* environment variables and sslmode as it documents).
  std::string store;
  std::size_t store_pool = 8;        // PostgreSQL connections per replica
  int statement_timeout_ms = 5000;   // PostgreSQL statement and lock timeout
  int job_lease_ms = 10000;          // a shared job's lease; the running replica renews it
  std::vector<std::string> preload;  // directories of grammars and libraries uploaded at start
  std::string web_dir;               // static web UI; default: the source tree's server/web

  // Evaluation pool (CPU work) and cpp-httplib's connection threads (blocking I/O). See
  // server/http/http_server.cpp for why these numbers.
  int threads = 0;            // evaluation threads; 0: the number of cores
  int queue = 0;  // evaluations waiting beyond the running ones; 0: max(limits::kQueuePerThread x threads,
                  // http_threads / 2)
  int http_threads = 64;      // connection threads
  int read_timeout_s = 5;
  int write_timeout_s = 5;
  int keep_alive_timeout_s = 5;
  int keep_alive_max = 1000;  // requests per connection before it is closed
  std::size_t max_body_bytes = api::limits::kMaxBodyBytes;
  int deadline_ms = 30000;    // per evaluation; a request's own deadline_ms is capped to it
  int drain_timeout_s = 30;   // SIGTERM: how long in-flight work may take before it is cancelled
  std::size_t max_sequences = 10000;  // stored sequence results kept (oldest dropped)
  // The text of trajectory arrays kept for the answers that repeat them (api/array_text_cache.hpp);
  // 0 turns it off. 16 MiB holds ~11 000 arrays of 50 samples; the tic-tac-toe moves of
  // bench/load.sh write 872 different ones (1.3 MiB, 99.9 % of lookups hit).
  std::size_t text_cache_mb = 16;
  // Reach, conditioning and trajectory answers kept for the evaluations that ask them again
  // (engine/primitives/adaptation_cache.hpp); 0 turns it off. A conditioned primitive of the
  // tic-tac-toe library is ~13 KiB; bench/load.sh's moves keep ~2 MiB.
  std::size_t adaptation_cache_mb = 64;

  std::string api_token;       // never printed; prefer MPSEQ_API_TOKEN or a file (ps shows flags)
  std::string api_token_file;
  bool auth_reads = false;     // also require the token for GET
  std::vector<std::string> cors_origins;  // allow-list; empty: CORS off
  std::string log_level = "info";
};

bool is_postgres_uri(const std::string& store);
// The URI as printed: user:password@ becomes user:<redacted>@.
std::string redact_password(const std::string& uri);

// Adds the options of `serve` to `command`, bound to `config`.
void add_serve_options(CLI::App& command, ServerConfig& config);
// After parsing: reads the token file, fills defaults (threads, queue, web_dir), checks ranges.
Expected<void> finalize(ServerConfig& config);
// The configuration as printed at start: the token redacted.
nlohmann::json describe(const ServerConfig& config);

}  // namespace mpseq::server
