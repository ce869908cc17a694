#include "server/http/http_server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <memory>
#include <thread>

#include "api/problem.hpp"
#include "server/http/connection_probe.hpp"
#include "server/http/request_id.hpp"
#include "server/limits.hpp"
#include "server/logging.hpp"

// Why these numbers (defaults in server/config.hpp, all overridable):
// - TCP_NODELAY on: 0.11.4 leaves Nagle on, and each small keep-alive response then waits for the
//   client's delayed ACK, ~40 ms a request (measured: 300-1 000 req/s vs ~40 000 with it on).
// - 64 connection threads (--http-threads): 0.11.4 runs one blocking thread per connection and
//   queues further keep-alive connections without bound; with 8 threads and 32 connections p99
//   is 650 ms, with 64 it is 1-50 ms. These threads only do I/O and JSON; CPU-heavy work goes to
//   the evaluation pool (--threads, default the core count; --queue, default the larger of 4 x threads and
//   half the connection threads, then 503), so 64 costs stack address space, not CPU.
// - keep-alive 5 s idle and 1000 requests per connection: an idle client holds a thread at most
//   5 s, and no connection keeps one forever; 1000 keeps the handshake cost negligible.
// - read and write timeouts 5 s: per socket operation. A client that sends nothing (or does not
//   read) for 5 s is dropped. They cannot stop a client that trickles a byte every few seconds
//   (slowloris) or floods headers up to 0.11.4's limits: that is the front proxy's job (nginx:
//   client_header_timeout, client_body_timeout, large_client_header_buffers, limit_conn).
// - payload limit 8 MiB (--max-body, api::limits::kMaxBodyBytes), enforced twice: on Content-Length before
//   the body is read (request_screen) and by httplib's set_payload_max_length.
namespace mpseq::server {
namespace {

// httplib adds these itself, after any the client sent; its own are dropped here so that any left
// in the request were the client's (request_screen refuses them).
constexpr const char* kInternalHeaders[] = {"REMOTE_ADDR", "REMOTE_PORT", "LOCAL_ADDR", "LOCAL_PORT"};

HttpRequest convert(const httplib::Request& req, bool with_body) {
  HttpRequest out;
  out.method = req.method;
  out.path = req.path;
  out.remote_addr = req.remote_addr;
  std::multimap<std::string, std::string> internal_seen;
  for (const auto& [name, value] : req.headers) out.headers.emplace(lower(name), value);
  for (const char* internal : kInternalHeaders) {
    const auto key = lower(internal);
    auto range = out.headers.equal_range(key);
    if (range.first == range.second) continue;
    auto last = range.first;
    for (auto it = range.first; it != range.second; ++it) last = it;
    out.headers.erase(last);
  }
  for (const auto& [key, value] : req.params) out.query.emplace(key, value);
  if (with_body) out.body = req.body;
  return out;
}

// The body is moved, not copied (0.11.4's set_content copies; a move's answer is 54 KB): set_content's
// two steps written out.
void apply(HttpResponse&& from, httplib::Response& to) {
  to.status = from.status;
  for (const auto& [name, value] : from.headers) to.set_header(name, value);
  if (!from.body.empty() || !from.content_type.empty()) {
    to.body = std::move(from.body);
    const auto previous = to.headers.equal_range("Content-Type");
    to.headers.erase(previous.first, previous.second);
    to.set_header("Content-Type", from.content_type);
  }
}

// A refused request whose body was not read: the bytes left on the connection must never be read
// as the next request (smuggling). 0.11.4 closes a connection only when writing fails, so the
// response is written by a content provider that then reports failure: the client gets the whole
// response, and the server closes the socket instead of reading on. Before it closes, the body the
// client is still sending is read and dropped (a lingering close, bounded): closing on unread bytes
// resets the connection, and a client uploading a large body would lose the 411 or 413 about 3 times in 10.
constexpr int kLingerMs = 2000;
constexpr std::size_t kLingerBytes = 16u << 20;

void apply_and_close(const HttpResponse& from, httplib::Response& to,
                     std::shared_ptr<ConnectionProbe> probe) {
  to.status = from.status;
  for (const auto& [name, value] : from.headers)
    if (name != "Connection") to.set_header(name, value);
  to.set_header("Connection", "close");
  auto body = std::make_shared<std::string>(from.body);
  to.set_content_provider(body->size(), from.content_type,
                          [body, probe](size_t offset, size_t length, httplib::DataSink& sink) {
                            sink.write(body->data() + offset, length);
                            probe->drain_before_close(kLingerMs, kLingerBytes);
                            return false;  // done: fail the write so the connection closes
                          });
}

const char* reason(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 411: return "Length Required";
    case 413: return "Content Too Large";
    case 414: return "URI Too Long";
    case 415: return "Unsupported Media Type";
    case 416: return "Range Not Satisfiable";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

// Debian's httplib 0.11.4 is a compiled library that listens with a backlog of 5: 32 clients
// connecting at once overflow that accept queue and the dropped SYNs come back after the kernel's
// 1 s retransmission timeout (p99 near 900 ms under wrk against a p50 of 30 ms). The kernel caps this
// at net.core.somaxconn.
using limits::kListenBacklog;

}  // namespace

HttpServer::HttpServer(Service& service, const ServerConfig& config)
    : service_(service), config_(config), server_(std::make_unique<httplib::Server>()) {
  auto& s = *server_;
  const auto http_threads = static_cast<std::size_t>(config.http_threads);
  s.new_task_queue = [http_threads] { return new httplib::ThreadPool(http_threads); };
  s.set_tcp_nodelay(true);
  // httplib's own options (address reuse), and the listening socket kept to raise its backlog.
  s.set_socket_options([this](socket_t sock) {
    httplib::default_socket_options(sock);
    listen_socket_ = sock;
  });
  s.set_read_timeout(config.read_timeout_s, 0);
  s.set_write_timeout(config.write_timeout_s, 0);
  s.set_keep_alive_timeout(config.keep_alive_timeout_s);
  s.set_keep_alive_max_count(static_cast<std::size_t>(config.keep_alive_max));
  s.set_payload_max_length(config.max_body_bytes);

  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    // Range: the API serves whole representations only. 0.11.4 applies a client's Range to any
    // response, problems included, so it is dropped before anything is answered. (The Request
    // object is httplib's own non-const local; the handler only receives it as const.)
    const_cast<httplib::Request&>(req).ranges.clear();
    auto refused = service_.screen(convert(req, false));
    if (!refused) return httplib::Server::HandlerResponse::Unhandled;
    apply_and_close(*refused, res,
                    std::make_shared<ConnectionProbe>(req.remote_addr, req.remote_port, req.local_port));
    return httplib::Server::HandlerResponse::Handled;
  });

  const auto handler = [this](const httplib::Request& req, httplib::Response& res) {
    auto request = convert(req, true);
    auto probe = std::make_shared<ConnectionProbe>(req.remote_addr, req.remote_port, req.local_port);
    request.client_gone = [probe] { return probe->gone(); };
    apply(service_.handle(request), res);
  };
  s.Get(".*", handler);
  s.Post(".*", handler);
  s.Put(".*", handler);
  s.Patch(".*", handler);
  s.Delete(".*", handler);
  s.Options(".*", handler);

  // Never the exception's text (0.11.4 would put it in an EXCEPTION_WHAT header): it goes to the log.
  s.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    const auto rid = request_id_for(req.get_header_value("X-Request-Id"));
    log_event(spdlog::level::err, "unhandled exception", {{"request_id", rid}, {"what", what}});
    res.headers.clear();
    apply(api::problem(500, "Internal Server Error", "the request failed unexpectedly", {}, rid), res);
    res.set_header("X-Request-Id", rid);
  });

  // httplib's own refusals (malformed request line, 413 while reading, 414, bad Range) come here
  // with no body: answer them as problems too, and whole.
  s.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
    const_cast<httplib::Request&>(req).ranges.clear();
    if (!res.body.empty() || res.content_length_ > 0 || res.content_provider_)
      return httplib::Server::HandlerResponse::Unhandled;
    const auto rid = request_id_for(req.get_header_value("X-Request-Id"));
    const int status = res.status;
    apply(api::problem(status, reason(status), reason(status), {}, rid), res);
    res.set_header("X-Request-Id", rid);
    log_event(spdlog::level::info, "request",
              {{"request_id", rid}, {"method", req.method}, {"route", "<refused>"}, {"status", status}});
    return httplib::Server::HandlerResponse::Handled;
  }));
}

HttpServer::~HttpServer() = default;

Expected<int> HttpServer::bind() {
  int port = config_.port;
  if (port == 0) {
    port = server_->bind_to_any_port(config_.host);
    if (port <= 0) return Error{ErrorCode::internal, "cannot bind to " + config_.host, {}};
  } else if (!server_->bind_to_port(config_.host, config_.port)) {
    return Error{ErrorCode::internal, "cannot bind to " + config_.host + ":" + std::to_string(config_.port), {}};
  }
  // listen() again on a listening socket only changes its backlog (Linux).
  if (listen_socket_ >= 0 && ::listen(listen_socket_, kListenBacklog) != 0)
    return Error{ErrorCode::internal, "cannot set the listen backlog on " + config_.host, {}};
  return port;
}

bool HttpServer::run() { return server_->listen_after_bind(); }

void HttpServer::stop() {
  // httplib ignores a stop() that comes before listen_after_bind() has started its accept loop, and
  // run() is then never left: a start that fails right after bind() (the store cannot be opened)
  // hung in join(). Wait, boundedly, for the loop to be running; run() is started just after bind().
  for (int i = 0; i < 5000 && !server_->is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  server_->stop();
}

}  // namespace mpseq::server
