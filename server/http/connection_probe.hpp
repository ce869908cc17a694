#pragma once
// Has the client gone away? cpp-httplib 0.11.4 has no Request::is_connection_closed (later
// versions do), and hides the socket from handlers. The handler knows the peer and local
// addresses, though, and while it runs the connection's socket cannot close (its thread is in the
// handler), so the socket is found once by matching them among the process's descriptors, then
// polled for a hang-up (POLLRDHUP: the peer closed or shut down its sending side).
#include <string>

namespace mpseq::server {

class ConnectionProbe {
 public:
  ConnectionProbe(std::string remote_addr, int remote_port, int local_port)
      : remote_addr_(std::move(remote_addr)), remote_port_(remote_port), local_port_(local_port) {}
  // True once the peer has hung up. Never true when the socket cannot be found.
  bool gone();

 private:
  int find_socket() const;
  std::string remote_addr_;
  int remote_port_;
  int local_port_;
  int fd_ = -2;  // -2: not searched yet, -1: not found
};

}  // namespace mpseq::server
