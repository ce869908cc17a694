#pragma once
// The HTTP service as `mpseq serve` assembles it (pool, jobs, service, cpp-httplib on loopback port
// 0), inside the test process over an in-memory store, for tests that talk to it with
// httplib::Client. The test may hold the evaluation pool's threads and queue (block_pool) to see
// what the service does when they are busy.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "api/resource_store.hpp"
#include "server/config.hpp"
#include "server/http/http_server.hpp"
#include "server/http/service.hpp"
#include "server/jobs/evaluation_pool.hpp"
#include "server/jobs/job_registry.hpp"
#include "server/metrics.hpp"

// After the engine's headers: <resolv.h>, which httplib includes, defines _res, a name Eigen uses.
#include <httplib.h>

namespace mpseq::testing {

// Keeps pool threads busy until it opens (or goes out of scope).
class PoolGate {
 public:
  ~PoolGate() { open(); }
  void open();
  // A task for the pool that waits for open().
  std::function<void()> task();

 private:
  std::mutex mutex_;
  std::condition_variable opened_;
  bool open_ = false;
};

// The text of a file of the checkout (MPSEQ_SOURCE_DIR/<relative>).
std::string source_file(const std::string& relative);

class InProcessServer {
 public:
  // One evaluation thread and a queue of one, unless `configure` says otherwise.
  explicit InProcessServer(const std::function<void(server::ServerConfig&)>& configure = {});
  ~InProcessServer();
  InProcessServer(const InProcessServer&) = delete;
  InProcessServer& operator=(const InProcessServer&) = delete;

  int port() const { return port_; }
  httplib::Client client() const;
  server::Service& service() { return *service_; }
  api::MemoryResourceStore& store() { return store_; }
  // Fills every evaluation thread, and the whole queue unless `queue_too` is false, with tasks that
  // wait for `gate`; true when all were taken (the pool was idle).
  bool block_pool(PoolGate& gate, bool queue_too = true);
  // Uploads examples/tictactoe (grammar and library, both named "tictactoe") over HTTP, as
  // `mpseq serve --preload` would; an empty string when both were stored, else what went wrong.
  std::string upload_tictactoe() const;
  // Waits until the pool runs and holds nothing (the gate opened, the jobs done).
  void wait_until_idle() const;

 private:
  server::ServerConfig config_;
  server::Metrics metrics_;
  std::unique_ptr<server::EvaluationPool> pool_;
  server::JobRegistry jobs_;
  api::MemoryResourceStore store_;
  std::unique_ptr<server::Service> service_;
  std::unique_ptr<server::HttpServer> http_;
  std::thread listener_;
  int port_ = 0;
};

}  // namespace mpseq::testing
