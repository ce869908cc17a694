#include "server/metrics.hpp"

#include <algorithm>

#include <prometheus/text_serializer.h>

namespace mpseq::server {
namespace {

const prometheus::Histogram::BucketBoundaries& latency_buckets() {
  static const prometheus::Histogram::BucketBoundaries b{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                         0.1,    0.25,  0.5,    1,     2.5,  5,     10};
  return b;
}

}  // namespace

Metrics::Metrics() : registry_(std::make_shared<prometheus::Registry>()) {
  requests_ = &prometheus::BuildCounter()
                   .Name("mpseq_http_requests_total")
                   .Help("HTTP requests by route template, method and status")
                   .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("mpseq_http_request_duration_seconds")
                  .Help("HTTP request latency by route template")
                  .Register(*registry_);
  evaluations_ = &prometheus::BuildCounter()
                      .Name("mpseq_evaluations_total")
                      .Help("Evaluations by kind and outcome")
                      .Register(*registry_);
  // Every outcome's series exists from the start at 0, so a dashboard's rate() has a baseline and
  // an alert on errors does not wait for the first one.
  for (const char* kind : {"sequence", "tictactoe", "condition", "learn"})
    for (const char* outcome : {"ok", "solved", "unsolvable", "budget_exhausted", "invalid", "rejected", "cancelled", "deadline", "error"})
      evaluations_->Add({{"kind", kind}, {"outcome", outcome}});
  evaluation_seconds_ = &prometheus::BuildHistogram()
                             .Name("mpseq_evaluation_duration_seconds")
                             .Help("Time an evaluation ran on the pool")
                             .Register(*registry_);
  resources_ = &prometheus::BuildGauge().Name("mpseq_resources").Help("Stored resources by kind").Register(*registry_);
  auto& gauges = prometheus::BuildGauge()
                     .Name("mpseq_evaluation_queue_depth")
                     .Help("Evaluations waiting for a pool thread")
                     .Register(*registry_);
  queue_depth_ = &gauges.Add({});
  running_ = &prometheus::BuildGauge()
                  .Name("mpseq_evaluations_running")
                  .Help("Evaluations running on the pool")
                  .Register(*registry_)
                  .Add({});
  in_flight_ = &prometheus::BuildGauge()
                    .Name("mpseq_http_requests_in_flight")
                    .Help("Requests being handled")
                    .Register(*registry_)
                    .Add({});
  jobs_ = &prometheus::BuildGauge()
               .Name("mpseq_jobs_active")
               .Help("Asynchronous sequence jobs not finished")
               .Register(*registry_)
               .Add({});
  store_query_seconds_ = &prometheus::BuildHistogram()
                              .Name("mpseq_store_query_duration_seconds")
                              .Help("Time of one statement on the shared store (PostgreSQL)")
                              .Register(*registry_)
                              .Add({}, latency_buckets());
  auto& pool = prometheus::BuildGauge()
                   .Name("mpseq_store_pool_connections")
                   .Help("The shared store's connection pool: open, in use, and its bound (max)")
                   .Register(*registry_);
  pool_open_ = &pool.Add({{"state", "open"}});
  pool_in_use_ = &pool.Add({{"state", "in_use"}});
  pool_max_ = &pool.Add({{"state", "max"}});
  shared_jobs_ = &prometheus::BuildGauge()
                      .Name("mpseq_shared_jobs")
                      .Help("Asynchronous jobs queued or running in the shared store, all replicas")
                      .Register(*registry_)
                      .Add({});
  lease_takeovers_ = &prometheus::BuildCounter()
                          .Name("mpseq_job_lease_takeovers_total")
                          .Help("Shared jobs this replica claimed after another replica's lease ran out")
                          .Register(*registry_)
                          .Add({});
  text_cache_ = memo_metrics("text_cache", "Trajectory arrays looked up in the text cache", "Arrays");
  adaptation_cache_ =
      memo_metrics("adaptation_cache",
                   "Reach, conditioning and trajectory answers looked up in the adaptation cache", "Answers");
}

void Metrics::set_store_pool(std::size_t open, std::size_t in_use, std::size_t max) {
  pool_open_->Set(static_cast<double>(open));
  pool_in_use_->Set(static_cast<double>(in_use));
  pool_max_->Set(static_cast<double>(max));
}

Metrics::MemoMetrics Metrics::memo_metrics(const std::string& name, const std::string& what,
                                           const std::string& entries) {
  std::string title = name;  // "text cache" in the help texts
  std::replace(title.begin(), title.end(), '_', ' ');
  auto& lookups = prometheus::BuildCounter()
                      .Name("mpseq_" + name + "_lookups_total")
                      .Help(what + ", by result")
                      .Register(*registry_);
  MemoMetrics m{};
  m.hits = &lookups.Add({{"result", "hit"}});
  m.misses = &lookups.Add({{"result", "miss"}});
  m.evictions = &prometheus::BuildCounter()
                     .Name("mpseq_" + name + "_evictions_total")
                     .Help(entries + " dropped from the full " + title)
                     .Register(*registry_)
                     .Add({});
  m.bytes = &prometheus::BuildGauge()
                 .Name("mpseq_" + name + "_bytes")
                 .Help("Bytes the " + title + " holds (inputs, answers and overhead)")
                 .Register(*registry_)
                 .Add({});
  m.entries = &prometheus::BuildGauge()
                   .Name("mpseq_" + name + "_entries")
                   .Help(entries + " the " + title + " holds")
                   .Register(*registry_)
                   .Add({});
  return m;
}

void Metrics::set_memo(MemoMetrics& m, const MemoStats& stats) {
  const std::lock_guard lock(memo_mutex_);
  const auto advance = [](prometheus::Counter& c, std::uint64_t now, std::uint64_t& seen) {
    if (now > seen) c.Increment(static_cast<double>(now - seen));
    seen = now;
  };
  advance(*m.hits, stats.hits, m.seen.hits);
  advance(*m.misses, stats.misses, m.seen.misses);
  advance(*m.evictions, stats.evictions, m.seen.evictions);
  m.bytes->Set(static_cast<double>(stats.bytes));
  m.entries->Set(static_cast<double>(stats.entries));
}

void Metrics::observe_request(const std::string& route, const std::string& method, int status, double seconds) {
  requests_->Add({{"route", route}, {"method", method}, {"status", std::to_string(status)}}).Increment();
  latency_->Add({{"route", route}}, latency_buckets()).Observe(seconds);
}

void Metrics::observe_evaluation(const std::string& kind, const std::string& outcome, double seconds) {
  evaluations_->Add({{"kind", kind}, {"outcome", outcome}}).Increment();
  evaluation_seconds_->Add({{"kind", kind}}, latency_buckets()).Observe(seconds);
}

void Metrics::set_resources(const std::string& kind, double count) { resources_->Add({{"kind", kind}}).Set(count); }

std::string Metrics::serialize() const {
  return prometheus::TextSerializer().Serialize(registry_->Collect());
}

}  // namespace mpseq::server
