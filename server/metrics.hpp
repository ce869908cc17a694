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

#include "api/array_text_cache.hpp"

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
  // The trajectory text cache as of now (its counters advance by what happened since the last call).
  void set_text_cache(const api::ArrayTextCache::Stats& stats);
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
  prometheus::Counter* text_cache_hits_;
  prometheus::Counter* text_cache_misses_;
  prometheus::Counter* text_cache_evictions_;
  prometheus::Gauge* text_cache_bytes_;
  prometheus::Gauge* text_cache_entries_;
  std::mutex text_cache_mutex_;
  api::ArrayTextCache::Stats text_cache_seen_;  // what the counters hold
};

}  // namespace mpseq::server
