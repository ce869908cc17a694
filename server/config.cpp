#include "server/config.hpp"

#include "server/limits.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

namespace mpseq::server {

bool is_postgres_uri(const std::string& store) {
  return store.starts_with("postgresql://") || store.starts_with("postgres://");
}

std::string redact_password(const std::string& uri) {
  const auto scheme = uri.find("://");
  if (scheme == std::string::npos) return uri;
  const auto at = uri.find('@', scheme + 3);
  const auto slash = uri.find('/', scheme + 3);
  if (at == std::string::npos || (slash != std::string::npos && slash < at)) return uri;
  const auto colon = uri.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return uri;
  return uri.substr(0, colon + 1) + "<redacted>" + uri.substr(at);
}

void add_serve_options(CLI::App& c, ServerConfig& config) {
  c.add_option("--host", config.host, "address to listen on")->envname("MPSEQ_HOST");
  c.add_option("--port", config.port, "port (0: any free one, printed at start)")
      ->envname("MPSEQ_PORT")->check(CLI::Range(0, 65535));
  c.add_option("--data-dir", config.data_dir, "directory of the SQLite store")->envname("MPSEQ_DATA_DIR");
  c.add_option("--store", config.store, "postgresql://user@host:port/db to share one database (default: SQLite in --data-dir)")
      ->envname("MPSEQ_STORE");
  c.add_option("--store-pool", config.store_pool, "PostgreSQL connections per replica")
      ->envname("MPSEQ_STORE_POOL")->check(CLI::Range(std::size_t{1}, std::size_t{1000}));
  c.add_option("--statement-timeout-ms", config.statement_timeout_ms, "PostgreSQL statement timeout")
      ->envname("MPSEQ_STATEMENT_TIMEOUT_MS")->check(CLI::Range(1, 600000));
  c.add_option("--job-lease-ms", config.job_lease_ms,
               "how long a shared job stays claimed by a replica that stops renewing it")
      ->envname("MPSEQ_JOB_LEASE_MS")->check(CLI::Range(100, 3600000));
  c.add_option("--preload", config.preload, "upload every grammar and library in DIR at start")
      ->envname("MPSEQ_PRELOAD");
  c.add_option("--web-dir", config.web_dir, "static web UI directory")->envname("MPSEQ_WEB_DIR");
  c.add_option("--threads", config.threads, "evaluation threads (default: cores)")
      ->envname("MPSEQ_THREADS")->check(CLI::Range(0, 1024));
  c.add_option("--queue", config.queue,
               "evaluations that may wait (default: the larger of " +
                   std::to_string(limits::kQueuePerThread) + " x threads and half the connection threads)")
      ->envname("MPSEQ_QUEUE")
      ->check(CLI::Range(0, 100000));
  c.add_option("--http-threads", config.http_threads, "connection threads")
      ->envname("MPSEQ_HTTP_THREADS")->check(CLI::Range(1, 4096));
  c.add_option("--read-timeout", config.read_timeout_s, "seconds per socket read")
      ->envname("MPSEQ_READ_TIMEOUT")->check(CLI::Range(1, 3600));
  c.add_option("--write-timeout", config.write_timeout_s, "seconds per socket write")
      ->envname("MPSEQ_WRITE_TIMEOUT")->check(CLI::Range(1, 3600));
  c.add_option("--keep-alive-timeout", config.keep_alive_timeout_s, "idle seconds before a connection closes")
      ->envname("MPSEQ_KEEP_ALIVE_TIMEOUT")->check(CLI::Range(1, 3600));
  c.add_option("--keep-alive-max", config.keep_alive_max, "requests per connection")
      ->envname("MPSEQ_KEEP_ALIVE_MAX")->check(CLI::Range(1, 1000000));
  c.add_option("--max-body", config.max_body_bytes, "largest request body in bytes")
      ->envname("MPSEQ_MAX_BODY")->check(CLI::Range(std::size_t{1}, std::size_t{8u << 20}));
  c.add_option("--deadline-ms", config.deadline_ms, "longest evaluation in milliseconds")
      ->envname("MPSEQ_DEADLINE_MS")->check(CLI::Range(1, 3600000));
  c.add_option("--drain-timeout", config.drain_timeout_s, "seconds in-flight work may take at shutdown")
      ->envname("MPSEQ_DRAIN_TIMEOUT")->check(CLI::Range(0, 3600));
  c.add_option("--max-sequences", config.max_sequences, "stored sequence results kept")
      ->envname("MPSEQ_MAX_SEQUENCES");
  c.add_option("--text-cache-mb", config.text_cache_mb, "MiB of trajectory text kept for answers that repeat it (0: off)")
      ->envname("MPSEQ_TEXT_CACHE_MB")->check(CLI::Range(std::size_t{0}, std::size_t{4096}));
  c.add_option("--adaptation-cache-mb", config.adaptation_cache_mb,
               "MiB of adapted primitives kept for evaluations that ask them again (0: off)")
      ->envname("MPSEQ_ADAPTATION_CACHE_MB")
      ->check(CLI::Range(std::size_t{0}, std::size_t{4096}));
  c.add_option("--api-token", config.api_token, "bearer token for writes (prefer MPSEQ_API_TOKEN)")
      ->envname("MPSEQ_API_TOKEN");
  c.add_option("--api-token-file", config.api_token_file, "file holding the bearer token")
      ->envname("MPSEQ_API_TOKEN_FILE");
  c.add_flag("--auth-reads", config.auth_reads, "require the token for reads too")->envname("MPSEQ_AUTH_READS");
  c.add_option("--cors-origin", config.cors_origins, "allowed CORS origin (repeat); default: CORS off")
      ->envname("MPSEQ_CORS_ORIGIN");
  c.add_option("--log-level", config.log_level, "trace, debug, info, warn, error")
      ->envname("MPSEQ_LOG_LEVEL")->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

Expected<void> finalize(ServerConfig& config) {
  if (!config.api_token_file.empty()) {
    std::ifstream in(config.api_token_file);
    if (!in) return Error::at(config.api_token_file, "cannot read the API token file");
    std::stringstream text;
    text << in.rdbuf();
    std::string token = text.str();
    while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' ')) token.pop_back();
    if (token.empty()) return Error::at(config.api_token_file, "the API token file is empty");
    config.api_token = token;
  }
  for (char ch : config.api_token)
    if (static_cast<unsigned char>(ch) <= 0x20 || ch == 0x7f)
      return Error::invalid("the API token must be printable ASCII without spaces");
  if (config.threads == 0) config.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Every waiting evaluation holds a connection thread, so a queue much shorter than the connection
  // threads turns a burst they could carry into 503s (32 keep-alive clients against 2 + 8 slots did);
  // half of them still sheds load with 503 + Retry-After before every connection thread is stuck.
  if (config.queue == 0)
    config.queue = std::max(limits::kQueuePerThread * config.threads, config.http_threads / 2);
  if (!config.store.empty() && !is_postgres_uri(config.store))
    return Error::at("--store", "the store must be a postgresql:// (or postgres://) URI; leave it out for SQLite");
  if (config.web_dir.empty()) {
#ifdef MPSEQ_WEB_DIR
    config.web_dir = MPSEQ_WEB_DIR;
#endif
  }
  return {};
}

nlohmann::json describe(const ServerConfig& c) {
  return {{"host", c.host},
          {"port", c.port},
          {"data_dir", c.data_dir},
          {"store", redact_password(c.store)},
          {"store_pool", c.store_pool},
          {"statement_timeout_ms", c.statement_timeout_ms},
          {"job_lease_ms", c.job_lease_ms},
          {"preload", c.preload},
          {"web_dir", c.web_dir},
          {"threads", c.threads},
          {"queue", c.queue},
          {"http_threads", c.http_threads},
          {"read_timeout_s", c.read_timeout_s},
          {"write_timeout_s", c.write_timeout_s},
          {"keep_alive_timeout_s", c.keep_alive_timeout_s},
          {"keep_alive_max", c.keep_alive_max},
          {"max_body_bytes", c.max_body_bytes},
          {"deadline_ms", c.deadline_ms},
          {"drain_timeout_s", c.drain_timeout_s},
          {"max_sequences", c.max_sequences},
          {"text_cache_mb", c.text_cache_mb},
          {"adaptation_cache_mb", c.adaptation_cache_mb},
          {"api_token", c.api_token.empty() ? "" : "<redacted>"},
          {"api_token_file", c.api_token_file},
          {"auth_reads", c.auth_reads},
          {"cors_origins", c.cors_origins},
          {"log_level", c.log_level}};
}

}  // namespace mpseq::server
