#include "in_process_server.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <tuple>

#include "server/logging.hpp"

namespace mpseq::testing {

void PoolGate::open() {
  {
    std::lock_guard lock(mutex_);
    open_ = true;
  }
  opened_.notify_all();
}

std::function<void()> PoolGate::task() {
  return [this] {
    std::unique_lock lock(mutex_);
    opened_.wait(lock, [this] { return open_; });
  };
}

std::string source_file(const std::string& relative) {
  const std::string path = std::string(MPSEQ_SOURCE_DIR) + "/" + relative;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

InProcessServer::InProcessServer(const std::function<void(server::ServerConfig&)>& configure) {
  config_.host = "127.0.0.1";
  config_.port = 0;
  config_.threads = 1;
  config_.queue = 1;
  config_.http_threads = 8;
  config_.web_dir = std::string(MPSEQ_SOURCE_DIR) + "/server/web";
  config_.log_level = "warn";  // no line per request
  if (configure) configure(config_);
  server::set_log_level(config_.log_level);
  pool_ = std::make_unique<server::EvaluationPool>(static_cast<std::size_t>(config_.threads),
                                                   static_cast<std::size_t>(config_.queue));
  service_ = std::make_unique<server::Service>(config_, metrics_, *pool_, jobs_);
  http_ = std::make_unique<server::HttpServer>(*service_, config_);
  auto port = http_->bind();
  if (!port) throw std::runtime_error("cannot listen: " + port.error().message);
  port_ = *port;
  listener_ = std::thread([this] { http_->run(); });
  service_->attach_store(&store_);
  service_->set_readiness(server::Readiness::ready);
}

InProcessServer::~InProcessServer() {
  http_->stop();
  if (listener_.joinable()) listener_.join();
  service_->cancel_all();
  pool_->shutdown();
}

httplib::Client InProcessServer::client() const {
  httplib::Client c("127.0.0.1", port_);
  c.set_read_timeout(60, 0);
  return c;
}

bool InProcessServer::block_pool(PoolGate& gate, bool queue_too) {
  // One task per thread, each taken up before the next is queued, then the queue filled: otherwise
  // a task still waiting for its thread would take a queue place.
  for (std::size_t k = 0; k < pool_->threads(); ++k) {
    if (!pool_->try_submit(gate.task())) return false;
    while (pool_->running() < k + 1) std::this_thread::yield();
  }
  for (std::size_t k = 0; queue_too && k < pool_->capacity(); ++k)
    if (!pool_->try_submit(gate.task())) return false;
  return true;
}

std::string InProcessServer::upload_tictactoe() const {
  auto c = client();
  for (const auto& [path, file, type] :
       {std::tuple{"/v1/grammars", "examples/tictactoe/grammar.txt", "text/plain"},
        std::tuple{"/v1/libraries", "examples/tictactoe/library.json", "application/json"}}) {
    auto r = c.Post(path, source_file(file), type);
    if (!r) return std::string(path) + ": no answer (" + httplib::to_string(r.error()) + ")";
    if (r->status != 201) return std::string(path) + ": " + std::to_string(r->status) + " " + r->body;
  }
  return {};
}

void InProcessServer::wait_until_idle() const {
  while (pool_->running() > 0 || pool_->queued() > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

}  // namespace mpseq::testing
