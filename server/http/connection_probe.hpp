#pragma once
// Has the client gone away? cpp-httplib 0.11.4 has no Request::is_connection_closed (later
// versions do), and hides the socket from handlers. The handler knows the peer and local
// addresses, though, and while it runs the connection's socket cannot close (its thread is in the
// handler), so the socket is found once by matching them among the process's descriptors, then
// polled for a hang-up (POLLRDHUP: the peer closed or shut down its sending side).
#include <cstddef>
#include <string>

namespace mpseq::server {

class ConnectionProbe {
 public:
  ConnectionProbe(std::string remote_addr, int remote_port, int local_port)
      : remote_addr_(std::move(remote_addr)), remote_port_(remote_port), local_port_(local_port) {}
  // True once the peer has hung up. Never true when the socket cannot be found.
  bool gone();
  // A lingering close, for a response written before the request's body was read: shuts down the
  // sending side (the response goes out, then a FIN) and reads and drops what the client still
  // sends, until it closes, `max_ms` pass or `max_bytes` arrived. Closing with unread bytes would
  // make the kernel reset the connection, and a client still uploading would lose the response.
  void drain_before_close(int max_ms, std::size_t max_bytes);

 private:
  int find_socket() const;
  std::string remote_addr_;
  int remote_port_;
  int local_port_;
  int fd_ = -2;  // -2: not searched yet, -1: not found
};

}  // namespace mpseq::server
