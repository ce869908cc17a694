#pragma once
// Prometheus metrics through prometheus-cpp's core and its text serializer (served at /metrics).
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include "engine/core/bounded_memo.hpp"

namespace mpseq::server {

class Metrics {
 public:
  Metrics();
  // One finished request: route is the template ("/v1/grammars/{id}"), so labels stay few.
  void observe_request(const std::string& route, const std::string& method, int status, double seconds);
  // An evaluation's outcome: solved, unsolvable, budget_exhausted, cancelled, rejected, error.
  void observe_evaluation(const std::string& kind, const std::string& outcome, double seconds);
  prometheus::Gauge& queue_depth() { return *queue_depth_; }
  prometheus::Gauge& evaluations_running() { return *running_; }
  prometheus::Gauge& requests_in_flight() { return *in_flight_; }
  prometheus::Gauge& jobs_active() { return *jobs_; }
  void set_resources(const std::string& kind, double count);
  // The shared store (PostgreSQL): one statement's time; the pool's connections open and in use
  // and its bound; jobs queued or running in the database; jobs taken over from a replica whose
  // lease ran out.
  void observe_store_query(double seconds) { store_query_seconds_->Observe(seconds); }
  void set_store_pool(std::size_t open, std::size_t in_use, std::size_t max);
  prometheus::Gauge& shared_jobs() { return *shared_jobs_; }
  prometheus::Counter& lease_takeovers() { return *lease_takeovers_; }
  // The trajectory text cache and the adaptation cache as of now (their counters advance by what
  // happened since the last call).
  void set_text_cache(const MemoStats& stats) { set_memo(text_cache_, stats); }
  void set_adaptation_cache(const MemoStats& stats) { set_memo(adaptation_cache_, stats); }
  // Prometheus text exposition format 0.0.4.
  std::string serialize() const;

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Family<prometheus::Counter>* evaluations_;
  prometheus::Family<prometheus::Histogram>* evaluation_seconds_;
  prometheus::Family<prometheus::Gauge>* resources_;
  prometheus::Gauge* queue_depth_;
  prometheus::Gauge* running_;
  prometheus::Gauge* in_flight_;
  prometheus::Gauge* jobs_;
  prometheus::Histogram* store_query_seconds_;
  prometheus::Gauge* pool_open_;
  prometheus::Gauge* pool_in_use_;
  prometheus::Gauge* pool_max_;
  prometheus::Gauge* shared_jobs_;
  prometheus::Counter* lease_takeovers_;
  // One BoundedMemo's lookups, evictions, bytes and entries: mpseq_<name>_...
  struct MemoMetrics {
    prometheus::Counter* hits;
    prometheus::Counter* misses;
    prometheus::Counter* evictions;
    prometheus::Gauge* bytes;
    prometheus::Gauge* entries;
    MemoStats seen;  // what the counters hold
  };
  MemoMetrics memo_metrics(const std::string& name, const std::string& what, const std::string& entries);
  void set_memo(MemoMetrics& m, const MemoStats& stats);

  MemoMetrics text_cache_;
  MemoMetrics adaptation_cache_;
  std::mutex memo_mutex_;
};

}  // namespace mpseq::server
