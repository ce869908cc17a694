#include "server/serve.hpp"

#include <signal.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "api/schema_validation.hpp"
#include "server/http/http_server.hpp"
#include "server/http/service.hpp"
#include "server/jobs/evaluation_pool.hpp"
#include "server/jobs/job_registry.hpp"
#include "server/jobs/shared_job_runner.hpp"
#include "server/logging.hpp"
#include "server/malloc_tuning.hpp"
#include "server/metrics.hpp"
#include "server/preload.hpp"
#include "server/store/postgres_store.hpp"
#include "server/store/shared_job_queue.hpp"
#include "server/store/sqlite_store.hpp"

namespace mpseq::server {
namespace {

// The configuration completed and checked, logging set up, the embedded schemas sound: nothing,
// or the exit status when the server cannot start.
std::optional<int> start_up(ServerConfig& config) {
  if (auto ok = finalize(config); !ok) {
    std::cerr << "error: " << ok.error().message << '\n';
    return 2;
  }
  set_log_level(config.log_level);
  log_lifecycle("config", {{"config", describe(config)}, {"malloc", malloc_tuning_in_effect()}});
  if (auto ok = api::check_embedded_schemas(); !ok) {
    log_event(spdlog::level::critical, "schemas broken", {{"error", ok.error().message}});
    return 1;
  }
  return std::nullopt;
}

// Signals are taken by one thread with sigwait; every thread created after this inherits the mask.
sigset_t block_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
  return signals;
}

// The store and, with a shared one, what it brings: the database pool and the job queue.
struct OpenedStore {
  std::unique_ptr<api::ResourceStore> store;
  std::shared_ptr<PostgresPool> db_pool;
  std::unique_ptr<SharedJobQueue> job_queue;
};

// The SQLite store under --data-dir; nothing when it cannot open.
std::optional<OpenedStore> open_sqlite(const ServerConfig& config) {
  StoreLoadReport report;
  auto sqlite = SqliteStore::open(config.data_dir, config.max_sequences, &report);
  if (!sqlite) {
    log_event(spdlog::level::critical, "cannot open the store", {{"error", sqlite.error().message}});
    return std::nullopt;
  }
  log_event(spdlog::level::info, "store opened",
            {{"data_dir", config.data_dir},
             {"grammars", report.grammars},
             {"libraries", report.libraries},
             {"sequences", report.sequences},
             {"skipped", report.skipped}});
  OpenedStore opened;
  opened.store = std::move(*sqlite);
  return opened;
}

// The PostgreSQL store of --store. The database may come up after the replicas (compose starts
// them together): it is waited for, /readyz answering 503 meanwhile; a schema newer than this
// binary is not worth waiting for. Nothing when it cannot open or a signal ends the wait
// (`signalled` says which).
std::optional<OpenedStore> open_postgres(const ServerConfig& config, Metrics& metrics,
                                         const sigset_t& signals, bool& signalled) {
  PostgresPoolOptions options;
  options.conninfo = config.store;
  options.max_connections = config.store_pool;
  options.statement_timeout_ms = config.statement_timeout_ms;
  options.observe_query = [&metrics](double seconds) { metrics.observe_store_query(seconds); };
  OpenedStore opened;
  opened.db_pool = std::make_shared<PostgresPool>(options);
  auto backoff = std::chrono::milliseconds(250);
  while (true) {
    auto store = PostgresStore::open(opened.db_pool, config.max_sequences);
    if (store) {
      opened.store = std::move(*store);
      break;
    }
    if (store.error().code != ErrorCode::unavailable) {
      log_event(spdlog::level::critical, "cannot open the store", {{"error", store.error().message}});
      return std::nullopt;
    }
    log_event(spdlog::level::warn, "waiting for the database", {{"error", store.error().message}});
    const timespec wait{backoff.count() / 1000, (backoff.count() % 1000) * 1000000};
    if (sigtimedwait(&signals, nullptr, &wait) > 0) {
      signalled = true;
      return std::nullopt;
    }
    backoff = std::min(backoff * 2, std::chrono::milliseconds(4000));
  }
  log_event(spdlog::level::info, "store opened",
            {{"store", redact_password(config.store)}, {"schema", kPostgresSchemaVersion}});
  opened.job_queue = std::make_unique<SharedJobQueue>(opened.db_pool);
  return opened;
}

// This replica's claims on the shared job queue, and the store's gauges brought up to date for each
// scrape; before the service has its store, which publishes both to the connection threads.
std::unique_ptr<SharedJobRunner> share_jobs(const ServerConfig& config, OpenedStore& opened, Metrics& metrics,
                                            EvaluationPool& pool, Service& service) {
  auto runner = std::make_unique<SharedJobRunner>(
      *opened.job_queue, metrics, std::chrono::milliseconds(config.job_lease_ms),
      [&pool] { return pool.queued() == 0 && pool.running() < pool.threads(); },
      [&service](const ClaimedJob& claimed) { return service.start_claimed(claimed); });
  service.attach_job_runner(runner.get());
  service.on_scrape([&metrics, &db_pool = opened.db_pool, &job_queue = opened.job_queue] {
    const auto stats = db_pool->stats();
    metrics.set_store_pool(stats.open, stats.in_use, stats.max);
    if (auto depth = job_queue->depth()) metrics.shared_jobs().Set(static_cast<double>(*depth));
  });
  return runner;
}

// After SIGTERM or SIGINT: no new writes or claims, the work in flight given --drain-timeout to
// finish, then cancelled with a few seconds' grace.
void drain(const ServerConfig& config, Service& service, SharedJobRunner* runner) {
  service.set_readiness(Readiness::draining);
  if (runner) runner->stop_claiming();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(config.drain_timeout_s);
  while (service.in_flight() > 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (service.in_flight() > 0) {
    log_event(spdlog::level::warn, "drain deadline passed; cancelling", {{"in_flight", service.in_flight()}});
    service.cancel_all();
    const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (service.in_flight() > 0 && std::chrono::steady_clock::now() < grace)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

int serve(ServerConfig config) {
  if (auto failed = start_up(config)) return *failed;
  const sigset_t signals = block_signals();

  Metrics metrics;
  EvaluationPool pool(static_cast<std::size_t>(config.threads), static_cast<std::size_t>(config.queue),
                      [&metrics](std::size_t queued, std::size_t running) {
                        metrics.queue_depth().Set(static_cast<double>(queued));
                        metrics.evaluations_running().Set(static_cast<double>(running));
                      });
  JobRegistry jobs;
  Service service(config, metrics, pool, jobs);
  HttpServer http(service, config);
  auto port = http.bind();
  if (!port) {
    log_event(spdlog::level::critical, "cannot listen", {{"error", port.error().message}});
    return 1;
  }
  log_lifecycle("listening", {{"host", config.host}, {"port", *port}});
  std::thread listener([&http] { http.run(); });
  const auto stop_listening = [&] {
    http.stop();
    listener.join();
  };

  bool signalled = false;
  auto opened =
      config.store.empty() ? open_sqlite(config) : open_postgres(config, metrics, signals, signalled);
  if (!opened) {
    stop_listening();
    return signalled ? 0 : 1;
  }
  std::unique_ptr<SharedJobRunner> runner;
  if (opened->job_queue) runner = share_jobs(config, *opened, metrics, pool, service);
  for (const auto& dir : config.preload) preload(*opened->store, dir);
  service.attach_store(opened->store.get());
  if (runner) runner->start();
  service.set_readiness(Readiness::ready);
  log_lifecycle("ready", {{"port", *port}});

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  log_lifecycle("draining", {{"signal", signal_number == SIGTERM ? "SIGTERM" : "SIGINT"}});
  drain(config, service, runner.get());
  stop_listening();
  pool.shutdown();
  runner.reset();
  if (auto* sqlite = dynamic_cast<SqliteStore*>(opened->store.get())) sqlite->close();
  log_lifecycle("stopped", {});
  return 0;
}

}  // namespace mpseq::server
