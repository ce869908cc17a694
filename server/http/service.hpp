#pragma once
// The HTTP service without sockets: routing, screening, auth, CORS, schema validation, the
// evaluation pool, jobs, metrics and request logs around the api/ handlers. cpp-httplib (see
// http_server.hpp) only moves bytes to and from it, so all of this is tested in-process.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "api/array_text_cache.hpp"
#include "api/json_body.hpp"
#include "api/resource_store.hpp"
#include "engine/primitives/adaptation_cache.hpp"
#include "server/config.hpp"
#include "server/http/auth.hpp"
#include "server/http/cors.hpp"
#include "server/http/http_message.hpp"
#include "server/http/router.hpp"
#include "server/http/static_files.hpp"
#include "server/jobs/evaluation_pool.hpp"
#include "server/jobs/job_lifecycle.hpp"
#include "server/jobs/job_registry.hpp"
#include "server/jobs/shared_job_runner.hpp"
#include "server/metrics.hpp"

namespace mpseq::server {

enum class Readiness { starting, ready, draining };

class Service {
 public:
  Service(const ServerConfig& config, Metrics& metrics, EvaluationPool& pool, JobRegistry& jobs);

  // The store is attached once it is open; until then (and while draining) /readyz answers 503.
  // Connection threads already answer (/readyz 503) while the main thread opens the store.
  void attach_store(api::ResourceStore* store) {
    jobs_.attach_store(store);
    store_.store(store, std::memory_order_release);
  }
  // With a shared store (PostgreSQL): asynchronous jobs go to its queue, and `runner` claims them
  // for this replica. Before attach_store, which publishes it to the connection threads.
  void attach_job_runner(SharedJobRunner* runner) { jobs_.attach_runner(runner); }
  // Brings gauges that only the caller can read (the store's pool) up to date before /metrics
  // answers. Before attach_store, like the runner.
  void on_scrape(std::function<void()> refresh) { on_scrape_ = std::move(refresh); }
  // Runs a job the runner claimed; nullptr when the pool is full.
  std::shared_ptr<Job> start_claimed(const ClaimedJob& claimed) { return jobs_.start_claimed(claimed); }
  void set_readiness(Readiness r) { readiness_ = r; }
  Readiness readiness() const { return readiness_; }

  // Before the body is read: transport rules, route, state, auth and Content-Type. A response when
  // the request is refused (already logged and counted); nothing when it may proceed.
  std::optional<HttpResponse> screen(const HttpRequest& head);
  // The whole exchange. Every response carries X-Request-Id; errors are problem+json.
  HttpResponse handle(const HttpRequest& request);

  // Requests being handled plus unfinished jobs: what a drain waits for.
  std::size_t in_flight() const { return in_flight_.load() + jobs_.active(); }
  const Router& router() const { return router_; }
  // Stop every running evaluation (the drain deadline passed).
  void cancel_all() {
    cancel_all_ = true;
    jobs_.cancel_all();
  }

 private:
  struct Outcome;
  // The routes, one family at a time.
  void add_routes();
  void add_probe_routes();  // health, readiness, metrics, the OpenAPI document and the schemas
  void add_resource_routes(api::ResourceKind kind);  // upload, list, get and delete
  void add_operation_routes();
  void add_job_routes();
  void add_tictactoe_routes();
  HttpResponse readiness_answer(const std::string& request_id) const;
  HttpResponse metrics_answer();
  std::optional<HttpResponse> check_head(const HttpRequest& head, const std::string& request_id,
                                         std::string& route_label) const;
  api::ResourceStore* attached_store() const { return store_.load(std::memory_order_acquire); }
  HttpResponse dispatch(const HttpRequest& request, const std::string& request_id, std::string& route_label);
  void finish(const HttpRequest& request, HttpResponse& response, const std::string& request_id,
              const std::string& route_label, std::chrono::steady_clock::time_point start);
  api::Request to_api(const HttpRequest& request, const RouteMatch& match,
                      const std::string& request_id) const;

  // Runs `work` on the evaluation pool and waits, cancelling it when the client goes away or
  // the deadline passes. 503 + Retry-After when the queue is full.
  HttpResponse evaluate(const HttpRequest& request, const std::string& kind, const std::string& request_id,
                        std::function<api::Response(const api::Context&)> work);

  HttpResponse post_sequence(const HttpRequest& request, const RouteMatch& match,
                             const std::string& request_id);
  // A short move is answered on the connection thread, a longer one on the pool (as evaluate).
  HttpResponse post_move(const HttpRequest& request, const RouteMatch& match, const std::string& request_id);
  // What an asynchronous job of `kind` computes from its request (the lifecycle's Reader).
  Expected<JobLifecycle::Work> job_work(Job::Kind kind, std::shared_ptr<const api::JsonBody> request,
                                        const std::string& request_id) const;
  HttpResponse post_induction(const HttpRequest& request, const RouteMatch& match,
                              const std::string& request_id);
  // GET and DELETE of an asynchronous job's result.
  HttpResponse get_result(Job::Kind kind, const RouteMatch& match, const std::string& request_id) const;
  HttpResponse delete_result(Job::Kind kind, const RouteMatch& match, const std::string& request_id);

  const ServerConfig& config_;
  Metrics& metrics_;
  EvaluationPool& pool_;
  std::atomic<api::ResourceStore*> store_{nullptr};
  std::function<void()> on_scrape_;
  TokenAuth auth_;
  CorsPolicy cors_;
  StaticFiles static_files_;
  Router router_;
  std::unique_ptr<api::ArrayTextCache> text_cache_;
  std::unique_ptr<primitives::AdaptationCache> adaptations_;
  JobLifecycle jobs_;  // after the caches its jobs use
  std::atomic<Readiness> readiness_{Readiness::starting};
  std::atomic<std::size_t> in_flight_{0};
  std::atomic<bool> cancel_all_{false};
};

}  // namespace mpseq::server
