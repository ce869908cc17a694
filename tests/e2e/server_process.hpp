#pragma once
// Starts the real `mpseq serve` on 127.0.0.1 with an ephemeral port (--port 0; the port is read
// from the "listening" log line) and a data directory of its own, and stops it with SIGTERM.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace mpseq::e2e {

// build/mpseq next to this test's build tree (its executable is build/tests/<name>).
std::string mpseq_binary();
std::string source_dir();

class ServerProcess {
 public:
  // `env` is added to the environment; `args` follow "serve --host 127.0.0.1 --port 0 --data-dir D".
  ServerProcess(std::string data_dir, std::vector<std::string> args = {},
                std::map<std::string, std::string> env = {});
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // Waits until the port is known and /readyz answers 200; false on timeout or exit.
  bool wait_ready(std::chrono::milliseconds timeout = std::chrono::milliseconds(20000));
  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  // Sends SIGTERM and waits; the exit status (or -1 on timeout, after which it is killed).
  int terminate(std::chrono::milliseconds timeout = std::chrono::milliseconds(20000));
  std::string log() const;

 private:
  void read_output(int fd);
  pid_t pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
  int exit_status_ = -1;
  mutable std::mutex mutex_;
  std::string log_;
  std::thread reader_;
};

// `mpseq <arguments>` (stderr into the output): its exit status and what it printed.
struct CliRun {
  int status;
  std::string output;
};
CliRun run_cli(const std::string& arguments);

// The whole file as text (empty when it cannot be read).
std::string read_text_file(const std::string& path);

// A fresh empty directory under the system temp dir.
std::string make_temp_dir(const std::string& prefix);

// Sends raw bytes on a new connection and returns everything read until the server closes it or
// `timeout` passes with nothing new (then "<timeout>" is appended).
std::string raw_exchange(int port, const std::string& bytes,
                         std::chrono::milliseconds timeout = std::chrono::milliseconds(1500));

}  // namespace mpseq::e2e
