#include "server/serve.hpp"

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "api/resource_handlers.hpp"
#include "api/schema_validation.hpp"
#include "server/http/http_server.hpp"
#include "server/http/service.hpp"
#include "server/jobs/evaluation_pool.hpp"
#include "server/jobs/job_registry.hpp"
#include "server/logging.hpp"
#include "server/malloc_tuning.hpp"
#include "server/metrics.hpp"
#include "server/jobs/shared_job_runner.hpp"
#include "server/store/postgres_store.hpp"
#include "server/store/shared_job_queue.hpp"
#include "server/store/sqlite_store.hpp"

namespace mpseq::server {
namespace {

using nlohmann::json;

std::optional<api::ResourceKind> preload_kind(const std::filesystem::path& file) {
  const auto name = file.filename().string();
  const auto ext = file.extension().string();
  if (ext == ".txt" || ext == ".grammar") return api::ResourceKind::grammar;
  if (ext == ".json" && name.starts_with("grammar")) return api::ResourceKind::grammar;
  if (ext == ".json" && name.starts_with("library")) return api::ResourceKind::library;
  return std::nullopt;
}

// Uploads every grammar (*.txt, *.grammar, grammar*.json) and library (library*.json) of `dir`.
void preload(api::ResourceStore& store, const std::string& dir) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_regular_file()) files.push_back(entry.path());
  if (ec) {
    log_event(spdlog::level::err, "preload directory unreadable", {{"dir", dir}, {"error", ec.message()}});
    return;
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    const auto kind = preload_kind(file);
    if (!kind) continue;
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    api::Request request;
    request.body = text.str();
    request.content_type = file.extension() == ".json" ? "application/json" : "text/plain";
    auto record = api::prepare_resource(*kind, request);
    if (!record) {
      json problems = json::array();
      for (const auto& p : record.error().problems) problems.push_back({{"where", p.where}, {"message", p.message}});
      log_event(spdlog::level::err, "preload failed",
                {{"file", file.string()}, {"error", record.error().message}, {"problems", problems}});
      continue;
    }
    auto outcome = store.put(std::move(*record));
    if (!outcome) {
      log_event(spdlog::level::err, "preload failed", {{"file", file.string()}, {"error", outcome.error().message}});
      continue;
    }
    log_event(spdlog::level::info, "preloaded",
              {{"file", file.string()}, {"kind", api::to_string(*kind)}, {"id", outcome->resource->id},
               {"name", outcome->resource->name}, {"created", outcome->created}});
  }
}

}  // namespace

int serve(ServerConfig config) {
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

  // Signals are taken by one thread with sigwait; every other thread (created below) inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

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

  std::unique_ptr<api::ResourceStore> store;
  std::shared_ptr<PostgresPool> db_pool;
  std::unique_ptr<SharedJobQueue> job_queue;
  std::unique_ptr<SharedJobRunner> runner;
  if (config.store.empty()) {
    StoreLoadReport report;
    auto sqlite = SqliteStore::open(config.data_dir, config.max_sequences, &report);
    if (!sqlite) {
      log_event(spdlog::level::critical, "cannot open the store", {{"error", sqlite.error().message}});
      http.stop();
      listener.join();
      return 1;
    }
    log_event(spdlog::level::info, "store opened",
              {{"data_dir", config.data_dir}, {"grammars", report.grammars}, {"libraries", report.libraries},
               {"sequences", report.sequences}, {"skipped", report.skipped}});
    store = std::move(*sqlite);
  } else {
    PostgresPoolOptions options;
    options.conninfo = config.store;
    options.max_connections = config.store_pool;
    options.statement_timeout_ms = config.statement_timeout_ms;
    options.observe_query = [&metrics](double seconds) { metrics.observe_store_query(seconds); };
    db_pool = std::make_shared<PostgresPool>(options);
    // The database may come up after the replicas (compose starts them together): wait for it,
    // answering /readyz 503 meanwhile. A schema newer than this binary is not worth waiting for.
    auto backoff = std::chrono::milliseconds(250);
    while (true) {
      auto opened = PostgresStore::open(db_pool, config.max_sequences);
      if (opened) {
        store = std::move(*opened);
        break;
      }
      if (opened.error().code != ErrorCode::unavailable) {
        log_event(spdlog::level::critical, "cannot open the store", {{"error", opened.error().message}});
        http.stop();
        listener.join();
        return 1;
      }
      log_event(spdlog::level::warn, "waiting for the database", {{"error", opened.error().message}});
      const timespec wait{backoff.count() / 1000, (backoff.count() % 1000) * 1000000};
      if (sigtimedwait(&signals, nullptr, &wait) > 0) {
        http.stop();
        listener.join();
        return 0;
      }
      backoff = std::min(backoff * 2, std::chrono::milliseconds(4000));
    }
    log_event(spdlog::level::info, "store opened", {{"store", redact_password(config.store)}, {"schema", kPostgresSchemaVersion}});
    job_queue = std::make_unique<SharedJobQueue>(db_pool);
    runner = std::make_unique<SharedJobRunner>(
        *job_queue, metrics, std::chrono::milliseconds(config.job_lease_ms),
        [&pool] { return pool.queued() == 0 && pool.running() < pool.threads(); },
        [&service](const ClaimedJob& claimed) { return service.start_claimed(claimed); });
    service.attach_job_runner(runner.get());
    service.on_scrape([&metrics, &db_pool, &job_queue] {
      const auto stats = db_pool->stats();
      metrics.set_store_pool(stats.open, stats.in_use, stats.max);
      if (auto depth = job_queue->depth()) metrics.shared_jobs().Set(static_cast<double>(*depth));
    });
  }
  for (const auto& dir : config.preload) preload(*store, dir);
  service.attach_store(store.get());
  if (runner) runner->start();
  service.set_readiness(Readiness::ready);
  log_lifecycle("ready", {{"port", *port}});

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  log_lifecycle("draining", {{"signal", signal_number == SIGTERM ? "SIGTERM" : "SIGINT"}});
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
  http.stop();
  listener.join();
  pool.shutdown();
  runner.reset();
  if (auto* sqlite = dynamic_cast<SqliteStore*>(store.get())) sqlite->close();
  log_lifecycle("stopped", {});
  return 0;
}

}  // namespace mpseq::server
