#pragma once
// cpp-httplib 0.11.4 (Debian's shared library) moving bytes to and from the Service, hardened
// and tuned at run time (its compile-time CPPHTTPLIB_* macros are fixed inside the .so).
#include <memory>
#include <string>

#include "engine/core/expected.hpp"
#include "server/config.hpp"
#include "server/http/service.hpp"

namespace httplib {
class Server;
}

namespace mpseq::server {

class HttpServer {
 public:
  HttpServer(Service& service, const ServerConfig& config);
  ~HttpServer();
  // Binds host:port (port 0: any free one) and answers the port.
  Expected<int> bind();
  // Serves until stop(); blocks.
  bool run();
  void stop();

 private:
  Service& service_;
  const ServerConfig& config_;
  std::unique_ptr<httplib::Server> server_;
  int listen_socket_ = -1;  // set by httplib's socket-options hook when it creates the socket
};

}  // namespace mpseq::server
